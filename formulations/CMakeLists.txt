# cti_formulations: team planners behind one interface, found by name.
add_library(cti_formulations
  formulation.cpp
  decoupled.cpp
  independent.cpp
  centralized_enum.cpp
  centralized_trajectory.cpp
  centralized_common.cpp
)
add_library(cti::formulations ALIAS cti_formulations)
target_include_directories(cti_formulations PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cti_formulations PUBLIC cti::core cti::solvers PRIVATE fmt::fmt)
