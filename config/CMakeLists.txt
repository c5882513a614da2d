# The configuration as plain data: one declared section per component, the
# TOML and JSON forms, --set and typed key access, the key listing.
add_library(avoidlab_config config.cc config_reader.cc config_writer.cc
                            toml_text.cc config_access.cc
                            sim_options.cc tuning_options.cc compare_options.cc)
add_library(avoidlab::config ALIAS avoidlab_config)
target_link_libraries(avoidlab_config
  PUBLIC avoidlab::association avoidlab::estimators avoidlab::guidance
         avoidlab::plant
         nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
