// The moving-state conformance suite (avoidlab/testing/
// moving_estimator_conformance.h, installed for plug-in authors) over the
// built-in estimators of a moving object: the traits say which options
// each runs with, the motion model it then believes, and how its update is
// checked.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/cv_ekf.h"
#include "avoidlab/estimators/cv_particle_filter.h"
#include "avoidlab/estimators/cv_ukf.h"
#include "avoidlab/estimators/moving_object_options.h"
#include "avoidlab/estimators/msc_ekf.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/estimators/range_parameterised_ekf_options.h"
#include "avoidlab/testing/moving_estimator_conformance.h"

namespace avoidlab {
namespace {

using testing_support::MovingUpdate;
constexpr double kQ = 1e-4;  // the filters' white-acceleration density

// What every built-in's traits share: the options believing a constant
// bearing noise and the filters' white acceleration, and that motion model.
struct BuiltinMovingTraits {
  static EstimatorOptions Options(double sigma_deg) {
    EstimatorOptions o;
    MovingObjectOptions& model = o.Section<MovingObjectOptions>();
    model.noise_model = BearingNoiseModel::kConstant;
    model.sigma_deg = sigma_deg;
    model.q = kQ;
    return o;
  }
  static ObjectMotionModel Motion() {
    return {ObjectMotion::kNearlyConstantVelocity, kQ};
  }
};

// The bearing model's Jacobian, the one the EKFs use, as d/d[p; v].
Eigen::Matrix<double, 2, 6> BearingModelJacobian(
    const testing_support::Vector6& x, const UavState& uav) {
  const BearingModel model(BearingNoiseModel::kConstant, 20.0, 0.99, 2.0, 0.01);
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H.leftCols<3>() = model.Jacobian(x.head<3>() - uav.position);
  return H;
}

struct CvEkfTraits : BuiltinMovingTraits {
  using Estimator = CvEkf;
  static constexpr std::string_view kName = "cv_ekf";
  static Eigen::Matrix<double, 2, 6> MeasurementJacobian(
      const testing_support::Vector6& x, const UavState& uav) {
    return BearingModelJacobian(x, uav);
  }
  static constexpr MovingUpdate kUpdate = MovingUpdate::kLinearised;
};

struct RpCvEkfTraits : BuiltinMovingTraits {
  using Estimator = RangeParameterisedCvEkf;
  static constexpr std::string_view kName = "rp_cv_ekf";
  // A bank of one filter is that filter's Kalman step.
  static EstimatorOptions KalmanStepOptions(double sigma_deg) {
    EstimatorOptions o = Options(sigma_deg);
    o.Section<RangeParameterisedEkfOptions>().components = 1;
    return o;
  }
  static Eigen::Matrix<double, 2, 6> MeasurementJacobian(
      const testing_support::Vector6& x, const UavState& uav) {
    return BearingModelJacobian(x, uav);
  }
  static constexpr MovingUpdate kUpdate = MovingUpdate::kLinearised;
};

struct CvUkfTraits : BuiltinMovingTraits {
  using Estimator = CvUkf;
  static constexpr std::string_view kName = "cv_ukf";
  static constexpr MovingUpdate kUpdate = MovingUpdate::kUnscented;
};

// Modified spherical coordinates: the bearing is two of its components.
struct MscEkfTraits : BuiltinMovingTraits {
  using Estimator = MscEkf;
  static constexpr std::string_view kName = "msc_ekf";
  static Eigen::Vector2d Measure(const testing_support::Vector6& y,
                                 const UavState&) {
    return y.segment<2>(3);
  }
  static Eigen::Matrix<double, 2, 6> MeasurementJacobian(
      const testing_support::Vector6&, const UavState&) {
    Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
    H(0, 3) = 1.0;
    H(1, 4) = 1.0;
    return H;
  }
  static constexpr MovingUpdate kUpdate = MovingUpdate::kLinearised;
};

// 1000 particles, two noisy flights: a 6-D cloud of bearings 0.2 deg apart
// converges to metres, not to the noise-free truth.
struct CvParticleFilterTraits : BuiltinMovingTraits {
  using Estimator = CvParticleFilter;
  static constexpr std::string_view kName = "cv_particle_filter";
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
                                      avoidlab::MscEkfTraits,
                                      avoidlab::CvParticleFilterTraits);

namespace avoidlab {
namespace {

// y of a hand-worked relative state, and back: d = (300, 400, 0) m,
// d_dot = (-4, 3, 0) m/s: r = 500, theta_dot = (300 * 3 + 400 * 4) / 500^2
// = 0.01 rad/s, r_dot = 0, level.
TEST(MscEkf, CoordinatesOfAHandWorkedStateAndBack) {
  MscEkf::Vector6 q;
  q << 300.0, 400.0, 0.0, -4.0, 3.0, 0.0;
  const MscEkf::Vector6 y = MscEkf::FromRelative(q);
  EXPECT_NEAR(y(0), 0.01, 1e-15);
  EXPECT_NEAR(y(1), 0.0, 1e-15);
  EXPECT_NEAR(y(2), 0.0, 1e-15);
  EXPECT_NEAR(y(3), std::atan2(400.0, 300.0), 1e-15);
  EXPECT_NEAR(y(4), 0.0, 1e-15);
  EXPECT_NEAR(y(5), 1.0 / 500.0, 1e-15);
  EXPECT_LT((MscEkf::ToRelative(y) - q).norm(), 1e-12);
  // A climbing, receding object: the round trip and the Jacobian of the map
  // back against central differences.
  q << -250.0, 120.0, -60.0, 7.0, -2.0, 1.5;
  const MscEkf::Vector6 y2 = MscEkf::FromRelative(q);
  EXPECT_LT((MscEkf::ToRelative(y2) - q).norm(), 1e-10);
  const MscEkf::Matrix6 J = MscEkf::ToRelativeJacobian(y2);
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6 * std::max(1e-3, std::abs(y2(j)));
    MscEkf::Vector6 up = y2, down = y2;
    up(j) += h;
    down(j) -= h;
    const MscEkf::Vector6 column =
        (MscEkf::ToRelative(up) - MscEkf::ToRelative(down)) / (2.0 * h);
    EXPECT_LT((J.col(j) - column).norm(), 1e-5 * std::max(1.0, column.norm()))
        << j;
  }
}

}  // namespace
}  // namespace avoidlab
