# The cti command line. CLI11 is confined to main.cpp.
add_executable(cti
  main.cpp
  commands.cpp
  json_output.cpp
  svg.cpp
)
target_compile_definitions(cti PRIVATE CTI_VERSION="${PROJECT_VERSION}" CTI_GIT_COMMIT="${CTI_GIT_COMMIT}")
target_link_libraries(cti PRIVATE cti::formulations cti::core CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)

if(CTI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(cti_bench
    benchmarks/bench_main.cpp
    benchmarks/bench_exposure.cpp
    benchmarks/bench_road_graph.cpp
    benchmarks/bench_k_best.cpp
    benchmarks/bench_fillet.cpp
  )
  target_link_libraries(cti_bench PRIVATE cti::formulations cti::core benchmark::benchmark fmt::fmt)
endif()
