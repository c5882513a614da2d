# The config: TOML and JSON round trips, every error path naming its key,
# the input limits, the generated key table of docs/config.md.
avoidlab_test(test_config
  SOURCES config_io_test.cc config_io_limits_test.cc
  LIBS avoidlab::config)
target_compile_definitions(test_config PRIVATE
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The estimator registry as a plug-in sees it (own binary: its
# registrations stay out of the other suites).
avoidlab_test(test_estimator_registry
  SOURCES estimator_registry_test.cc
  LIBS avoidlab::tuning)
