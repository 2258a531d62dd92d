cti_add_library(threats INSTALL
  SOURCES cost_balance.cpp exposure.cpp far_field.cpp gauss_legendre.cpp line_exposure.cpp arc_exposure.cpp threat_grid.cpp
  PUBLIC cti::model
  PRIVATE fmt::fmt)
