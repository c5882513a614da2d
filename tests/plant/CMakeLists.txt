avoidlab_test(test_plant
  SOURCES spherical_test.cc camera_test.cc random_streams_test.cc
          scenario_test.cc uav_test.cc object_motion_test.cc
          intruder_encounter_test.cc scripted_encounter_test.cc
          navigation_error_test.cc
  LIBS avoidlab::plant)
