#pragma once

// EKFs on bearing-aligned coordinates of the object relative to the UAV
// (relative_coordinates.h), one class for both parametrisations:
//   SphericalEkf    (spherical_ekf): the paper's filter (eq 18-30, Appendix
//                   Steps 1-7), state (r, theta, phi);
//   InverseDepthEkf (inverse_depth_ekf): state (theta, phi, rho = 1/r),
//                   modified spherical / inverse-depth coordinates
//                   (docs/estimators.md);
//   IteratedEkf     (iterated_ekf): the spherical filter with Gauss-Newton
//                   iterations in the update (estimator.iterated).
// Both measure the bearing linearly (C picks the two angles, eq 5 and 24),
// take R_k from their own range estimate and their own m0, delta (eq 28),
// start from the eq 19 prior mapped into their coordinates, and use the
// Joseph-form update (eq 26). The spherical instance is the paper's filter
// operation for operation; the inverse-depth one differs only where its
// coordinates do (prior and Q mapped by the Jacobian of rho = 1/r).

#include <memory>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/iterated_ekf_options.h"
#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/estimators/relative_propagator.h"

namespace avoidlab {

template <RelativeCoordinates C, bool kIterated = false>
class RelativeEkf final : public Estimator {
 public:
  static constexpr CoordinateLayout kLayout = LayoutOf(C);

  // `iterated` is read by the iterated filter only.
  explicit RelativeEkf(const EstimatorBeliefs& options,
                       const IteratedEkfOptions& iterated = {});
  RelativeEkf(const EstimatorBeliefs& options,
              std::unique_ptr<RelativePropagator> propagator,
              const IteratedEkfOptions& iterated = {});

  std::string_view name() const override;
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  NativeEstimate Native() const override {
    return {x_, P_, AngleComponents(C)};
  }
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  const Innovation& LastInnovation() const override { return innovation_; }

  // P0 of eq 19 for the current e_R, in these coordinates at the current
  // state (for the spherical filter it does not depend on the state).
  Eigen::Matrix3d InitialCovariance() const;
  // R_k of eq 28 at range estimate r.
  Eigen::Matrix2d MeasurementCovariance(double range) const;
  // Gauss-Newton steps the last update took (1 for the plain EKF).
  int last_iterations() const { return last_iterations_; }
  // The range the state stands for: r, or 1/rho.
  double Range() const { return ToSpherical(C, x_)(0); }

 private:
  // The spherical matrix M (P0 or Q) in these coordinates at spherical
  // state s, G M G^T with G = d x / d(r, theta, phi).
  static Eigen::Matrix3d FromSphericalCovariance(const Eigen::Matrix3d& M,
                                                 const Eigen::Vector3d& s);
  Status CheckDepth(const Eigen::Vector3d& x, const char* when) const;

  EstimatorBeliefs options_;
  IteratedEkfOptions iterated_;
  std::unique_ptr<RelativePropagator> propagator_;
  BearingModel bearing_;  // its R (eq 16-17, 28)
  Eigen::Matrix3d Q_c_;  // Q of eq 30 in (r, theta, phi)
  double e_r_ = 0.0;     // e_R of eq 19 [m]
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  bool initialized_ = false;  // Initialize has succeeded
  Innovation innovation_;
  int last_iterations_ = 0;
};

using SphericalEkf = RelativeEkf<RelativeCoordinates::kSpherical>;
using InverseDepthEkf = RelativeEkf<RelativeCoordinates::kInverseDepth>;
using IteratedEkf = RelativeEkf<RelativeCoordinates::kSpherical, true>;

extern template class RelativeEkf<RelativeCoordinates::kSpherical>;
extern template class RelativeEkf<RelativeCoordinates::kInverseDepth>;
extern template class RelativeEkf<RelativeCoordinates::kSpherical, true>;

}  // namespace avoidlab
