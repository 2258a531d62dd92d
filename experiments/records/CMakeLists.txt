# Plans, simulation results and run records as JSON; atomic result files.
cti_add_library(records STATIC
  SOURCES csv.cpp graph_json.cpp json_document.cpp output_files.cpp plan_json.cpp run_record_json.cpp
          simulation_csv.cpp simulation_events.cpp simulation_hits.cpp simulation_json.cpp timestamp.cpp host_name.cpp
  PUBLIC cti::core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
