# The cti command line. CLI11 is confined to main.cpp; the commands are a library so that
# tests can call them in-process too.
cti_add_library(cli STATIC
  SOURCES commands.cpp simulate_command.cpp simulation_overrides.cpp compare_command.cpp run_command.cpp publication_figures.cpp
  PUBLIC cti::report
  PRIVATE cti::cluster fmt::fmt)
# Where `cti run` looks for scripts/figures.py (publication_figures.hpp).
set_source_files_properties(publication_figures.cpp PROPERTIES COMPILE_DEFINITIONS
  "CTI_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";CTI_INSTALL_DATADIR=\"${CMAKE_INSTALL_DATADIR}\"")

add_executable(cti main.cpp)
target_compile_options(cti PRIVATE ${CTI_WARNINGS})
target_link_libraries(cti PRIVATE cti::cli CLI11::CLI11 fmt::fmt TBB::tbb)
# The program sits where it always has: build/experiments/cti.
set_target_properties(cti PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/experiments)
install(TARGETS cti RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The publication-figure script and the package it runs (cti.figures, in the pure-Python part
# of cti), for `cti run` of an installed cti: share/cti/python/cti, where the script looks.
install(FILES ${PROJECT_SOURCE_DIR}/scripts/figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/cti)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/python/cti DESTINATION ${CMAKE_INSTALL_DATADIR}/cti/python
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
