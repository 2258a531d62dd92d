# The cti subcommands, free of any command-line parsing library: the cti program, the Python
# module and the tests call them in-process.
cti_add_library(commands STATIC
  SOURCES commands.cpp simulate_command.cpp simulation_overrides.cpp compare_command.cpp run_command.cpp publication_figures.cpp
  PUBLIC cti::report
  PRIVATE cti::cluster fmt::fmt)
# Where `cti run` looks for the package cti.figures (publication_figures.hpp).
set_source_files_properties(publication_figures.cpp PROPERTIES COMPILE_DEFINITIONS
  "CTI_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";CTI_INSTALL_DATADIR=\"${CMAKE_INSTALL_DATADIR}\"")
# The package cti.figures (in the pure-Python part of cti) with its palette, for `cti run` of
# an installed cti, and the script that runs it by hand: share/cti/python/cti and
# share/cti/figures.py.
install(FILES ${PROJECT_SOURCE_DIR}/scripts/figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/cti)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/python/cti DESTINATION ${CMAKE_INSTALL_DATADIR}/cti/python
        FILES_MATCHING PATTERN "*.py" PATTERN "*.json" PATTERN "__pycache__" EXCLUDE)
