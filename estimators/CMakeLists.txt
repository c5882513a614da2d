add_library(avoidlab_estimators estimator_options.cc propagator_factory.cc
                                spherical_model.cc rk4_propagator.cc
                                spherical_ekf.cc track.cc registry.cc)
add_library(avoidlab::estimators ALIAS avoidlab_estimators)
target_link_libraries(avoidlab_estimators PUBLIC avoidlab::plant
                      PRIVATE avoidlab_warnings)
