add_library(avoidlab_estimators
  estimator.cc estimator_options.cc registry.cc
  spherical_model.cc inverse_depth_model.cc relative_ekf.cc track.cc
  propagator_factory.cc rk4_propagator.cc cvode_propagator.cc
  cvode_vector_kernels.cc
  discrete_propagator.cc
  cartesian_ekf.cc unscented_kf.cc
  batch_smoother.cc pseudo_linear.cc)
add_library(avoidlab::estimators ALIAS avoidlab_estimators)
target_link_libraries(avoidlab_estimators
  PUBLIC avoidlab::plant
  PRIVATE SUNDIALS::cvode Ceres::ceres fmt::fmt avoidlab_warnings)
# Their pimpl structs hold types of the file's anonymous namespace, which a
# unity batch would see as declared in a header (-Wsubobject-linkage); they
# are the two heaviest files anyway, compiled on their own.
set_source_files_properties(cvode_propagator.cc batch_smoother.cc PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON)
