# cti::formulations: team planners behind the Formulation interface, found by name.
cti_add_library(formulations INSTALL
  SOURCES builtin.cpp decoupled.cpp independent.cpp centralized_enum.cpp
          centralized_trajectory.cpp joint_trajectory_nlp.cpp centralized_common.cpp
  PUBLIC cti::core cti::solvers
  PRIVATE fmt::fmt)
