avoidlab_test(test_metrics
  SOURCES cramer_rao_test.cc series_aggregate_test.cc range_bias_test.cc
          posterior_cramer_rao_test.cc closest_approach_prediction_test.cc
  LIBS avoidlab::metrics)
