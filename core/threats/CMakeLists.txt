cti_add_library(threats INSTALL
  SOURCES exposure.cpp gauss_legendre.cpp line_exposure.cpp arc_exposure.cpp threat_grid.cpp
  PUBLIC cti::model)
