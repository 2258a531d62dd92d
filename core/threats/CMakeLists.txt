cti_add_library(threats INSTALL
  SOURCES exposure.cpp gauss_legendre.cpp
  PUBLIC cti::model)
