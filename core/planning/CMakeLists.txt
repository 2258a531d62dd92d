cti_add_library(planning INSTALL
  SOURCES formulation.cpp formulation_registry.cpp option_declaration.cpp option_values.cpp plan_properties.cpp
          candidate_stage.cpp team_coordination.cpp plan_check.cpp plan_failure.cpp vehicle_plan.cpp
          per_vehicle.cpp fallback_candidate.cpp
  PUBLIC cti::network
  PRIVATE fmt::fmt TBB::tbb)
