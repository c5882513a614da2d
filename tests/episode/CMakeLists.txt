# Bearing logs and their replay against the closed loop, the open-loop
# belief source.
avoidlab_test(test_episode
  SOURCES bearing_log_test.cc replay_test.cc truth_with_tracks_test.cc
          shared_beliefs_test.cc moving_world_test.cc
          encounter_measures_test.cc simulated_camera_test.cc
          delayed_measurements_test.cc navigation_episode_test.cc
          clutter_test.cc associator_test.cc prerun_weave_episode_test.cc
  LIBS avoidlab::episode avoidlab::metrics)
# Guidance on the true positions over many runs (label closed_loop).
avoidlab_test(test_closed_loop
  SOURCES closed_loop_truth_test.cc
  LIBS avoidlab::episode
  LABEL closed_loop)
