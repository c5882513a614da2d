# One episode: the driver of the closed loop and of a log's replay, the
# track bank, the measurement sources (simulated camera, bearing log), the
# step view its observers see, the trace and the bearing-log recorder.
add_library(avoidlab_episode flight.cc episode.cc replay.cc
                             encounter_outcome.cc track_bank.cc
                             simulated_camera.cc logged_measurements.cc
                             bearing_log.cc bearing_log_recorder.cc
                             estimator_fault_seam.cc trace_writer.cc
                             moving_objects.cc scripted_pilot.cc
                             delayed_measurements.cc associator.cc)
add_library(avoidlab::episode ALIAS avoidlab_episode)
target_link_libraries(avoidlab_episode
  PUBLIC avoidlab::association avoidlab::config avoidlab::record
         avoidlab::estimators
         avoidlab::guidance avoidlab::plant
  PRIVATE fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
