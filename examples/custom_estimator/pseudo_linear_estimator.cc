#include "pseudo_linear_estimator.h"

#include <avoidlab/estimators/bearing_jacobian.h>
#include <avoidlab/plant/bearing.h>
#include <avoidlab/plant/spherical.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <string>

namespace pseudo_linear {

using avoidlab::Bearing;
using avoidlab::FailureCode;
using avoidlab::Status;
using avoidlab::UavState;

namespace {

Status Fail(FailureCode code, const std::string& what) {
  return Status::Error(code, "pseudo_linear: " + what);
}

bool Finite(const Bearing& b) {
  return std::isfinite(b.azimuth) && std::isfinite(b.elevation);
}

// a1 = (sin theta, -cos theta, 0) and a2 = (sin phi cos theta,
// sin phi sin theta, -cos phi): the unit normals of the line of sight
// (theta, phi), horizontal and vertical.
struct Equations {
  Eigen::Vector3d azimuth;
  Eigen::Vector3d elevation;
};
Equations EquationsOf(double theta, double phi) {
  const double st = std::sin(theta), ct = std::cos(theta);
  const double sp = std::sin(phi), cp = std::cos(phi);
  return {{st, -ct, 0.0}, {sp * ct, sp * st, -cp}};
}

}  // namespace

PseudoLinearEstimator::PseudoLinearEstimator(
    const avoidlab::EstimatorBeliefs& shared,
    const PseudoLinearOptions& options)
    : shared_(shared), options_(options) {}

Status PseudoLinearEstimator::StartAt(const UavState& uav,
                                      const Eigen::Vector3d& point) {
  const Eigen::Vector3d relative = point - uav.position;
  if (!(relative.norm() >= shared_.min_range)) {
    return Fail(FailureCode::kRangeBelowMinimum,
                "start point closer than estimator.min_range");
  }
  // The eq 19 prior mapped into Cartesian coordinates, as information.
  const Eigen::Matrix3d P0 = shared_.CartesianPrior(relative, e_r_);
  const Eigen::LLT<Eigen::Matrix3d> llt(P0);
  if (llt.info() != Eigen::Success) {
    return Fail(FailureCode::kNotPositiveDefinite,
                "prior not positive definite");
  }
  information_ = options_.prior_weight * llt.solve(Eigen::Matrix3d::Identity());
  information_ = 0.5 * (information_ + information_.transpose());
  equations_ = information_;
  right_side_ = information_ * point;
  return Solve("at the start");
}

Status PseudoLinearEstimator::Solve(const char* when) {
  const Eigen::LLT<Eigen::Matrix3d> llt(information_);
  if (llt.info() != Eigen::Success) {
    return Fail(FailureCode::kNotPositiveDefinite,
                std::string("information not positive definite ") + when);
  }
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(equations_);
  const Eigen::Vector3d p = lu.solve(right_side_);
  Eigen::Matrix3d P = llt.solve(Eigen::Matrix3d::Identity());
  P = 0.5 * (P + P.transpose());
  if (!p.allFinite() || !P.allFinite()) {
    return Fail(FailureCode::kNonFinite, std::string("estimate ") + when);
  }
  p_ = p;
  P_ = P;
  return Status::Ok();
}

Status PseudoLinearEstimator::Initialize(const UavState& uav,
                                         const Bearing& first,
                                         double range_guess) {
  if (!Finite(first) || !uav.position.allFinite()) {
    return Fail(FailureCode::kNonFinite, "non-finite first bearing or UAV");
  }
  if (!(range_guess >= shared_.min_range)) {
    return Fail(FailureCode::kRangeBelowMinimum, "range guess below min_range");
  }
  // Steps 1-2 of the paper: the range guess along the first bearing.
  e_r_ = shared_.RangeScale(range_guess);
  const Eigen::Vector3d point =
      uav.position + avoidlab::SphericalToCartesian<double>(Eigen::Vector3d(
                         range_guess, first.azimuth, first.elevation));
  innovation_ = {};
  initialized_ = false;
  if (Status s = StartAt(uav, point); !s.ok()) return s;
  initialized_ = true;
  return Status::Ok();
}

Status PseudoLinearEstimator::Predict(const avoidlab::UavMotion& motion) {
  if (!initialized_) return Fail(FailureCode::kInvalidState, "not initialised");
  if (!(motion.dt >= 0.0)) {
    return Fail(FailureCode::kNonFinite, "invalid prediction interval");
  }
  // A static object: the position does not move; only old information
  // fades, Lambda and eta by the same factor, so p stays.
  if (options_.half_life > 0.0) {
    const double keep = std::exp2(-motion.dt / options_.half_life);
    information_ *= keep;
    equations_ *= keep;
    right_side_ *= keep;
    return Solve("after forgetting");
  }
  return Status::Ok();
}

Status PseudoLinearEstimator::Update(const UavState& uav,
                                     const Bearing& measurement) {
  if (!initialized_) return Fail(FailureCode::kInvalidState, "not initialised");
  if (!Finite(measurement) || !uav.position.allFinite()) {
    return Fail(FailureCode::kNonFinite, "non-finite bearing or UAV position");
  }
  const Eigen::Vector3d d = p_ - uav.position;
  const double range = d.norm();
  if (!(range >= shared_.min_range)) {
    return Fail(FailureCode::kRangeBelowMinimum,
                "range estimate below estimator.min_range");
  }
  // The innovation and its covariance against the bearing model (for NIS).
  const double sigma = avoidlab::BearingNoiseSigma(
      range, shared_.m0, shared_.delta, shared_.width_of_view_rad());
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * (sigma * sigma);
  const Eigen::Matrix<double, 2, 3> H = avoidlab::BearingJacobian<double>(d);
  const Eigen::Vector2d h = avoidlab::BearingOf<double>(d);
  innovation_ = {
      Eigen::Vector2d(avoidlab::WrapAngle(measurement.azimuth - h(0)),
                      measurement.elevation - h(1)),
      H * P_ * H.transpose() + R, true, false};
  // The two pseudo-linear equations of the measured bearing, their
  // instruments (of the predicted bearing h), and the approximately
  // maximum-likelihood weights at the current range.
  const Equations a = EquationsOf(measurement.azimuth, measurement.elevation);
  const Equations g =
      options_.instrumental_variables ? EquationsOf(h(0), h(1)) : a;
  const double s1 = range * std::cos(h(1)) * sigma;
  const double s2 = range * sigma;
  if (!(s1 > 0.0) || !(s2 > 0.0)) {
    return Fail(FailureCode::kInvalidState,
                "bearing along the vertical or zero noise: no weight");
  }
  const double w1 = 1.0 / (s1 * s1);
  const double w2 = 1.0 / (s2 * s2);
  const Eigen::Matrix3d E = w1 * g.azimuth * a.azimuth.transpose() +
                            w2 * g.elevation * a.elevation.transpose();
  equations_ += E;
  right_side_ += E * uav.position;
  information_ += w1 * g.azimuth * g.azimuth.transpose() +
                  w2 * g.elevation * g.elevation.transpose();
  if (Status s = Solve("after update"); !s.ok()) return s;
  innovation_.applied = true;
  return Status::Ok();
}

Status PseudoLinearEstimator::Reinitialize(
    const UavState& uav, const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return Fail(FailureCode::kInvalidState, "not initialised");
  if (!inertial_point.allFinite() || !uav.position.allFinite()) {
    return Fail(FailureCode::kNonFinite, "non-finite re-initialisation point");
  }
  // Steps 5-6 of the paper: restart at the point with the initial prior.
  innovation_ = {};
  return StartAt(uav, inertial_point);
}

}  // namespace pseudo_linear
