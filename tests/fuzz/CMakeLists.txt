# The fuzz harness (issue 13): a seeded generator of valid-but-hard scenarios and cti_fuzz, the
# driver that plans and flies each in a forked child and counts the outcome classes.
add_executable(cti_fuzz cti_fuzz.cpp fuzz_case.cpp scenario_generator.cpp)
target_include_directories(cti_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(cti_fuzz PRIVATE cti::formulations cti::core fmt::fmt TBB::tbb)
target_compile_definitions(cti_fuzz PRIVATE CTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(cti_fuzz PRIVATE ${CTI_WARNINGS})

# A few hundred scenarios with a fixed seed: about a minute in Release on 2 cores (the
# sanitizer build runs the same cases, slower). Its two jobs are two processors to ctest.
set(CTI_FUZZ_SMOKE_COUNT 300 CACHE STRING "Scenarios the fuzz_smoke test runs")
add_test(NAME fuzz_smoke
  COMMAND cti_fuzz --seed 2026 --count ${CTI_FUZZ_SMOKE_COUNT} --jobs 2 --timeout-s 120 --quiet
          --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz_smoke)
set_tests_properties(fuzz_smoke PROPERTIES LABELS slow PROCESSORS 2 TIMEOUT 1200)
