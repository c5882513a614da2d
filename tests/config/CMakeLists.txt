# The config: TOML and JSON round trips, every error path naming its key,
# the input limits, the generated key table of docs/config.md.
avoidlab_test(test_config
  SOURCES config_io_test.cc config_io_limits_test.cc
  LIBS avoidlab::config)
target_compile_definitions(test_config PRIVATE
                           AVOIDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
