# The one place MPI is used (docs/mpi.md).
add_library(avoidlab_cluster mpi_runs.cc)
add_library(avoidlab::cluster ALIAS avoidlab_cluster)
target_link_libraries(avoidlab_cluster
  PUBLIC avoidlab::study
  PRIVATE MPI::MPI_CXX fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
