#include "estimators/spherical_ekf.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <utility>

#include "estimators/estimator_checks.h"
#include "estimators/propagator_factory.h"
#include "plant/spherical.h"

namespace avoidlab {

namespace {

// C of eq 5 and eq 24: the bearing picks (theta, phi) out of the state.
Eigen::Matrix<double, 2, 3> MeasurementMatrix() {
  Eigen::Matrix<double, 2, 3> C;
  C << 0.0, 1.0, 0.0,  //
      0.0, 0.0, 1.0;
  return C;
}

}  // namespace

SphericalEkf::SphericalEkf(const EstimatorOptions& options)
    : SphericalEkf(options, MakeSphericalPropagator(options)) {}

SphericalEkf::SphericalEkf(const EstimatorOptions& options,
                           std::unique_ptr<SphericalPropagator> propagator)
    : options_(options), propagator_(std::move(propagator)) {
  // Q of eq 30. For the continuous interpretation it is the spectral density
  // of eq 23. For the discrete one it is the per-interval covariance: Predict
  // then integrates eq 23 with Q_c = 0 and adds Q once after propagation
  // (P_k = Phi P Phi^T + Q), which is the definition of a per-step Q.
  Q_c_ = Eigen::Vector3d(options_.q_range, options_.q_azimuth,
                         options_.q_elevation)
             .asDiagonal();
}

Eigen::Matrix3d SphericalEkf::InitialCovariance() const {
  return options_.SphericalPrior(e_r_);  // eq 19
}

Eigen::Matrix2d SphericalEkf::MeasurementCovariance(double range) const {
  // eq 28 with m_k of eq 16 at the filter's own range estimate
  // (docs/NOTES.md §5).
  const double sigma = BearingNoiseSigma(range, options_.m0, options_.delta,
                                         options_.width_of_view_rad());
  return Eigen::Matrix2d::Identity() * (sigma * sigma);
}

Status SphericalEkf::Initialize(const UavState& /*uav*/, const Bearing& first,
                                double range_guess) {
  if (!propagator_)
    return Status::Error(FailureCode::kInvalidState,
                         "spherical_ekf: no propagator");
  if (Status s = CheckFiniteBearing("spherical_ekf", first, "first bearing");
      !s.ok())
    return s;
  if (Status s =
          CheckRangeGuess("spherical_ekf", range_guess, options_.min_range);
      !s.ok())
    return s;
  // eq 18: range from the prior, angles from the first bearing.
  x_ = Eigen::Vector3d(range_guess, WrapAngle(first.azimuth), first.elevation);
  e_r_ = options_.e_r_fraction * range_guess;
  P_ = InitialCovariance();  // eq 19
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

Status SphericalEkf::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized("spherical_ekf");
  const bool discrete =
      options_.q_interpretation == NoiseInterpretation::kDiscrete;
  const Eigen::Matrix3d Q_c = discrete ? Eigen::Matrix3d::Zero().eval() : Q_c_;
  // Work on copies so a failed step leaves the last good estimate in place.
  Eigen::Vector3d x = x_;
  Eigen::Matrix3d P = P_;
  if (Status s = propagator_->Propagate(motion, Q_c, x, P); !s.ok()) return s;
  if (discrete && motion.dt > 0.0) P += Q_c_;
  if (Status s = CheckRangeEstimate("spherical_ekf", x(0), options_.min_range,
                                    "after predict");
      !s.ok()) {
    return s;
  }
  x(1) = WrapAngle(x(1));
  x_ = x;
  P_ = P;
  return Status::Ok();
}

Status SphericalEkf::Update(const UavState& /*uav*/,
                            const Bearing& measurement) {
  if (!initialized_) return NotInitialized("spherical_ekf");
  if (Status s =
          CheckFiniteBearing("spherical_ekf", measurement, "measurement");
      !s.ok())
    return s;
  const Eigen::Matrix<double, 2, 3> C = MeasurementMatrix();
  const Eigen::Matrix2d R = MeasurementCovariance(x_(0));  // eq 28
  // Innovation Y_k - h(x^-) of eq 25, azimuth wrapped to (-pi, pi].
  const Eigen::Vector2d nu(WrapAngle(measurement.azimuth - x_(1)),
                           measurement.elevation - x_(2));
  // eq 24: K = P^- C^T S^-1 with S = C P^- C^T + R, by Cholesky; since S and
  // P are symmetric, K^T = S^-1 (C P^-).
  const Eigen::Matrix2d S = C * P_ * C.transpose() + R;
  innovation_ = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite("spherical_ekf", "innovation covariance");
  }
  const Eigen::Matrix<double, 3, 2> K = S_llt.solve(C * P_).transpose();
  Eigen::Vector3d x = x_ + K * nu;  // eq 25
  // eq 26, Joseph form.
  const Eigen::Matrix3d I_KC = Eigen::Matrix3d::Identity() - K * C;
  Eigen::Matrix3d P = I_KC * P_ * I_KC.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite("spherical_ekf", "state after update");
  }
  if (Eigen::LLT<Eigen::Matrix3d>(P).info() != Eigen::Success) {
    return Status::Error(
        FailureCode::kNotPositiveDefinite,
        "spherical_ekf: covariance not positive definite after update");
  }
  if (Status s = CheckRangeEstimate("spherical_ekf", x(0), options_.min_range,
                                    "after update");
      !s.ok()) {
    return s;
  }
  x(1) = WrapAngle(x(1));
  x_ = x;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

Status SphericalEkf::Reinitialize(const UavState& uav,
                                  const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized("spherical_ekf");
  if (!inertial_point.allFinite()) {
    return NonFinite("spherical_ekf", "re-initialisation point");
  }
  // eq 21: back to F_U, then to spherical coordinates.
  const Eigen::Vector3d x =
      CartesianToSpherical<double>(inertial_point - uav.position);
  if (Status s =
          CheckReinitializationRange("spherical_ekf", x(0), options_.min_range);
      !s.ok()) {
    return s;
  }
  x_ = x;
  P_ = InitialCovariance();  // Step 6: eq 19 with the e_R of Initialize
  return Status::Ok();
}

Eigen::Vector3d SphericalEkf::NativeOf(const UavState& uav,
                                       const Eigen::Vector3d& object) const {
  return CartesianToSpherical<double>(object - uav.position);  // eq 6
}

Eigen::Vector3d SphericalEkf::InertialPosition(const UavState& uav) const {
  return uav.position + SphericalToCartesian<double>(x_);  // eq 20
}

Eigen::Matrix3d SphericalEkf::InertialCovariance(
    const UavState& /*uav*/) const {
  // J = d(eq 7)/d(r, theta, phi); the UAV position is known exactly.
  const Eigen::Matrix3d J = SphericalToCartesianJacobian(x_);
  const Eigen::Matrix3d cov = J * P_ * J.transpose();
  return 0.5 * (cov + cov.transpose());
}

}  // namespace avoidlab
