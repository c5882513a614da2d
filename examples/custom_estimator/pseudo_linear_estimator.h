#pragma once

// A recursive pseudo-linear estimator (PLE) of a stationary object's
// inertial position p from bearings taken at known UAV positions X. Each
// bearing (theta, phi) gives two equations that are linear in p,
//   a1 . (p - X) = 0,  a1 = (sin theta, -cos theta, 0),
//   a2 . (p - X) = 0,  a2 = (sin phi cos theta, sin phi sin theta, -cos phi),
// the distances of p off the measured line of sight. They are accumulated
// in information form with the weights that make them approximately
// maximum likelihood, 1 / (r cos(phi) sigma)^2 and 1 / (r sigma)^2 at the
// current range estimate r and the filter's own noise model sigma(r)
// (avoidlab's eq 16-17), on top of the eq 19 prior:
//   Lambda += sum w a a^T,  eta += sum w a a^T X,  p = Lambda^-1 eta.
// The plain PLE is biased: the noise enters the coefficients a1, a2, and
// the noise squared in the normal equations pulls p towards the UAV (from
// bearings taken at one point, every measured line passes through X, so
// X fits them all). The instrumental-variable PLE (the default) multiplies
// each equation by the instrument g, the same vector of the bearing
// predicted from the estimate, instead of a itself:
//   Lambda_iv += sum w g a^T,  eta_iv += sum w g a^T X,  Lambda_iv p = eta_iv,
// and g is uncorrelated with the noise in a. The reported covariance is
// the inverse of the information the instruments carry,
//   P = (Lambda_0 + sum w g g^T)^-1,
// the Cramer-Rao-type bound of the linearised problem. With a bearing
// equal to its prediction g = a and the update is the information form of
// the Kalman update.

#include <avoidlab/estimators/estimator.h>
#include <avoidlab/estimators/estimator_options.h>

#include <Eigen/Core>

#include "pseudo_linear_options.h"

namespace pseudo_linear {

class PseudoLinearEstimator final : public avoidlab::Estimator {
 public:
  PseudoLinearEstimator(const avoidlab::EstimatorBeliefs& shared,
                        const PseudoLinearOptions& options);

  std::string_view name() const override { return "pseudo_linear"; }
  avoidlab::Status Initialize(const avoidlab::UavState& uav,
                              const avoidlab::Bearing& first,
                              double range_guess) override;
  avoidlab::Status Predict(const avoidlab::UavMotion& motion) override;
  avoidlab::Status Update(const avoidlab::UavState& uav,
                          const avoidlab::Bearing& measurement) override;
  avoidlab::Status Reinitialize(const avoidlab::UavState& uav,
                                const Eigen::Vector3d& inertial_point) override;
  Eigen::Vector3d InertialPosition(const avoidlab::UavState&) const override {
    return p_;
  }
  Eigen::Matrix3d InertialCovariance(const avoidlab::UavState&) const override {
    return P_;
  }
  avoidlab::NativeEstimate Native() const override { return {p_, P_}; }
  Eigen::Vector3d NativeOf(const avoidlab::UavState&,
                           const Eigen::Vector3d& object) const override {
    return object;  // the native state is the inertial position
  }
  const avoidlab::Innovation& LastInnovation() const override {
    return innovation_;
  }

 private:
  // The equations and information from the eq 19 prior at `point` seen
  // from `uav`.
  avoidlab::Status StartAt(const avoidlab::UavState& uav,
                           const Eigen::Vector3d& point);
  // p and P from the equations and the information.
  avoidlab::Status Solve(const char* when);

  avoidlab::EstimatorBeliefs shared_;
  PseudoLinearOptions options_;
  double e_r_ = 0.0;  // e_R of eq 19 [m]
  bool initialized_ = false;
  // Lambda_iv and eta_iv (the equations) and Lambda (the covariance's).
  Eigen::Matrix3d equations_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right_side_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d information_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  avoidlab::Innovation innovation_;
};

}  // namespace pseudo_linear
