include(GoogleTest)

# One executable per area so that a change rebuilds only its own tests.
#   cti_add_test(NAME SOURCE... [LABEL unit|integration] [SLOW GTEST_PATTERN...])
# Every test gets one ctest label: LABEL (default unit) for the executable's tests, or `slow`
# for those matching a SLOW pattern (over ~2 s). unit: one stage or layer on its own;
# integration: the binary, the closed loop, the runner. `ctest -L unit` runs the fast unit
# tests, `ctest -LE slow` every fast one.
function(cti_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LABEL" "SLOW")
  if(NOT arg_LABEL)
    set(arg_LABEL unit)
  endif()
  if(NOT arg_LABEL MATCHES "^(unit|integration)$")
    message(FATAL_ERROR "cti_add_test(${name}): LABEL must be unit or integration, not '${arg_LABEL}'")
  endif()
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE cti::commands cti::formulations cti::core Boost::boost GTest::gtest GTest::gtest_main fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE CTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CTI_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_compile_options(${name} PRIVATE ${CTI_WARNINGS})
  if(arg_SLOW)
    list(JOIN arg_SLOW ":" slow)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${slow}" TEST_LIST ${name}_fast
                         PROPERTIES LABELS ${arg_LABEL})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow}" TEST_LIST ${name}_slow
                         PROPERTIES LABELS slow)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${arg_LABEL})
  endif()
endfunction()

add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(layering PROPERTIES LABELS unit)

cti_add_test(test_scenario test_scenario.cpp LABEL unit)
cti_add_test(test_yaml_document test_yaml_document.cpp LABEL unit)
cti_add_test(test_exposure test_exposure.cpp LABEL unit)
cti_add_test(test_arc_exposure test_arc_exposure.cpp LABEL unit)
cti_add_test(test_threat_grid test_threat_grid.cpp LABEL unit)
cti_add_test(test_far_field test_far_field.cpp LABEL unit)
cti_add_test(test_flown_path test_flown_path.cpp LABEL unit)
cti_add_test(test_corner_fit test_corner_fit.cpp LABEL unit)
cti_add_test(test_flown_path_length test_flown_path_length.cpp LABEL unit)
cti_add_test(test_curvature_search test_curvature_search.cpp LABEL unit)
cti_add_test(test_path_detour test_path_detour.cpp LABEL unit)
cti_add_test(test_fallback_candidate test_fallback_candidate.cpp LABEL unit)
cti_add_test(test_reachability_oracle test_reachability_oracle.cpp LABEL unit)
cti_add_test(test_road_graph test_road_graph.cpp LABEL unit)
cti_add_test(test_k_best_paths test_k_best_paths.cpp LABEL unit)
cti_add_test(test_candidate_paths test_candidate_paths.cpp LABEL unit)
cti_add_test(test_solvers test_solvers.cpp LABEL unit)
cti_add_test(test_fillet test_fillet.cpp LABEL unit)
cti_add_test(test_cli test_cli.cpp LABEL integration)
add_dependencies(test_cli cti)
cti_add_test(test_option_table test_option_table.cpp LABEL unit)
cti_add_test(test_plan test_plan.cpp LABEL unit SLOW DecoupledPlan.EveryVehicleArrivesAtThetaStarWithinItsSpeedRange)
cti_add_test(test_simulation test_simulation.cpp LABEL integration SLOW MagiccLab.TenSecondsOfLatencyAtThreeTimesTheSpeedDegradesTheMission Simulator.SameSeedSameRunOtherSeedOtherRun)
cti_add_test(test_centralized test_centralized.cpp LABEL unit SLOW CentralizedTrajectory.SubdivisionsAndMoveLimitKeepThePlanSound CentralizedEnum.SameOptimumAsDecoupledOnRandomInstances CentralizedTrajectory.NeverCostsMoreThanDecoupledOnRandomInstances)
cti_add_test(test_runner test_runner.cpp LABEL integration)
target_link_libraries(test_runner PRIVATE cti::cluster)
# cti run killed at random moments and two runs on one folder: the binary in child processes.
cti_add_test(test_run_faults test_run_faults.cpp LABEL integration SLOW RunStore.KillNineAtRandomMomentsLosesNoCaseAndRecordsNoneTwice)
add_dependencies(test_run_faults cti)
if(CTI_SANITIZE)
  target_compile_definitions(test_run_faults PRIVATE CTI_SANITIZED=1)  # a smaller experiment
