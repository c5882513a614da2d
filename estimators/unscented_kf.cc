#include "avoidlab/estimators/unscented_kf.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/estimators/bearing_update.h"
#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

namespace {

// The bearing-aligned coordinates of the relative parametrisations.
constexpr RelativeCoordinates RelativeOfUkf(UkfCoordinates c) {
  return c == UkfCoordinates::kInverseDepth ? RelativeCoordinates::kInverseDepth
                                            : RelativeCoordinates::kSpherical;
}

}  // namespace

template <UkfCoordinates C>
UnscentedKf<C>::UnscentedKf(const EstimatorBeliefs& options,
                            const UkfOptions& ukf,
                            const CartesianEkfOptions& cartesian)
    : options_(options),
      cartesian_(cartesian),
      weights_(UnscentedWeights::Of(ukf)),
      static_motion_(cartesian.q_position),
      bearing_(BearingModel::RangeDependent(options.m0, options.delta,
                                            options.width_of_view_rad())),
      relative_frame_(C != UkfCoordinates::kCartesian ||
                      cartesian.frame == CartesianFrame::kRelative) {}

template <UkfCoordinates C>
std::string_view UnscentedKf<C>::name() const {
  switch (C) {
    case UkfCoordinates::kSpherical:
      return "ukf_spherical";
    case UkfCoordinates::kInverseDepth:
      return "ukf_inverse_depth";
    case UkfCoordinates::kCartesian:
      return "ukf_cartesian";
  }
  return "ukf";
}

template <UkfCoordinates C>
Eigen::Vector3d UnscentedKf<C>::RelativeOf(
    const Eigen::Vector3d& x, const Eigen::Vector3d& uav_position) const {
  if constexpr (C == UkfCoordinates::kCartesian) {
    return relative_frame_ ? x : Eigen::Vector3d(x - uav_position);
  } else {
    return SphericalToCartesian<double>(ToSpherical(RelativeOfUkf(C), x));
  }
}

template <UkfCoordinates C>
Eigen::Vector3d UnscentedKf<C>::StateOf(
    const Eigen::Vector3d& relative,
    const Eigen::Vector3d& uav_position) const {
  if constexpr (C == UkfCoordinates::kCartesian) {
    return relative_frame_ ? relative
                           : Eigen::Vector3d(relative + uav_position);
  } else {
    return FromSpherical(RelativeOfUkf(C),
                         CartesianToSpherical<double>(relative));
  }
}

template <UkfCoordinates C>
Eigen::Matrix3d UnscentedKf<C>::FromSphericalCovariance(
    const Eigen::Matrix3d& M, const Eigen::Vector3d& relative) const {
  const Eigen::Vector3d s = CartesianToSpherical<double>(relative);
  const Eigen::Matrix3d G = C == UkfCoordinates::kCartesian
                                ? SphericalToCartesianJacobian(s)
                                : FromSphericalJacobian(RelativeOfUkf(C), s);
  const Eigen::Matrix3d mapped = G * M * G.transpose();
  return 0.5 * (mapped + mapped.transpose());
}

template <UkfCoordinates C>
Eigen::Matrix3d UnscentedKf<C>::ProcessNoise(const Eigen::Vector3d& relative,
                                             double dt) const {
  if constexpr (C == UkfCoordinates::kCartesian) {
    // As the Cartesian EKF: the static motion model, P += q_position dt I.
    return static_motion_.Noise(dt);
  } else {
    // eq 30 in these coordinates at the interval's start; continuous: the
    // spectral density of eq 23 over dt to first order.
    const Eigen::Matrix3d Q = FromSphericalCovariance(
        Eigen::Vector3d(options_.q_range, options_.q_azimuth,
                        options_.q_elevation)
            .asDiagonal(),
        relative);
    return options_.q_interpretation == NoiseInterpretation::kDiscrete
               ? Q
               : Eigen::Matrix3d(Q * dt);
  }
}

template <UkfCoordinates C>
Eigen::Matrix2d UnscentedKf<C>::MeasurementCovariance(double range) const {
  // eq 28 with m_k of eq 16 at the filter's own range estimate.
  return bearing_.Covariance(range);
}

template <UkfCoordinates C>
Eigen::Vector2d UnscentedKf<C>::MeasurementOf(
    const Eigen::Vector3d& x, const Eigen::Vector3d& uav_position) const {
  if constexpr (C == UkfCoordinates::kCartesian) {
    return bearing_.Predict(RelativeOf(x, uav_position));  // eq 6b-6c
  } else {
    constexpr CoordinateLayout layout = LayoutOf(RelativeOfUkf(C));
    return {x(layout.azimuth), x(layout.elevation)};  // eq 5
  }
}

template <UkfCoordinates C>
void UnscentedKf<C>::WrapAngles(Eigen::Vector3d& x) const {
  for (int j = 0; j < 3; ++j) {
    if (kAngles[j]) x(j) = WrapAngle(x(j));
  }
}

