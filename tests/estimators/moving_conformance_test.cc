// The moving-state conformance suite (avoidlab/testing/
// moving_estimator_conformance.h, installed for plug-in authors) over the
// built-in estimators of a moving object: the traits say which options
// each runs with, the motion model it then believes, and how its update is
// checked.

#include <gtest/gtest.h>

#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/cv_ekf.h"
#include "avoidlab/estimators/cv_particle_filter.h"
#include "avoidlab/estimators/cv_ukf.h"
#include "avoidlab/estimators/moving_object_options.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/estimators/range_parameterised_ekf_options.h"
#include "avoidlab/testing/moving_estimator_conformance.h"

namespace avoidlab {
namespace {

using testing_support::MovingUpdate;
constexpr double kQ = 1e-4;  // the filters' white-acceleration density

EstimatorOptions MovingOptions(double sigma_deg) {
  EstimatorOptions o;
  MovingObjectOptions& model = o.Section<MovingObjectOptions>();
  model.noise_model = BearingNoiseModel::kConstant;
  model.sigma_deg = sigma_deg;
  model.q = kQ;
  return o;
}

ObjectMotionModel MovingMotion() {
  return {ObjectMotion::kNearlyConstantVelocity, kQ};
}

// The bearing model's Jacobian, the one the EKFs use, as d/d[p; v].
Eigen::Matrix<double, 2, 6> BearingModelJacobian(
    const testing_support::Vector6& x, const UavState& uav) {
  const BearingModel model(BearingNoiseModel::kConstant, 20.0, 0.99, 2.0, 0.01);
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H.leftCols<3>() = model.Jacobian(x.head<3>() - uav.position);
  return H;
}

struct CvEkfTraits {
  using Estimator = CvEkf;
  static constexpr std::string_view kName = "cv_ekf";
  static EstimatorOptions Options(double sigma_deg) {
    return MovingOptions(sigma_deg);
  }
  static ObjectMotionModel Motion() { return MovingMotion(); }
  static Eigen::Matrix<double, 2, 6> MeasurementJacobian(
      const testing_support::Vector6& x, const UavState& uav) {
    return BearingModelJacobian(x, uav);
  }
  static constexpr MovingUpdate kUpdate = MovingUpdate::kLinearised;
};

struct RpCvEkfTraits {
  using Estimator = RangeParameterisedCvEkf;
  static constexpr std::string_view kName = "rp_cv_ekf";
  static EstimatorOptions Options(double sigma_deg) {
    return MovingOptions(sigma_deg);
  }
  // A bank of one filter is that filter's Kalman step.
  static EstimatorOptions KalmanStepOptions(double sigma_deg) {
    EstimatorOptions o = MovingOptions(sigma_deg);
    o.Section<RangeParameterisedEkfOptions>().components = 1;
    return o;
  }
  static ObjectMotionModel Motion() { return MovingMotion(); }
  static Eigen::Matrix<double, 2, 6> MeasurementJacobian(
      const testing_support::Vector6& x, const UavState& uav) {
    return BearingModelJacobian(x, uav);
  }
  static constexpr MovingUpdate kUpdate = MovingUpdate::kLinearised;
};

struct CvUkfTraits {
  using Estimator = CvUkf;
  static constexpr std::string_view kName = "cv_ukf";
  static EstimatorOptions Options(double sigma_deg) {
    return MovingOptions(sigma_deg);
  }
  static ObjectMotionModel Motion() { return MovingMotion(); }
  static constexpr MovingUpdate kUpdate = MovingUpdate::kUnscented;
};

// 1000 particles, two noisy flights: a 6-D cloud of bearings 0.2 deg apart
// converges to metres, not to the noise-free truth.
struct CvParticleFilterTraits {
  using Estimator = CvParticleFilter;
  static constexpr std::string_view kName = "cv_particle_filter";
  static EstimatorOptions Options(double sigma_deg) {
    return MovingOptions(sigma_deg);
  }
  static ObjectMotionModel Motion() { return MovingMotion(); }
  static constexpr MovingUpdate kUpdate = MovingUpdate::kSampled;
  static constexpr double kConvergenceNoiseDeg = 0.2;
  static constexpr double kConvergenceTolerance = 20.0;
  static constexpr int kSpdRuns = 2;
};

}  // namespace
}  // namespace avoidlab

AVOIDLAB_MOVING_ESTIMATOR_CONFORMANCE(Builtin, avoidlab::CvEkfTraits,
                                      avoidlab::RpCvEkfTraits,
                                      avoidlab::CvUkfTraits,
                                      avoidlab::CvParticleFilterTraits);
