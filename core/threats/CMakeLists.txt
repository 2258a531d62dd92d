cti_add_library(threats INSTALL
  SOURCES exposure.cpp gauss_legendre.cpp line_exposure.cpp
  PUBLIC cti::model)
