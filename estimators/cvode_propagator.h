#pragma once

// SUNDIALS CVODE on the joint (x, P) system of eq 22-23. The SUNDIALS
// objects (context, vector, integrator, nonlinear and linear solvers) are
// created once per propagator, i.e. once per track, and re-used for every
// interval; SUNDIALS stays inside cvode_propagator.cc.

#include <Eigen/Core>
#include <memory>

#include "avoidlab/estimators/cvode_options.h"
#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/estimators/relative_propagator.h"

namespace avoidlab {

class CvodePropagator final : public RelativePropagator {
 public:
  explicit CvodePropagator(
      const CvodeOptions& options = CvodeOptions(),
      RelativeCoordinates coordinates = RelativeCoordinates::kSpherical);
  ~CvodePropagator() override;
  CvodePropagator(const CvodePropagator&) = delete;
  CvodePropagator& operator=(const CvodePropagator&) = delete;

  // A CVODE error flag comes back as "cvode: CV_... at t=...: message".
  Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q_c,
                   Eigen::Vector3d& x, Eigen::Matrix3d& P) override;

  // Construction failure (e.g. a SUNDIALS allocation); Propagate then
  // returns it.
  const Status& construction_status() const;

  // Counters since construction, for tests and benchmarks.
  struct Stats {
    long long intervals = 0;
    long long reinits = 0;  // intervals started with CVodeReInit
    long long steps = 0;    // internal CVODE steps
    long long rhs_evaluations = 0;
  };
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The joint right-hand side and its analytic Jacobian in the layout CVODE
// integrates: y = (x, P), x in `coordinates`, with P as its 6 unique entries
// (P00 P01 P02 P11 P12 P22) or all 9 (row major). Exposed for the
// Jacobian check in the tests; not used in the per-step path.
Eigen::VectorXd CvodeJointRhs(
    const Eigen::VectorXd& y, const Eigen::Vector3d& v_rel,
    const Eigen::Matrix3d& Q_c, CvodeCovariance kind,
    RelativeCoordinates coordinates = RelativeCoordinates::kSpherical);
Eigen::MatrixXd CvodeJointJacobian(
    const Eigen::VectorXd& y, const Eigen::Vector3d& v_rel,
    CvodeCovariance kind,
    RelativeCoordinates coordinates = RelativeCoordinates::kSpherical);

}  // namespace avoidlab
