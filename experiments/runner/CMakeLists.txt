# Experiment files, the grid of cases, their parallel execution and the run records.
cti_add_library(runner STATIC
  SOURCES experiment.cpp yaml_cpp_bridge.cpp metrics.cpp peak_memory.cpp scenario_generator.cpp scenario_override.cpp case_grid.cpp
          case_paths.cpp run_store.cpp case_run.cpp experiment_run.cpp folder_lock.cpp
  PUBLIC cti::formulations cti::records cti::figures cti::replay yaml-cpp TBB::tbb
  PRIVATE fmt::fmt)
