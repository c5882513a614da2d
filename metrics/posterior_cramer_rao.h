#pragma once

// The posterior Cramér–Rao bound of an object that moves by the world's
// motion model (plant/object_motion.h), seen by bearings from a known UAV
// trajectory (Tichavský, Muravchik & Nehorai 1998). The state is x = [p; v]
// (inertial position and velocity) with x' = F x + w, w ~ N(0, Q), and the
// information J of x follows
//   prediction   J' = (F J^-1 F^T + Q)^-1, in the information form
//                J' = Q^-1 - Q^-1 F (J + F^T Q^-1 F)^-1 F^T Q^-1 while J is
//                singular (and J' = F^-T J F^-1 when Q = 0)
//   a bearing    J += the bearing's information on p (cramer_rao.h: H^T
//                R^-1 H at the true relative vector, and what the size of
//                range-dependent noise says about the range)
// With additive Gaussian noise and linear motion this is the exact
// recursion; the expectation over the truth is taken along the run's own
// truth (H at its true relative vectors). For a still object (motion
// static) only the position counts and prediction changes nothing: the
// bound is BearingFisherInformation's, computed by it.

#include <Eigen/Core>
#include <optional>

#include "avoidlab/metrics/cramer_rao.h"
#include "avoidlab/plant/object_motion.h"

namespace avoidlab {

class PosteriorFisherInformation {
 public:
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  explicit PosteriorFisherInformation(const ObjectMotionModel& model)
      : model_(model) {}

  // Forgets all information.
  void Reset();
  // Adds P0^-1 of a prior covariance of x (6 x 6); false, and nothing
  // added, unless it is finite, symmetric and positive definite. For a
  // still object only its position block counts.
  bool AddPrior(const Matrix6& prior);
  // Adds the information of a prior covariance of the velocity alone
  // (ignored for a still object); false, and nothing added, unless it is
  // finite and positive definite.
  bool AddVelocityPrior(const Eigen::Matrix3d& prior);
  // The information of a range measurement along the line of sight of
  // `relative` with std `sigma` [m] (a range guess).
  void AddRangePrior(const Eigen::Vector3d& relative, double sigma);
  // One bearing of the true relative vector `relative` = p - X (cramer_rao.h,
  // BearingFisherInformation::AddBearing).
  void AddBearing(const Eigen::Vector3d& relative, double sigma,
                  double log_slope = 0.0);
  // The motion over dt.
  void Predict(double dt);

  // J, symmetric (for a still object the position block, the rest zero).
  Matrix6 information() const;
  // J^-1 when J is positive definite (its smallest eigenvalue above 1e-14 of
  // its largest), else nullopt; for a still object the bound of the
  // position block, the rest zero.
  std::optional<Matrix6> Bound() const;
  // sqrt of the trace of the position block of the bound [m]; NaN when J
  // is singular.
  double PositionRootTraceBound() const;
  // The same over the horizontal position (x, y) only [m].
  double HorizontalRootTraceBound() const;

 private:
  ObjectMotionModel model_;
  Matrix6 information_ = Matrix6::Zero();  // a moving object's
  BearingFisherInformation still_;         // a still object's
};

}  // namespace avoidlab
