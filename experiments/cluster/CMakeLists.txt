# `cti run` across the ranks of an MPI launch; without MPI (CTI_WITH_MPI=OFF) the same
# interface with no launch to join.
cti_add_library(cluster STATIC
  SOURCES cluster.cpp
  PUBLIC cti::runner
  PRIVATE fmt::fmt)
if(CTI_WITH_MPI)
  target_link_libraries(cti_cluster PRIVATE MPI::MPI_CXX)
  target_compile_definitions(cti_cluster PRIVATE CTI_HAVE_MPI)
endif()
