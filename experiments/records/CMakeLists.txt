# Plans, simulation results and run records as JSON; atomic result files.
cti_add_library(records STATIC
  SOURCES json_output.cpp output_files.cpp
  PUBLIC cti::core nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
