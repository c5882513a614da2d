#include "avoidlab/estimators/relative_ekf.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <utility>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/propagator_factory.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

namespace {

constexpr bool IsSpherical(RelativeCoordinates c) {
  return c == RelativeCoordinates::kSpherical;
}

// C of eq 5 and eq 24: the bearing picks (theta, phi) out of the state.
Eigen::Matrix<double, 2, 3> MeasurementMatrix(const CoordinateLayout& layout) {
  Eigen::Matrix<double, 2, 3> C = Eigen::Matrix<double, 2, 3>::Zero();
  C(0, layout.azimuth) = 1.0;
  C(1, layout.elevation) = 1.0;
  return C;
}

}  // namespace

template <RelativeCoordinates C, bool kIterated>
RelativeEkf<C, kIterated>::RelativeEkf(const EstimatorBeliefs& options,
                                       const IteratedEkfOptions& iterated)
    : RelativeEkf(options, MakeRelativePropagator(options, C), iterated) {}

template <RelativeCoordinates C, bool kIterated>
RelativeEkf<C, kIterated>::RelativeEkf(
    const EstimatorBeliefs& options,
    std::unique_ptr<RelativePropagator> propagator,
    const IteratedEkfOptions& iterated)
    : options_(options),
      iterated_(iterated),
      propagator_(std::move(propagator)),
      bearing_(BearingModel::RangeDependent(options.m0, options.delta,
                                            options.width_of_view_rad())) {
  // Q of eq 30. For the continuous interpretation it is the spectral density
  // of eq 23. For the discrete one it is the per-interval covariance: Predict
  // then integrates eq 23 with Q_c = 0 and adds Q once after propagation
  // (P_k = Phi P Phi^T + Q), which is the definition of a per-step Q.
  Q_c_ = Eigen::Vector3d(options_.q_range, options_.q_azimuth,
                         options_.q_elevation)
             .asDiagonal();
}

template <RelativeCoordinates C, bool kIterated>
std::string_view RelativeEkf<C, kIterated>::name() const {
  if constexpr (kIterated) return "iterated_ekf";
  return IsSpherical(C) ? "spherical_ekf" : "inverse_depth_ekf";
}

template <RelativeCoordinates C, bool kIterated>
Eigen::Matrix3d RelativeEkf<C, kIterated>::FromSphericalCovariance(
    const Eigen::Matrix3d& M, const Eigen::Vector3d& s) {
  if constexpr (IsSpherical(C)) {
    return M;
  } else {
    const Eigen::Matrix3d G = FromSphericalJacobian(C, s);
    const Eigen::Matrix3d mapped = G * M * G.transpose();
    return 0.5 * (mapped + mapped.transpose());
  }
}

template <RelativeCoordinates C, bool kIterated>
Eigen::Matrix3d RelativeEkf<C, kIterated>::InitialCovariance() const {
  // eq 19; inverse depth: var(rho) = a1 e_R^2 / r^4 at the current range.
  return FromSphericalCovariance(options_.SphericalPrior(e_r_),
                                 ToSpherical(C, x_));
}

template <RelativeCoordinates C, bool kIterated>
Eigen::Matrix2d RelativeEkf<C, kIterated>::MeasurementCovariance(
    double range) const {
  // eq 28 with m_k of eq 16 at the filter's own range estimate
  // (docs/NOTES.md §5).
  return bearing_.Covariance(range);
}

template <RelativeCoordinates C, bool kIterated>
Status RelativeEkf<C, kIterated>::CheckDepth(const Eigen::Vector3d& x,
                                             const char* when) const {
  if constexpr (!IsSpherical(C)) {
    // rho <= 0 puts the object at or beyond infinity: no range to report.
    if (!(x(kLayout.depth) > 0.0)) {
      return Status::Error(
          FailureCode::kInvalidState,
          fmt::format("{}: inverse depth {} 1/m not positive {}", name(),
                      FormatReal(x(kLayout.depth)), when));
    }
  }
  return CheckRangeEstimate(name(), ToSpherical(C, x)(0), options_.min_range,
                            when);
}

template <RelativeCoordinates C, bool kIterated>
Status RelativeEkf<C, kIterated>::Initialize(const UavState& /*uav*/,
                                             const Bearing& first,
                                             double range_guess) {
  if (!propagator_)
    return Status::Error(FailureCode::kInvalidState,
                         fmt::format("{}: no propagator", name()));
  if (Status s = CheckFiniteBearing(name(), first, "first bearing"); !s.ok())
    return s;
  if (Status s = CheckRangeGuess(name(), range_guess, options_.min_range);
      !s.ok())
    return s;
  // eq 18: range from the prior, angles from the first bearing.
  x_ = FromSpherical(C, Eigen::Vector3d(range_guess, WrapAngle(first.azimuth),
                                        first.elevation));
  e_r_ = options_.RangeScale(range_guess);
  P_ = InitialCovariance();  // eq 19
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

template <RelativeCoordinates C, bool kIterated>
Status RelativeEkf<C, kIterated>::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(name());
  const bool discrete =
      options_.q_interpretation == NoiseInterpretation::kDiscrete;
  // Q of eq 30 in these coordinates, at the interval's start.
  const Eigen::Matrix3d Q = FromSphericalCovariance(Q_c_, ToSpherical(C, x_));
  const Eigen::Matrix3d Q_c = discrete ? Eigen::Matrix3d::Zero().eval() : Q;
  // Work on copies so a failed step leaves the last good estimate in place.
  Eigen::Vector3d x = x_;
  Eigen::Matrix3d P = P_;
  if (Status s = propagator_->Propagate(motion, Q_c, x, P); !s.ok()) return s;
  if (discrete && motion.dt > 0.0) P += Q;
  if (Status s = CheckDepth(x, "after predict"); !s.ok()) return s;
  x(kLayout.azimuth) = WrapAngle(x(kLayout.azimuth));
  x_ = x;
  P_ = P;
  return Status::Ok();
}

