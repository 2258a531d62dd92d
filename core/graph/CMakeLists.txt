# CGAL is confined to road_graph.cpp.
cti_add_library(graph INSTALL
  SOURCES road_graph.cpp k_best_paths.cpp candidate_paths.cpp
  PUBLIC cti::threats Boost::boost
  PRIVATE CGAL::CGAL fmt::fmt)
