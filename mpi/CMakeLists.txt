# The one place MPI is used (docs/mpi.md).
add_library(avoidlab_mpi mpi_runs.cc)
add_library(avoidlab::mpi ALIAS avoidlab_mpi)
target_link_libraries(avoidlab_mpi
  PUBLIC avoidlab::study
  PRIVATE MPI::MPI_CXX fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
