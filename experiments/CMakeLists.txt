# The research tools on top of the planners, one folder and one (static) library each:
# records (data model and result files) <- figures <- replay <- runner <- cluster (MPI) <- report
# <- commands (the subcommands) <- cli (the cti program)
#                               <- python (the Python module, on the same commands).
add_subdirectory(records)
add_subdirectory(figures)
add_subdirectory(replay)
add_subdirectory(runner)
add_subdirectory(cluster)
add_subdirectory(report)
add_subdirectory(commands)
add_subdirectory(cli)
if(CTI_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(CTI_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
