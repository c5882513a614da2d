# Every estimator test in one binary (compiled in unity batches): the
# models and Jacobians, each estimator, the propagators, the track, and the
# typed conformance suite over all nine.
avoidlab_test(test_estimators
  SOURCES spherical_model_test.cc spherical_ekf_test.cc track_test.cc
          propagator_test.cc cartesian_ekf_test.cc batch_smoother_test.cc
          conformance_test.cc inverse_depth_ekf_test.cc iterated_ekf_test.cc
          ukf_test.cc rp_ekf_test.cc particle_filter_test.cc cv_ekf_test.cc
          moving_conformance_test.cc moving_object_prior_test.cc
          particle_bearing_kernel_test.cc
  LIBS avoidlab::estimators avoidlab::testing)
# Smaller batches than the default 8: the conformance suite alone is the
# heaviest file, and one batch of eight took 138 s under the sanitizers, the
# whole build's critical path.
set_target_properties(test_estimators PROPERTIES UNITY_BUILD_BATCH_SIZE 4)
