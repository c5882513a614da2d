# The command line as a library (avoidlab::cli, RunCommandLine in
# command_line.h) and the `avoidlab` program, its built-in-estimators main.
add_library(avoidlab_cli command_line.cc shared_flags.cc flag_parsing.cc
                         commands.cc tune_command.cc
                         compare_command.cc plot_scripts.cc data_files.cc
                         output_flags.cc replay_command.cc
                         study_recording.cc studies_command.cc
                         report_command.cc)
add_library(avoidlab::cli ALIAS avoidlab_cli)
target_link_libraries(avoidlab_cli
  PUBLIC avoidlab::html_report avoidlab::database avoidlab::comparison avoidlab::tuning
         avoidlab::study
  PRIVATE CLI11::CLI11 fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
if(TARGET avoidlab_mpi)
  target_link_libraries(avoidlab_cli PUBLIC avoidlab::mpi)
  target_compile_definitions(avoidlab_cli PRIVATE AVOIDLAB_WITH_MPI)
endif()

add_executable(avoidlab main.cc)
target_link_libraries(avoidlab PRIVATE avoidlab::cli $<BUILD_INTERFACE:avoidlab_warnings>)
# Installed, the program finds its plot scripts in ../share/avoidlab; the
# build tree (build/<preset>/cli/avoidlab) gets the same layout through a
# link to experiments/plots.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/avoidlab)
if(NOT EXISTS ${PROJECT_BINARY_DIR}/share/avoidlab/plots)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/experiments/plots
       ${PROJECT_BINARY_DIR}/share/avoidlab/plots SYMBOLIC)
endif()
