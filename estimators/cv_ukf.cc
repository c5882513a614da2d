#include "avoidlab/estimators/cv_ukf.h"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/moving_object_prior.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {
namespace {

constexpr std::string_view kCvUkf = "cv_ukf";
constexpr std::array<bool, 6> kCartesianState = {false, false, false,
                                                 false, false, false};
constexpr std::array<bool, 2> kBearingPair = {true, false};  // azimuth wraps

}  // namespace

CvUkf::CvUkf(const EstimatorBeliefs& shared, const UkfOptions& ukf,
             const MovingObjectOptions& model)
    : shared_(shared),
      model_(model),
      weights_(UnscentedWeights::Of(ukf, kStates)),
      motion_(MotionBelief(model)),
      bearing_(MakeBearingModel(shared, model)) {}

Status CvUkf::Start(const UavState& uav, const Eigen::Vector3d& relative) {
  const Matrix6 P = PriorStateCovariance(shared_, model_, uav, relative, e_r_);
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(kCvUkf,
                               "initial covariance (first bearing on the "
                               "vertical?)");
  }
  x_.head<3>() = uav.position + relative;
  x_.tail<3>() = PriorVelocity(model_, uav, relative);
  P_ = P;
  return Status::Ok();
}

Status CvUkf::Initialize(const UavState& uav, const Bearing& first,
                         double range_guess) {
  if (Status s = CheckFiniteBearing(kCvUkf, first, "first bearing"); !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(kCvUkf, "UAV position");
  if (Status s = CheckRangeGuess(kCvUkf, range_guess, shared_.min_range);
      !s.ok()) {
    return s;
  }
  // eq 18: the range guess along the first bearing.
  const Eigen::Vector3d relative = SphericalToCartesian<double>(
      Eigen::Vector3d(range_guess, first.azimuth, first.elevation));
  e_r_ = shared_.RangeScale(range_guess);
  if (Status s = Start(uav, relative); !s.ok()) return s;
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

Status CvUkf::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(kCvUkf);
  if (!std::isfinite(motion.dt) || motion.dt < 0.0 ||
      !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return Status::Error(FailureCode::kNonFinite, "cv_ukf: invalid UAV motion");
  }
  // The motion model is linear: the unscented prediction of its sigma
  // points is F x, F P F^T + Q exactly.
  Vector6 x = x_;
  Matrix6 P = P_;
  motion_.Predict(motion.dt, x, P);
  const Eigen::Vector3d uav_after =
      motion.start.position + motion.start.velocity * motion.dt +
      0.5 * motion.acceleration * (motion.dt * motion.dt);
  if (Status s = CheckRangeEstimate(kCvUkf, (x.head<3>() - uav_after).norm(),
                                    shared_.min_range, "after predict");
      !s.ok()) {
    return s;
  }
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(kCvUkf, "state after predict");
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

Status CvUkf::Update(const UavState& uav, const Bearing& measurement) {
  if (!initialized_) return NotInitialized(kCvUkf);
  if (Status s = CheckFiniteBearing(kCvUkf, measurement, "measurement");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(kCvUkf, "UAV position");
  const double range = (x_.head<3>() - uav.position).norm();
  if (Status s =
          CheckRangeEstimate(kCvUkf, range, shared_.min_range, "before update");
      !s.ok()) {
    return s;
  }
  SigmaSet<kStates, kPoints> points;
  if (!DrawSigmaPoints(x_, P_, weights_, points)) {
    return NotPositiveDefinite(kCvUkf, "covariance before update");
  }
  SigmaSet<2, kPoints> bearings;
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector3d d = points.col(i).head<3>() - uav.position;
    if (!(d.head<2>().norm() > 0.0)) {
      return Status::Error(FailureCode::kInvalidState,
                           "cv_ukf: a sigma point's line of sight is "
                           "vertical, azimuth undefined");
    }
    bearings.col(i) = bearing_.Predict(d);  // eq 6b-6c
  }
  const Eigen::Vector2d predicted =
      AngleAwareMean<2>(bearings, weights_, kBearingPair);
  const Eigen::Matrix2d S =
      CrossCovariance<2, 2>(bearings, predicted, kBearingPair, bearings,
                            predicted, kBearingPair, weights_) +
      bearing_.Covariance(range);
  const Eigen::Matrix<double, 6, 2> P_xz = CrossCovariance<6, 2>(
      points, x_, kCartesianState, bearings, predicted, kBearingPair, weights_);
  const Eigen::Vector2d nu = BearingModel::Innovation(measurement, predicted);
  innovation_ = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(kCvUkf, "innovation covariance");
  }
  const Eigen::Matrix<double, 6, 2> K =
      S_llt.solve(P_xz.transpose()).transpose();
  const Vector6 x = x_ + K * nu;
  Matrix6 P = P_ - K * S * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(kCvUkf, "state after update");
  }
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(kCvUkf, "covariance after update");
  }
  if (Status s = CheckRangeEstimate(kCvUkf, (x.head<3>() - uav.position).norm(),
                                    shared_.min_range, "after update");
      !s.ok()) {
    return s;
  }
  x_ = x;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

Status CvUkf::Reinitialize(const UavState& uav,
                           const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized(kCvUkf);
  if (!inertial_point.allFinite() || !uav.position.allFinite()) {
    return NonFinite(kCvUkf, "re-initialisation point");
  }
  const Eigen::Vector3d relative = inertial_point - uav.position;
  if (Status s = CheckReinitializationRange(kCvUkf, relative.norm(),
                                            shared_.min_range);
      !s.ok()) {
    return s;
  }
  return Start(uav, relative);
}

NativeVector CvUkf::NativeOfState(const UavState&,
                                  const Eigen::Vector3d& position,
                                  const Eigen::Vector3d& velocity) const {
  NativeVector x(6);
  x << position, velocity;
  return x;
}

}  // namespace avoidlab
