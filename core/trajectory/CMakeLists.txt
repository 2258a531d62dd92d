cti_add_library(trajectory INSTALL
  SOURCES fillet_corner.cpp start_turn.cpp corner_fit.cpp trajectory.cpp flown_path.cpp flight_environment.cpp segment_exposure_cache.cpp
          curvature_search.cpp path_detour.cpp
  PUBLIC cti::threats cti::solvers
  PRIVATE fmt::fmt)
