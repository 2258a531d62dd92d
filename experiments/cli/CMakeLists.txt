# The cti program: the command line (CLI11) over the commands library.
add_executable(cti main.cpp)
target_compile_options(cti PRIVATE ${CTI_WARNINGS})
target_link_libraries(cti PRIVATE cti::commands CLI11::CLI11 fmt::fmt TBB::tbb)
# The program sits where it always has: build/experiments/cti.
set_target_properties(cti PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/experiments)
install(TARGETS cti RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
