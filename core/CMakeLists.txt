# cti::core: the planning pipeline, one library per stage in data-flow order. A stage links
# only the stages listed before it (and cti::solvers); nothing here sees formulations/ or
# experiments/.
add_subdirectory(model)         # cti::model: the mission, its files, errors, version
add_subdirectory(threats)       # cti::threats: exposure to the threat field
add_subdirectory(graph)         # cti::graph: Voronoi road graph, k best paths
add_subdirectory(trajectory)    # cti::trajectory: fillets, flown trajectories, jogs
add_subdirectory(coordination)  # cti::coordination: coordination functions, team TOT
add_subdirectory(network)       # cti::network: communication graph, lossy channel, agreement protocols
add_subdirectory(planning)      # cti::planning: the Formulation interface, TeamPlan, shared stages
add_subdirectory(simulation)    # cti::simulation: vehicle, controller, closed loop

add_library(cti_core INTERFACE)
add_library(cti::core ALIAS cti_core)
set_target_properties(cti_core PROPERTIES EXPORT_NAME core)
target_link_libraries(cti_core INTERFACE
  cti::model cti::threats cti::graph cti::trajectory cti::coordination cti::network cti::planning cti::simulation)
set_property(GLOBAL APPEND PROPERTY CTI_INSTALL_TARGETS cti_core)
