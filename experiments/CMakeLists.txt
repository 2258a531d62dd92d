# The cti command line. CLI11 is confined to main.cpp.
add_library(cti_app STATIC
  commands.cpp
  json_output.cpp
  output_files.cpp
  svg.cpp
  figures.cpp
  simulation_figures.cpp
  simulate_command.cpp
  compare_command.cpp
  experiment.cpp
  scenario_generator.cpp
  runner.cpp
  report.cpp
  run_command.cpp
)
target_include_directories(cti_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cti_app PUBLIC cti::formulations cti::core nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
target_link_libraries(cti_app PUBLIC TBB::tbb)
target_compile_definitions(cti_app PRIVATE CTI_VERSION="${PROJECT_VERSION}" CTI_GIT_COMMIT="${CTI_GIT_COMMIT}")

add_executable(cti main.cpp)
target_compile_definitions(cti PRIVATE CTI_VERSION="${PROJECT_VERSION}" CTI_GIT_COMMIT="${CTI_GIT_COMMIT}")
target_link_libraries(cti PRIVATE cti_app CLI11::CLI11 fmt::fmt)

if(CTI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cti_bench
    benchmarks/bench_main.cpp
    benchmarks/bench_exposure.cpp
    benchmarks/bench_road_graph.cpp
    benchmarks/bench_k_best.cpp
    benchmarks/bench_fillet.cpp
    benchmarks/bench_plan.cpp
    benchmarks/bench_centralized.cpp
  )
  target_link_libraries(cti_bench PRIVATE cti::formulations cti::core benchmark::benchmark fmt::fmt)
target_compile_definitions(cti_bench PRIVATE CTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
