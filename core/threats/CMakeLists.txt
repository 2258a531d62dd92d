cti_add_library(threats INSTALL
  SOURCES exposure.cpp line_exposure.cpp
  PUBLIC cti::model)
