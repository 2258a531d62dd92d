# The fuzz harness: a seeded generator of valid-but-hard scenarios and cti_fuzz, the
# driver that plans and flies each in a forked child and counts the outcome classes.
add_executable(cti_fuzz cti_fuzz.cpp fuzz_case.cpp scenario_generator.cpp)
target_include_directories(cti_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(cti_fuzz PRIVATE cti::replay cti::formulations cti::core fmt::fmt TBB::tbb)
target_compile_definitions(cti_fuzz PRIVATE CTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(cti_fuzz PRIVATE ${CTI_WARNINGS})

# Generated scenarios with a fixed seed: a case takes about 10 ms in Release and 60 ms under
# ASan on 2 cores, so 2000 of them take about 20 s and 2 minutes (scripts/test_sanitize.sh).
# Its two jobs are two processors to ctest.
if(NOT DEFINED CTI_FUZZ_SMOKE_COUNT)  # -DCTI_FUZZ_SMOKE_COUNT=N to change it
  set(CTI_FUZZ_SMOKE_COUNT 2000)
endif()
# A case's wall-clock limit: the slowest case (167, tight speeds) takes 25-31 s in Release and
# over 120 s under the sanitizers, which slow it 4-5 times.
if(CTI_SANITIZE)
  set(fuzz_case_timeout 360)
else()
  set(fuzz_case_timeout 120)
endif()
add_test(NAME fuzz_smoke
  COMMAND cti_fuzz --seed 2026 --count ${CTI_FUZZ_SMOKE_COUNT} --jobs 2 --timeout-s ${fuzz_case_timeout} --quiet
          --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz_smoke)
set_tests_properties(fuzz_smoke PROPERTIES LABELS slow PROCESSORS 2 TIMEOUT 1200)

# The harness must see what it is there to see: each deliberate fault (--inject) in a mission
# that otherwise plans and flies (magicc_lab) gets its class, or the fuzz counts mean nothing.
# A broken plan must be seen by the independent walk too (tests/plan_walk.hpp), not only by
# check_plan: FAULT=CLASS+walk asks for "walk:" in the message.
set(fuzz_faults
  speed=invariant_broken+walk tot=invariant_broken+walk cost=invariant_broken+walk
  threat=invariant_broken+walk sim_nan=invariant_broken throw=internal_error bad_alloc=internal_error
  exit=internal_error index_message=bad_message keyless_input=bad_message crash=crash abort=crash
  hang=timeout memory=oom)
if(CTI_SANITIZE)
  list(APPEND fuzz_faults heap_overflow=sanitizer signed_overflow=sanitizer)
endif()
foreach(entry IN LISTS fuzz_faults)
  string(REGEX MATCH "^[a-z_]+" fault "${entry}")
  string(REGEX REPLACE "^[a-z_]+=([a-z_]+).*" "\\1" class "${entry}")
  set(expect "magicc_lab.yaml ${class} \\[file\\]")
  if(entry MATCHES "\\+walk$")
    string(APPEND expect ".*walk:")
  endif()
  add_test(NAME fuzz_detects_${fault}
    COMMAND cti_fuzz --scenario ${PROJECT_SOURCE_DIR}/experiments/scenarios/magicc_lab.yaml --inject ${fault}
            --timeout-s 3 --memory-mb 300 --quiet)
  set_tests_properties(fuzz_detects_${fault} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${expect}")
endforeach()
# And a mission that plans and flies is ok: the checks do not fail everything.
add_test(NAME fuzz_passes_magicc_lab
  COMMAND cti_fuzz --scenario ${PROJECT_SOURCE_DIR}/experiments/scenarios/magicc_lab.yaml --quiet)
set_tests_properties(fuzz_passes_magicc_lab PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "magicc_lab.yaml ok \\[file\\]")
