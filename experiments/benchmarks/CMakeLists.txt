find_package(benchmark REQUIRED)
add_executable(cti_bench
  bench_main.cpp bench_exposure.cpp bench_road_graph.cpp bench_k_best.cpp bench_fillet.cpp
  bench_plan.cpp bench_centralized.cpp bench_coordination.cpp bench_read.cpp)
target_compile_options(cti_bench PRIVATE ${CTI_WARNINGS})
target_link_libraries(cti_bench PRIVATE cti::runner Boost::boost benchmark::benchmark fmt::fmt)
target_compile_definitions(cti_bench PRIVATE CTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(cti_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/experiments)
