avoidlab_test(test_estimators
  SOURCES spherical_model_test.cc spherical_ekf_test.cc track_test.cc
  LIBS avoidlab::estimators)
