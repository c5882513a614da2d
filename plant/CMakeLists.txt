add_library(avoidlab_plant uav.cc camera.cc random_streams.cc process_noise.cc
                           object_motion.cc intruder_encounter.cc scripted_encounter.cc
                           scenario.cc navigation_error.cc)
add_library(avoidlab::plant ALIAS avoidlab_plant)
target_link_libraries(avoidlab_plant PUBLIC avoidlab::common Eigen3::Eigen
                      PRIVATE $<BUILD_INTERFACE:avoidlab_warnings>)
