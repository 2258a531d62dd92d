cti_add_library(simulation INSTALL
  SOURCES vehicle_model.cpp tracking_controller.cpp simulator.cpp
  PUBLIC cti::planning
  PRIVATE fmt::fmt)