template <UkfCoordinates C>
Status UnscentedKf<C>::CheckState(const Eigen::Vector3d& x,
                                  const Eigen::Vector3d& uav_position,
                                  std::string_view when) const {
  if (!x.allFinite()) {
    return NonFinite(name(), fmt::format("state {}", when));
  }
  if constexpr (C == UkfCoordinates::kInverseDepth) {
    if (!(x(2) > 0.0)) {
      return Status::Error(
          FailureCode::kInvalidState,
          fmt::format("{}: inverse depth {} 1/m not positive {}", name(),
                      FormatReal(x(2)), when));
    }
  }
  // The signed r of the spherical state: r < 0 is a point behind the UAV.
  const double range = C == UkfCoordinates::kCartesian
                           ? RelativeOf(x, uav_position).norm()
                           : ToSpherical(RelativeOfUkf(C), x)(0);
  return CheckRangeEstimate(name(), range, options_.min_range, when);
}

template <UkfCoordinates C>
Status UnscentedKf<C>::Transition(const UavMotion& motion,
                                  Eigen::Vector3d& x) const {
  const double dt = motion.dt;
  if constexpr (C == UkfCoordinates::kCartesian) {
    // Inertial: X_ob' = 0; relative: (X_ob - X)' = -V, exact for a constant
    // acceleration.
    if (relative_frame_) {
      x -= motion.start.velocity * dt + 0.5 * motion.acceleration * (dt * dt);
    }
    return Status::Ok();
  } else {
    // eq 11 (or its inverse-depth form) by RK4, v_rel(tau) = -V(tau).
    constexpr RelativeCoordinates rel = RelativeOfUkf(C);
    const int substeps = options_.rk4_substeps;
    const double h = dt / substeps;
    for (int i = 0; i < substeps; ++i) {
      const double tau = i * h;
      const Eigen::Vector3d v0 = -motion.VelocityAt(tau);
      const Eigen::Vector3d v_half = -motion.VelocityAt(tau + 0.5 * h);
      const Eigen::Vector3d v1 = -motion.VelocityAt(tau + h);
      const Eigen::Vector3d k1 = RelativeDynamics<double>(rel, x, v0);
      const Eigen::Vector3d k2 = RelativeDynamics<double>(
          rel, Eigen::Vector3d(x + 0.5 * h * k1), v_half);
      const Eigen::Vector3d k3 = RelativeDynamics<double>(
          rel, Eigen::Vector3d(x + 0.5 * h * k2), v_half);
      const Eigen::Vector3d k4 =
          RelativeDynamics<double>(rel, Eigen::Vector3d(x + h * k3), v1);
      x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      // Only the mean must be in front of the camera (CheckState). A sigma
      // point at r < 0 is the mirror image r u(theta, phi) of a point behind
      // the UAV, which eq 11 moves correctly (its derivation does not use
      // r > 0), and the inverse-depth dynamics are polynomial in rho, so a
      // point beyond infinity (rho <= 0) is propagated too; a point that
      // reaches r = 0 within the interval makes the rates non-finite.
      if (!x.allFinite()) {
        return Status::Error(
            FailureCode::kNonFinite,
            fmt::format("{}: a sigma point became non-finite in predict "
                        "(it passed through the UAV)",
                        name()));
      }
    }
    return Status::Ok();
  }
}

template <UkfCoordinates C>
Status UnscentedKf<C>::Initialize(const UavState& uav, const Bearing& first,
                                  double range_guess) {
  if (Status s = CheckFiniteBearing(name(), first, "first bearing"); !s.ok())
    return s;
  if (!uav.position.allFinite()) return NonFinite(name(), "UAV position");
  if (Status s = CheckRangeGuess(name(), range_guess, options_.min_range);
      !s.ok())
    return s;
  // eq 18: range from the prior, angles from the first bearing.
  const Eigen::Vector3d s(range_guess, WrapAngle(first.azimuth),
                          first.elevation);
  const Eigen::Vector3d relative = SphericalToCartesian<double>(s);
  const double e_r = options_.RangeScale(range_guess);
  const Eigen::Matrix3d P =
      FromSphericalCovariance(options_.SphericalPrior(e_r), relative);
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(name(), "initial covariance");
  }
  x_ = StateOf(relative, uav.position);
  WrapAngles(x_);
  P_ = P;  // eq 19 mapped
  e_r_ = e_r;
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

