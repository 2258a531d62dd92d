# CGAL is confined to road_graph.cpp and Boost.Graph to this stage's own sources: the two
# headers that show the adjacency list are for in-tree use only (not installed).
cti_add_library(graph INSTALL INTERNAL_HEADERS road_graph_boost.hpp k_best_paths.hpp
  SOURCES road_graph.cpp k_best_paths.cpp candidate_paths.cpp
  PUBLIC cti::threats
  PRIVATE Boost::boost CGAL::CGAL fmt::fmt TBB::tbb)
