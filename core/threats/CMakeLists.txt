cti_add_library(threats INSTALL
  SOURCES exposure.cpp
  PUBLIC cti::model)
