add_library(avoidlab_estimators
  estimator.cc estimator_options.cc options_section.cc estimator_registry.cc
  spherical_model.cc inverse_depth_model.cc relative_ekf.cc track.cc
  propagator_factory.cc rk4_propagator.cc cvode_propagator.cc
  cvode_vector_kernels.cc
  discrete_propagator.cc
  cartesian_ekf.cc range_parameterised_ekf.cc unscented_kf.cc
  particle_filter.cc particle_bearing_kernel.cc cv_particle_filter.cc
  batch_smoother.cc pseudo_linear.cc
  bearing_model.cc motion_model.cc moving_object_prior.cc
  gaussian_moving_filter.cc cv_ekf.cc cv_ukf.cc msc_ekf.cc)
add_library(avoidlab::estimators ALIAS avoidlab_estimators)
target_link_libraries(avoidlab_estimators
  PUBLIC avoidlab::plant
  PRIVATE SUNDIALS::cvode Ceres::ceres fmt::fmt $<BUILD_INTERFACE:avoidlab_warnings>)
# Their pimpl structs hold types of the file's anonymous namespace, which a
# unity batch would see as declared in a header (-Wsubobject-linkage); they
# are the two heaviest files anyway, compiled on their own.
set_source_files_properties(cvode_propagator.cc batch_smoother.cc PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON)
# The particle filter's loops vectorise only where a compare-and-select may
# be evaluated in every lane: no floating-point traps are observed and no
# errno is set (neither changes a value). Compiled on its own so that the
# flags stay in it.
set_source_files_properties(particle_bearing_kernel.cc PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON
                            COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")

# The built-in estimators, in the order `avoidlab estimators` lists them. A
# line names the registration function its source defines in
# avoidlab::builtin (docs/estimators.md, Adding an estimator); the registry
# calls them in this order (builtin_estimators.cc is generated from them).
set(_avoidlab_builtin_functions "")
function(avoidlab_builtin_estimator function source)
  target_sources(avoidlab_estimators PRIVATE ${source})
  set(_avoidlab_builtin_functions ${_avoidlab_builtin_functions} ${function}
      PARENT_SCOPE)
endfunction()
avoidlab_builtin_estimator(SphericalEkfRegistration registered/spherical_ekf.cc)
avoidlab_builtin_estimator(CartesianEkfRegistration registered/cartesian_ekf.cc)
avoidlab_builtin_estimator(BatchSmootherRegistration registered/batch_smoother.cc)
avoidlab_builtin_estimator(InverseDepthEkfRegistration registered/inverse_depth_ekf.cc)
avoidlab_builtin_estimator(IteratedEkfRegistration registered/iterated_ekf.cc)
avoidlab_builtin_estimator(SphericalUkfRegistration registered/ukf_spherical.cc)
avoidlab_builtin_estimator(InverseDepthUkfRegistration registered/ukf_inverse_depth.cc)
avoidlab_builtin_estimator(CartesianUkfRegistration registered/ukf_cartesian.cc)
avoidlab_builtin_estimator(RangeParameterisedEkfRegistration registered/rp_ekf.cc)
avoidlab_builtin_estimator(ParticleFilterRegistration registered/particle_filter.cc)
avoidlab_builtin_estimator(CvEkfRegistration registered/cv_ekf.cc)
avoidlab_builtin_estimator(RangeParameterisedCvEkfRegistration registered/rp_cv_ekf.cc)
avoidlab_builtin_estimator(CvParticleFilterRegistration registered/cv_particle_filter.cc)
avoidlab_builtin_estimator(CvUkfRegistration registered/cv_ukf.cc)
avoidlab_builtin_estimator(MscEkfRegistration registered/msc_ekf.cc)

set(AVOIDLAB_BUILTIN_DECLARATIONS "")
set(AVOIDLAB_BUILTIN_CALLS "")
foreach(f IN LISTS _avoidlab_builtin_functions)
  string(APPEND AVOIDLAB_BUILTIN_DECLARATIONS "EstimatorRegistration ${f}();\n")
  string(APPEND AVOIDLAB_BUILTIN_CALLS "  all.push_back(builtin::${f}());\n")
endforeach()
configure_file(builtin_estimators.cc.in
               ${CMAKE_CURRENT_BINARY_DIR}/builtin_estimators.cc @ONLY)
target_sources(avoidlab_estimators
               PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_estimators.cc)
