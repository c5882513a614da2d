#pragma once

// Options of the CVODE propagator of the spherical EKF ([estimator.cvode]).
// CVODE integrates the joint (x, P) system of eq 22-23 over each prediction
// interval. The measurement update changes (x, P) between intervals, so
// every interval is a restart (CVodeReInit, order 1). The defaults were
// chosen with the benchmark suite (benchmarks/propagator_benchmark.cc,
// docs/NOTES.md §6): Adams with the fixed-point corrector and no linear solver,
// the 6 unique entries of P, CVODE's own first-step estimate at one restart
// in 11 (reused in between), error weights computed once per interval, one
// corrector iteration per step, and rtol 1e-9, the loosest tolerance whose
// worst covariance error over the flight envelope (the pre-run at ~400 m and
// a manoeuvring pass at ~30-90 m) stays below RK4's worst one.

#include <array>
#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// Linear multistep family (CVodeCreate).
enum class CvodeMethod { kAdams = 0, kBdf = 1 };
inline constexpr std::array<std::string_view, 2> kCvodeMethodNames = {"adams",
                                                                      "bdf"};

// Nonlinear solver of the implicit corrector. Newton uses the analytic
// Jacobian of the joint system through a SUNDIALS dense linear solver.
enum class CvodeNonlinearSolver { kFixedPoint = 0, kNewton = 1 };
inline constexpr std::array<std::string_view, 2> kCvodeNonlinearSolverNames = {
    "fixed_point", "newton"};

// Which entries of P are integrated: the 6 unique ones of the symmetric
// matrix, or all 9 (symmetrised after each interval).
enum class CvodeCovariance { kSymmetric = 0, kFull = 1 };
inline constexpr std::array<std::string_view, 2> kCvodeCovarianceNames = {
    "symmetric", "full"};

struct CvodeOptions {
  CvodeMethod method = CvodeMethod::kAdams;
  CvodeNonlinearSolver nonlinear_solver = CvodeNonlinearSolver::kFixedPoint;
  // Error weight of component i is 1 / (rtol s_i + atol) with the natural
  // scale s_i = |r| for the range, 1 rad for the angles and
  // sqrt(|P_ii P_jj|) for P_ij, so rtol is a relative error of the range
  // and of every covariance entry in units of the standard deviations.
  double rtol = 1e-9;
  double atol = 1e-15;
  // First step of every interval [s] (capped at the interval); 0 lets
  // CVODE estimate it at each restart (a few extra RHS evaluations).
  double initial_step = 0.0;
  // Start every interval after the first with the step CVODE proposed
  // after the first step of the previous interval (an order-1 step, which
  // suits a restart), instead of initial_step. Saves the estimate's RHS
  // evaluations but the larger first step costs accuracy (benchmarks).
  bool reuse_step = false;
  // With initial_step = 0 and reuse_step off: CVODE estimates the first
  // step at one restart in first_step_reuse + 1 (the estimate costs 2-4
  // RHS evaluations), and the restarts in between start with
  // first_step_factor times that estimate. The factor is a margin for the
  // dynamics speeding up as the range shrinks since the estimate. The local
  // error test still accepts or shrinks every step, so this moves cost,
  // not the error control. 0 = estimate at every restart.
  int first_step_reuse = 10;
  double first_step_factor = 0.7;
  // Compute the error weights once per interval, at its start, instead of
  // at every internal step (their scales |r| and sqrt(|P_ii P_jj|) change
  // by well under 1 % over 0.02 s); they are computed again when |r| or a
  // P_ii has moved by more than a factor of 2 (a pass that grazes the
  // estimate).
  bool freeze_error_weights = true;
  // Largest method order; 0 = the method's default (Adams 12, BDF 5).
  // Values above the method's maximum are capped at it.
  int max_order = 0;
  // Internal steps allowed per interval before CV_TOO_MUCH_WORK.
  int max_steps = 500;
  CvodeCovariance covariance = CvodeCovariance::kSymmetric;
  // Safety factor of the corrector convergence test relative to the local
  // error test (CVodeSetNonlinConvCoef). The fixed-point iteration contracts
  // by about h |A| ~ 1e-3 per iteration here, so one iteration per step
  // meets the test at 1.0 without changing the accuracy (benchmarks).
  double nonlinear_convergence_coef = 1.0;
  // When an interval starts exactly where the previous one ended (same x
  // and P bit for bit, no measurement update in between, the same Q and
  // the UAV motion continuing the previous interval's), keep integrating
  // without CVodeReInit, keeping CVODE's step size and order history.
  bool continue_unchanged = true;
  // Replace the serial vector's kernels by loops unrolled for n = 9 and 12
  // (cvode_vector_kernels.cc: still about 25 % fewer instructions per EKF
  // step than the optimised SUNDIALS' own; docs/NOTES.md §6).
  bool fast_vector_kernels = true;

  void DescribeFields(FieldVisitor& v);  // cvode_propagator.cc
  Status Validate() const {
    return CheckOptionFields(*this, "estimator.cvode");
  }
};

}  // namespace avoidlab
