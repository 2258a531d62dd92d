include(GoogleTest)

# One executable per area so that a change rebuilds only its own tests.
function(cti_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cti_app cti::formulations cti::core GTest::gtest GTest::gtest_main fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE CTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CTI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

cti_add_test(test_scenario test_scenario.cpp)
cti_add_test(test_exposure test_exposure.cpp)
cti_add_test(test_road_graph test_road_graph.cpp)
cti_add_test(test_k_best_paths test_k_best_paths.cpp)
cti_add_test(test_solvers test_solvers.cpp)
cti_add_test(test_fillet test_fillet.cpp)
cti_add_test(test_cli test_cli.cpp)
add_dependencies(test_cli cti)
