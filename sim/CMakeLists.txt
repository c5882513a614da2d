add_library(avoidlab_sim sim_options.cc config.cc config_io.cc episode.cc
                         summary.cc monte_carlo.cc run_table.cc
                         output_files.cc trace_writer.cc study.cc
                         tuning_options.cc compare_options.cc config_access.cc progress_line.cc
                         simulated_camera.cc track_bank.cc
                         memory_estimate.cc stop_signal.cc output_directory.cc
                         runs_csv_reader.cc estimator_fault_seam.cc
                         bearing_log.cc bearing_log_recorder.cc
                         logged_measurements.cc encounter_outcome.cc
                         replay.cc episode_codec.cc
                         metrics/chi_square_band.cc metrics/cramer_rao.cc
                         metrics/track_metrics_recorder.cc
                         metrics/series_aggregate.cc)
add_library(avoidlab::sim ALIAS avoidlab_sim)
target_link_libraries(avoidlab_sim
  PUBLIC avoidlab::estimators avoidlab::guidance avoidlab::plant
         nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt Boost::headers avoidlab_warnings)
# Build and version information for manifest.json.
set_source_files_properties(output_files.cc PROPERTIES COMPILE_DEFINITIONS
  "AVOIDLAB_GIT_HASH=\"${AVOIDLAB_GIT_HASH}\";AVOIDLAB_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";AVOIDLAB_VERSION=\"${PROJECT_VERSION}\"")