template <UkfCoordinates C>
Status UnscentedKf<C>::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(name());
  if (!std::isfinite(motion.dt) || motion.dt < 0.0 ||
      !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return Status::Error(FailureCode::kNonFinite,
                         fmt::format("{}: invalid UAV motion", name()));
  }
  if (options_.rk4_substeps < 1) {
    return Status::Error(
        FailureCode::kPropagator,
        fmt::format("{}: rk4_substeps must be at least 1", name()));
  }
  SigmaSet<3> points;
  if (!DrawSigmaPoints(x_, P_, weights_, points)) {
    return NotPositiveDefinite(name(), "covariance before predict");
  }
  for (int i = 0; i < kSigmaPoints; ++i) {
    Eigen::Vector3d p = points.col(i);
    if (Status s = Transition(motion, p); !s.ok()) return s;
    points.col(i) = p;
  }
  const Eigen::Vector3d x = AngleAwareMean<3>(points, weights_, kAngles);
  Eigen::Matrix3d P =
      CrossCovariance<3, 3>(points, x, kAngles, points, x, kAngles, weights_) +
      ProcessNoise(RelativeOf(x_, motion.start.position), motion.dt);
  P = 0.5 * (P + P.transpose()).eval();
  const Eigen::Vector3d uav_end =
      motion.start.position + motion.start.velocity * motion.dt +
      0.5 * motion.acceleration * (motion.dt * motion.dt);
  if (Status s = CheckState(x, uav_end, "after predict"); !s.ok()) return s;
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(name(), "covariance after predict");
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

template <UkfCoordinates C>
Status UnscentedKf<C>::Update(const UavState& uav, const Bearing& measurement) {
  if (!initialized_) return NotInitialized(name());
  if (Status s = CheckFiniteBearing(name(), measurement, "measurement");
      !s.ok())
    return s;
  if (!uav.position.allFinite()) return NonFinite(name(), "UAV position");
  if (Status s = CheckState(x_, uav.position, "before update"); !s.ok())
    return s;
  SigmaSet<3> points;
  if (!DrawSigmaPoints(x_, P_, weights_, points)) {
    return NotPositiveDefinite(name(), "covariance before update");
  }
  SigmaSet<2> bearings;
  for (int i = 0; i < kSigmaPoints; ++i) {
    const Eigen::Vector3d p = points.col(i);
    if constexpr (C == UkfCoordinates::kCartesian) {
      const Eigen::Vector3d d = RelativeOf(p, uav.position);
      if (!(d.head<2>().norm() > 0.0)) {
        return Status::Error(
            FailureCode::kInvalidState,
            fmt::format("{}: a sigma point's line of sight is vertical, "
                        "azimuth undefined",
                        name()));
      }
    }
    bearings.col(i) = MeasurementOf(p, uav.position);
  }
  Eigen::Vector3d x = x_;
  Eigen::Matrix3d P = P_;
  if (Status s = UnscentedBearingUpdate<3, kSigmaPoints>(
          name(), points, bearings, kAngles, weights_,
          MeasurementCovariance(RelativeOf(x_, uav.position).norm()),  // eq 28
          measurement, x, P, innovation_);
      !s.ok()) {
    return s;
  }
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(name(), "state after update");
  }
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(name(), "covariance after update");
  }
  if (Status s = CheckState(x, uav.position, "after update"); !s.ok()) return s;
  WrapAngles(x);
  x_ = x;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

template <UkfCoordinates C>
Status UnscentedKf<C>::Reinitialize(const UavState& uav,
                                    const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized(name());
  if (!inertial_point.allFinite() || !uav.position.allFinite()) {
    return NonFinite(name(), "re-initialisation point");
  }
  const Eigen::Vector3d relative = inertial_point - uav.position;
  if (Status s = CheckReinitializationRange(name(), relative.norm(),
                                            options_.min_range);
      !s.ok()) {
    return s;
  }
  const Eigen::Matrix3d P =
      FromSphericalCovariance(options_.SphericalPrior(e_r_), relative);
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(name(), "re-initialisation covariance");
  }
  x_ = StateOf(relative, uav.position);
  WrapAngles(x_);
  P_ = P;  // Step 6: eq 19 with the e_R of Initialize
  return Status::Ok();
}

template <UkfCoordinates C>
Eigen::Vector3d UnscentedKf<C>::InertialPosition(const UavState& uav) const {
  return uav.position + RelativeOf(x_, uav.position);
}

template <UkfCoordinates C>
Eigen::Matrix3d UnscentedKf<C>::InertialCovariance(
    const UavState& /*uav*/) const {
  if constexpr (C == UkfCoordinates::kCartesian) {
    return P_;  // the UAV position is known exactly
  } else {
    // To first order, J P J^T with J = d(eq 7)/d(state), as the EKFs.
    constexpr RelativeCoordinates rel = RelativeOfUkf(C);
    Eigen::Matrix3d J = SphericalToCartesianJacobian(ToSpherical(rel, x_));
    if constexpr (C == UkfCoordinates::kInverseDepth) {
      J = J * InverseDepthToSphericalJacobian(x_);
    }
    const Eigen::Matrix3d cov = J * P_ * J.transpose();
    return 0.5 * (cov + cov.transpose());
  }
}

template <UkfCoordinates C>
Eigen::Vector3d UnscentedKf<C>::NativeOf(const UavState& uav,
                                         const Eigen::Vector3d& object) const {
  return StateOf(object - uav.position, uav.position);
}

template class UnscentedKf<UkfCoordinates::kSpherical>;
template class UnscentedKf<UkfCoordinates::kInverseDepth>;
template class UnscentedKf<UkfCoordinates::kCartesian>;

}  // namespace avoidlab