template <RelativeCoordinates C, bool kIterated>
Status RelativeEkf<C, kIterated>::Update(const UavState& /*uav*/,
                                         const Bearing& measurement) {
  if (!initialized_) return NotInitialized(name());
  if (Status s = CheckFiniteBearing(name(), measurement, "measurement");
      !s.ok())
    return s;
  const Eigen::Matrix<double, 2, 3> H = MeasurementMatrix(kLayout);
  const Eigen::Matrix2d R = MeasurementCovariance(Range());  // eq 28
  // Innovation Y_k - h(x^-) of eq 25, azimuth wrapped to (-pi, pi].
  const Eigen::Vector2d nu(WrapAngle(measurement.azimuth - x_(kLayout.azimuth)),
                           measurement.elevation - x_(kLayout.elevation));
  // eq 24: K = P^- C^T S^-1 with S = C P^- C^T + R, by Cholesky; since S and
  // P are symmetric, K^T = S^-1 (C P^-).
  const Eigen::Matrix2d S = H * P_ * H.transpose() + R;
  innovation_ = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(name(), "innovation covariance");
  }
  Eigen::Matrix<double, 3, 2> K = S_llt.solve(H * P_).transpose();
  Eigen::Vector3d x = x_ + K * nu;  // eq 25
  last_iterations_ = 1;
  Eigen::Matrix2d R_used = R;
  if constexpr (kIterated) {
    // Gauss-Newton on the MAP cost |x - x^-|^2_{P^-} + |z - C x|^2_{R(x)}.
    // C is linear, so each step is x^- + K_i nu with K_i from R_k at the
    // previous iterate's range (eq 28); stop when the range settles, when
    // an iterate leaves min_range (R_k is not defined there), or at the
    // step limit.
    for (int i = 1; i < iterated_.max_iterations; ++i) {
      const double range = ToSpherical(C, x)(0);
      if (!(range >= options_.min_range)) break;
      const Eigen::Matrix2d R_i = MeasurementCovariance(range);
      const Eigen::LLT<Eigen::Matrix2d> llt(H * P_ * H.transpose() + R_i);
      if (llt.info() != Eigen::Success) {
        return NotPositiveDefinite(name(), "iterated innovation covariance");
      }
      K = llt.solve(H * P_).transpose();
      const Eigen::Vector3d next = x_ + K * nu;
      R_used = R_i;
      ++last_iterations_;
      const double change = std::abs(ToSpherical(C, next)(0) - range);
      x = next;
      if (change <= iterated_.range_tolerance * range) break;
    }
  }
  // eq 26, Joseph form.
  const Eigen::Matrix3d I_KC = Eigen::Matrix3d::Identity() - K * H;
  Eigen::Matrix3d P = I_KC * P_ * I_KC.transpose() + K * R_used * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(name(), "state after update");
  }
  if (Eigen::LLT<Eigen::Matrix3d>(P).info() != Eigen::Success) {
    return Status::Error(
        FailureCode::kNotPositiveDefinite,
        fmt::format("{}: covariance not positive definite after update",
                    name()));
  }
  if (Status s = CheckDepth(x, "after update"); !s.ok()) return s;
  x(kLayout.azimuth) = WrapAngle(x(kLayout.azimuth));
  x_ = x;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

template <RelativeCoordinates C, bool kIterated>
Status RelativeEkf<C, kIterated>::Reinitialize(
    const UavState& uav, const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized(name());
  if (!inertial_point.allFinite()) {
    return NonFinite(name(), "re-initialisation point");
  }
  // eq 21: back to F_U, then to spherical coordinates.
  const Eigen::Vector3d s =
      CartesianToSpherical<double>(inertial_point - uav.position);
  if (Status st = CheckReinitializationRange(name(), s(0), options_.min_range);
      !st.ok()) {
    return st;
  }
  x_ = FromSpherical(C, s);
  P_ = InitialCovariance();  // Step 6: eq 19 with the e_R of Initialize
  return Status::Ok();
}

template <RelativeCoordinates C, bool kIterated>
Eigen::Vector3d RelativeEkf<C, kIterated>::NativeOf(
    const UavState& uav, const Eigen::Vector3d& object) const {
  return FromSpherical(C, CartesianToSpherical<double>(object - uav.position));
}

template <RelativeCoordinates C, bool kIterated>
Eigen::Vector3d RelativeEkf<C, kIterated>::InertialPosition(
    const UavState& uav) const {
  return uav.position + SphericalToCartesian<double>(ToSpherical(C, x_));
}

template <RelativeCoordinates C, bool kIterated>
Eigen::Matrix3d RelativeEkf<C, kIterated>::InertialCovariance(
    const UavState& /*uav*/) const {
  // J = d(eq 7)/d(state); the UAV position is known exactly.
  Eigen::Matrix3d J = SphericalToCartesianJacobian(ToSpherical(C, x_));
  if constexpr (!IsSpherical(C)) J = J * InverseDepthToSphericalJacobian(x_);
  const Eigen::Matrix3d cov = J * P_ * J.transpose();
  return 0.5 * (cov + cov.transpose());
}

template class RelativeEkf<RelativeCoordinates::kSpherical>;
template class RelativeEkf<RelativeCoordinates::kInverseDepth>;
template class RelativeEkf<RelativeCoordinates::kSpherical, true>;

}  // namespace avoidlab
