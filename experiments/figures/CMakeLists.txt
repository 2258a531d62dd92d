# SVG figures of plans and closed-loop missions.
cti_add_library(figures STATIC
  SOURCES svg.cpp figures.cpp simulation_figures.cpp
  PUBLIC cti::core
  PRIVATE fmt::fmt)
