cti_add_library(planning INSTALL
  SOURCES formulation.cpp formulation_registry.cpp candidate_stage.cpp vehicle_plan.cpp
  PUBLIC cti::coordination
  PRIVATE fmt::fmt)
