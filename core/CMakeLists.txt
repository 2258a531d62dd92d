# cti_core: scenario model and the planning algorithms. CGAL is confined to road_graph.cpp.
add_library(cti_core
  geometry.cpp
  scenario.cpp
  scenario_io.cpp
  yaml_fields.cpp
  exposure.cpp
  road_graph.cpp
  k_best_paths.cpp
  candidate_paths.cpp
  coordination_function.cpp
  team_tot.cpp
  vehicle_plan.cpp
  path_jog.cpp
  vehicle_model.cpp
  tracking_controller.cpp
  simulator.cpp
  fillet_corner.cpp
  trajectory.cpp
  trajectory_builder.cpp
)
add_library(cti::core ALIAS cti_core)
target_include_directories(cti_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cti_core
  PUBLIC Eigen3::Eigen Boost::boost cti::solvers
  PUBLIC yaml-cpp
  PRIVATE CGAL::CGAL fmt::fmt)
