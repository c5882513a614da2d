# The track metrics: errors, NEES/NIS, sigma bounds and the Cramér-Rao
# bound at every step (an observer of the episode's step view), condensed
# per run into the record, and aggregated per step across runs.
add_library(avoidlab_metrics track_metrics_recorder.cc cramer_rao.cc
                             closest_approach_prediction.cc world_prior.cc
                             posterior_cramer_rao.cc
                             series_aggregate.cc series_table.cc)
add_library(avoidlab::metrics ALIAS avoidlab_metrics)
target_link_libraries(avoidlab_metrics
  PUBLIC avoidlab::episode avoidlab::record avoidlab::config
         nlohmann_json::nlohmann_json
  PRIVATE avoidlab::stats fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
