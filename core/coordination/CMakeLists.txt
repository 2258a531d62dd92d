cti_add_library(coordination INSTALL
  SOURCES coordination_function.cpp extension_pieces.cpp team_tot.cpp loop_bound.cpp
  PUBLIC cti::graph cti::trajectory cti::solvers
  PRIVATE fmt::fmt)
