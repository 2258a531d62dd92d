# The cti command line. CLI11 is confined to main.cpp; the commands are a library so that
# tests can call them in-process too.
cti_add_library(cli STATIC
  SOURCES commands.cpp simulate_command.cpp simulation_overrides.cpp compare_command.cpp run_command.cpp
  PUBLIC cti::report
  PRIVATE fmt::fmt)

add_executable(cti main.cpp)
target_compile_options(cti PRIVATE ${CTI_WARNINGS})
target_link_libraries(cti PRIVATE cti::cli CLI11::CLI11 fmt::fmt TBB::tbb)
# The program sits where it always has: build/experiments/cti.
set_target_properties(cti PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/experiments)
install(TARGETS cti RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