endif()
# One ctest for all cases, run alone: it measures the CPU time and memory of `cti validate`.
add_executable(test_reader_bounds test_reader_bounds.cpp)
target_link_libraries(test_reader_bounds PRIVATE GTest::gtest)
target_compile_definitions(test_reader_bounds PRIVATE CTI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CTI_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_compile_options(test_reader_bounds PRIVATE ${CTI_WARNINGS})
if(CTI_SANITIZE)
  target_compile_definitions(test_reader_bounds PRIVATE CTI_SANITIZED=1)
endif()
add_dependencies(test_reader_bounds cti)
add_test(NAME ReaderBounds.TwentyMegabyteInputs COMMAND test_reader_bounds)
set_tests_properties(ReaderBounds.TwentyMegabyteInputs PROPERTIES LABELS integration RUN_SERIAL TRUE)
cti_add_test(test_formulation_conformance test_formulation_conformance.cpp LABEL integration)
cti_add_test(test_records test_records.cpp LABEL unit)
cti_add_test(test_replay test_replay.cpp LABEL unit)
cti_add_test(test_palette test_palette.cpp LABEL unit)
cti_add_test(test_plan_is_the_flight test_plan_is_the_flight.cpp LABEL integration)
cti_add_test(test_completeness test_completeness.cpp LABEL integration SLOW Completeness.NoSafePathRefusalsAreConfirmedByAnIndependentSearch
             Completeness.NoCommonTotRefusalsWithExtensionAreConfirmedByEveryPathLength)
cti_add_test(test_per_vehicle test_per_vehicle.cpp LABEL unit)
cti_add_test(test_interrupt test_interrupt.cpp LABEL integration)
cti_add_test(test_agreement test_agreement.cpp LABEL integration)
cti_add_test(test_input_cases test_input_cases.cpp LABEL integration)
target_link_libraries(test_per_vehicle PRIVATE TBB::tbb)

# The Python module's tests (pytest under Debian's interpreter), one ctest per file, against
# the module and the cti program of this build. Tests marked `slow` in a file get a ctest of
# their own with the label slow.
#   cti_add_python_test(FILE LABEL [SLOW])
if(CTI_BUILD_PYTHON)
  function(cti_add_python_test file label)
    cmake_parse_arguments(PARSE_ARGV 2 arg "SLOW" "" "")
    get_filename_component(stem ${file} NAME_WE)
    string(REGEX REPLACE "^test_" "python_" name ${stem})
    set(env PYTHONPATH=${PROJECT_BINARY_DIR}/experiments/python CTI_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            CTI_BINARY=$<TARGET_FILE:cti> PYTHONDONTWRITEBYTECODE=1)
    set(pytest ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/${file})
    add_test(NAME ${name} COMMAND ${pytest} -m "not slow")
    set_tests_properties(${name} PROPERTIES LABELS ${label} ENVIRONMENT "${env}")
    if(arg_SLOW)
      add_test(NAME ${name}_slow COMMAND ${pytest} -m slow)
      set_tests_properties(${name}_slow PROPERTIES LABELS slow ENVIRONMENT "${env}")
    endif()
  endfunction()
  cti_add_python_test(test_arrays.py unit)
  cti_add_python_test(test_coordination.py unit)
  cti_add_python_test(test_scenario_dict.py unit)
  cti_add_python_test(test_agreement.py integration)
  cti_add_python_test(test_plan_matches_cli.py integration SLOW)
  cti_add_python_test(test_input_errors.py integration)
  cti_add_python_test(test_simulate_matches_cli.py integration)
  cti_add_python_test(test_run_experiment.py integration)
  cti_add_python_test(test_runtime.py integration)
  cti_add_python_test(test_interrupt.py integration)
  cti_add_python_test(test_stubs.py unit)
  cti_add_python_test(test_docs.py integration)
  cti_add_python_test(test_notebooks.py integration SLOW)  # executing them: slow
  cti_add_python_test(test_example.py slow)  # matplotlib and four missions: about 6 s
endif()

# The publication figures (tests/python, pytest) with the system's python3 (Debian's
# python3-matplotlib and friends live there, not in a pyenv or venv interpreter first on PATH).
# Skipped (exit 77) when that interpreter lacks a package; scripts/setup.sh installs them.
find_program(CTI_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(CTI_PYTHON3 python3)
if(CTI_PYTHON3)
  add_test(NAME python_figures COMMAND ${CTI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/run_pytest.py)
  set_tests_properties(python_figures PROPERTIES LABELS slow SKIP_RETURN_CODE 77 TIMEOUT 900
    ENVIRONMENT "CTI_BINARY=$<TARGET_FILE:cti>;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
else()
  message(STATUS "python3 not found: the figure tests (tests/python) are not registered")
endif()

# The fuzz harness: cti_fuzz and the fuzz_smoke test (tests/fuzz).
add_subdirectory(fuzz)

# Mission replays in a real browser (Debian's chromium, headless, driven over WebDriver by the
# standard library): the magicc_lab replay is loaded, seeked and checked pixel by pixel against
# its trajectory.csv; screenshots go to tests/artifacts in the build folder. Skipped (77)
# without chromium, unless CTI_REQUIRE_BROWSER=1 (.ci/run sets it).
if(CTI_PYTHON3)
  add_test(NAME replay_browser COMMAND ${CTI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_replay.py
           --cti $<TARGET_FILE:cti> --scenario ${PROJECT_SOURCE_DIR}/experiments/scenarios/magicc_lab.yaml
           --artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  # At ten times the speed with 5 s of latency, robots enter lethal radii: the hits drawn.
  add_test(NAME replay_browser_hits COMMAND ${CTI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_replay.py
           --cti $<TARGET_FILE:cti> --scenario ${PROJECT_SOURCE_DIR}/experiments/scenarios/magicc_lab.yaml
           --simulate-args "--speed-scale 10 --latency 5" --artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  set_tests_properties(replay_browser replay_browser_hits PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# `cti run` under mpirun (tests/cluster): three ranks give the one-process records; a rank
# killed, a lost rank under --enable-recovery and a SIGTERM to the launcher lose no case and
# record none twice. Registered when cti is built with MPI and mpirun is there.
if(CTI_WITH_MPI AND CTI_MPIEXEC AND CTI_PYTHON3)
  add_test(NAME mpi_run COMMAND ${CTI_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cluster/test_mpi_run.py
           --cti $<TARGET_FILE:cti> --mpirun ${CTI_MPIEXEC}
           --sweep ${CMAKE_CURRENT_SOURCE_DIR}/cluster/sweep.yaml --long ${CMAKE_CURRENT_SOURCE_DIR}/cluster/long_sweep.yaml
           --work ${CMAKE_CURRENT_BINARY_DIR}/mpi_run)
  set_tests_properties(mpi_run PROPERTIES LABELS integration TIMEOUT 900 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
elseif(CTI_WITH_MPI)
  message(STATUS "cti: mpirun or python3 not found: the MPI test (tests/cluster) is not registered")
endif()
