add_executable(avoidlab main.cc shared_flags.cc flag_parsing.cc commands.cc
                        report.cc tune_command.cc compare_command.cc
                        plot_scripts.cc output_flags.cc
                        replay_command.cc)
target_include_directories(avoidlab PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(avoidlab PRIVATE
                           AVOIDLAB_VERSION="${PROJECT_VERSION}"
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(avoidlab PRIVATE avoidlab::comparison avoidlab::tuning avoidlab::study CLI11::CLI11 fmt::fmt
                                       avoidlab_warnings)
if(TARGET avoidlab_cluster)
  target_link_libraries(avoidlab PRIVATE avoidlab::cluster)
  target_compile_definitions(avoidlab PRIVATE AVOIDLAB_WITH_MPI)
endif()
