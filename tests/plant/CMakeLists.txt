avoidlab_test(test_plant
  SOURCES spherical_test.cc camera_test.cc random_streams_test.cc
          scenario_test.cc uav_test.cc
  LIBS avoidlab::plant)
