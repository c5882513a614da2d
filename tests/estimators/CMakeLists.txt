avoidlab_test(test_estimators
  SOURCES spherical_model_test.cc spherical_ekf_test.cc track_test.cc
  LIBS avoidlab::estimators)
avoidlab_test(test_propagators SOURCES propagator_test.cc
              LIBS avoidlab::estimators)
avoidlab_test(test_cartesian_ekf SOURCES cartesian_ekf_test.cc
              LIBS avoidlab::estimators)
avoidlab_test(test_batch_smoother SOURCES batch_smoother_test.cc
              LIBS avoidlab::estimators)
avoidlab_test(test_estimator_conformance SOURCES conformance_test.cc
              LIBS avoidlab::estimators)
avoidlab_test(test_inverse_depth_ekf SOURCES inverse_depth_ekf_test.cc
              LIBS avoidlab::estimators)
avoidlab_test(test_iterated_ekf SOURCES iterated_ekf_test.cc
              LIBS avoidlab::estimators)
avoidlab_test(test_ukf SOURCES ukf_test.cc LIBS avoidlab::estimators)
