cti_add_library(planning INSTALL
  SOURCES formulation.cpp formulation_registry.cpp candidate_stage.cpp vehicle_plan.cpp
          team_coordination.cpp plan_check.cpp
  PUBLIC cti::coordination
  PRIVATE fmt::fmt)
