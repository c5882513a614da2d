avoidlab_test(test_sim
  SOURCES config_io_test.cc success_bands_test.cc summary_test.cc
          monte_carlo_test.cc paper_configs_test.cc
          chi_square_band_test.cc cramer_rao_test.cc truth_with_tracks_test.cc
          range_bias_test.cc
          series_aggregate_test.cc config_io_limits_test.cc
          fault_injection_test.cc bearing_log_test.cc replay_test.cc
  LIBS avoidlab::sim)
target_compile_definitions(test_sim PRIVATE
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

avoidlab_test(test_closed_loop
  SOURCES closed_loop_truth_test.cc
  LIBS avoidlab::sim
  LABEL closed_loop)

# The strict flag-value parser of the command line (apps/), built here so
# it runs without the apps (the sanitizer preset builds no apps).
avoidlab_test(test_flag_parsing
  SOURCES flag_parsing_test.cc ${PROJECT_SOURCE_DIR}/apps/flag_parsing.cc
  LIBS avoidlab::common)
