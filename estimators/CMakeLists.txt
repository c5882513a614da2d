add_library(avoidlab_estimators spherical_model.cc rk4_propagator.cc
                                spherical_ekf.cc track.cc)
add_library(avoidlab::estimators ALIAS avoidlab_estimators)
target_link_libraries(avoidlab_estimators PUBLIC avoidlab::plant
                      PRIVATE avoidlab_warnings)
