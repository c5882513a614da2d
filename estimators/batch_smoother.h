#pragma once

// Batch smoother: the obstacle's inertial position p fitted to the stored
// bearings and the known UAV positions by weighted nonlinear least squares
// (Ceres, autodiff through BearingOf). Following docs/NOTES.md §5:
//  - residual of bearing k: (wrap(theta(p - X_k) - theta_k), phi(p - X_k) -
//    phi_k) / sigma_k, with sigma_k = sigma(|p_hat - X_k|) of eq 16-17 from
//    the filter's own m0, delta, w_v, frozen at the start of every solve and
//    refreshed between solves (never sigma(|p - X_k|) inside the residual:
//    without its log-determinant term that biases p towards long ranges);
//  - optional Gaussian prior from the first bearing and the range guess
//    (eq 18-19 mapped into F_I), optional robust loss;
//  - first initial guess from the pseudo-linear solution, then warm starts;
//  - covariance (J^T W J)^-1 at the solution, with a rank check.
// Cost per step is bounded by the solve cadence and a sliding window; the
// bearings that leave the window are kept in bins (one residual per
// bin_size bearings, re-linearised at every solve), or folded into a
// Gaussian prior linearised once, or dropped (estimator.smoother.history).
// Every basin_check-th solve also solves from two range hypotheses.
// Ceres stays inside batch_smoother.cc (docs/design.md, Third-party libraries).

#include <Eigen/Core>
#include <memory>
#include <string>

#include "avoidlab/estimators/batch_smoother_options.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"

namespace avoidlab {

class BatchSmoother final : public Estimator {
 public:
  BatchSmoother(const EstimatorBeliefs& options,
                const BatchSmootherOptions& smoother);
  ~BatchSmoother() override;
  BatchSmoother(const BatchSmoother&) = delete;
  BatchSmoother& operator=(const BatchSmoother&) = delete;

  std::string_view name() const override { return "batch_smoother"; }
  // p = uav + range_guess u(first) (eq 18), P = eq 19 mapped into F_I with
  // e_R = RangeScale(range_guess); the first bearing is stored and the
  // range prior centred there.
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  // The object is static: nothing to integrate.
  Status Predict(const UavMotion& motion) override;
  // Stores the bearing; solves every `cadence` updates. A failed or
  // non-converged solve keeps the last good estimate and is counted
  // (failed_solves()); the update itself still returns Ok.
  Status Update(const UavState& uav, const Bearing& measurement) override;
  // p = inertial_point, P = eq 19 mapped at that point (e_R of Initialize),
  // range prior re-centred there. The stored bearings and the marginal prior
  // are kept: they are measurements, not beliefs, and the next solve
  // warm-starts from the point. (The prior re-centred on an average of
  // estimates built from those same bearings counts them twice, but its
  // eq 19 covariance is wide next to the bearings' information.)
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;

  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  NativeEstimate Native() const override;  // x = p, P, both in F_I
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  // The bearing against its prediction from the estimate before the bearing
  // was stored, S = H P H^T + R at that estimate; applied when a solve ran
  // and succeeded on this update.
  const Innovation& LastInnovation() const override;

  // Solves now on the stored bearings (Update calls it every `cadence`
  // updates). On a failed or non-converged solve the estimate is kept, the
  // event counted and the reason returned.
  Status Solve();

  // Solves attempted and solves that failed or did not converge.
  int solves() const;
  int failed_solves() const;
  // Solves whose warm start did not converge and were retried from the
  // pseudo-linear point; Ceres iterations over all solves.
  int retries() const;
  // Basin checks (estimator.smoother.basin_check) whose range hypothesis
  // found a solution of lower negative log-likelihood than the warm start's.
  int basin_switches() const;
  long long iterations() const;
  // Reason of the last failed solve ("" if none).
  const std::string& last_failure() const;
  // Bearings held as residuals (<= window when window > 0) and all bearings
  // since Initialize.
  int stored_bearings() const;
  long long total_bearings() const;
  // lambda_min / lambda_max of the bearings' information (window plus the
  // marginal prior, without the range prior) at the last covariance update;
  // rank_deficient() when it is below min_rank_condition: the bearings alone
  // do not fix the point. The covariance then comes from the range prior, or
  // (prior disabled) eq 19 is added to the information so that the
  // unobservable direction gets the initial uncertainty rather than an
  // inverse of a singular matrix.
  double information_condition() const;
  bool rank_deficient() const;
  // The covariance used the eq 19 fallback because the total information was
  // rank-deficient.
  bool covariance_from_fallback() const;

 private:
  struct Impl;  // Ceres problem, buffers and state (batch_smoother.cc)
  std::unique_ptr<Impl> impl_;
};

}  // namespace avoidlab
