#pragma once

// A range-parameterised EKF bank for one object (Peach 1995,
// "Bearings-only tracking using a set of range-parameterised extended
// Kalman filters", IEE Proc. Control Theory Appl. 142(1);
// docs/estimators.md). The range around the guess g is split into N
// adjacent intervals of equal ratio rho; component i is an inertial-frame
// CartesianEkf (cartesian_ekf.h) started at the interval's geometric centre
// r_i = g rho^(i - (N-1)/2) with range sigma r_i 2 (rho - 1) / (sqrt(12)
// (rho + 1)), so sigma_r / r stays small and the Cartesian linearisation
// holds in each. Initial weights: the mass of the eq 19 range belief
// N(g, a1 e_R^2) over each interval. Each bearing updates every component,
// whose weight is multiplied by the likelihood N(nu_i; 0, S_i) of its own
// innovation; light components are pruned and close ones merged. Every
// metric sees the mixture's moment-matched mean and covariance.
// The bank is one algorithm over its component filter: rp_ekf's are
// CartesianEkf (a still object's position), rp_cv_ekf's CvEkf (a moving
// object's position and velocity, cv_ekf.h), BankComponent says how.

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "avoidlab/estimators/cartesian_ekf.h"
#include "avoidlab/estimators/cartesian_ekf_options.h"
#include "avoidlab/estimators/cv_ekf.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/gaussian_mixture.h"
#include "avoidlab/estimators/range_parameterised_ekf_options.h"

namespace avoidlab {

// What the bank needs of its component filter: its options, the size of
// its state, the bank's name, and the options every component gets.
template <class Component>
struct BankComponent;
template <>
struct BankComponent<CartesianEkf> {
  using Options = CartesianEkfOptions;
  static constexpr int kSize = 3;
  static constexpr std::string_view kName = "rp_ekf";
  // Always inertial.
  static Options Prepare(Options o) {
    o.frame = CartesianFrame::kInertial;
    return o;
  }
};
template <>
struct BankComponent<CvEkf> {
  using Options = MovingObjectOptions;
  static constexpr int kSize = 6;
  static constexpr std::string_view kName = "rp_cv_ekf";
  static Options Prepare(Options o) { return o; }
};

template <class Component>
class RangeParameterisedBank final : public Estimator {
 public:
  using Traits = BankComponent<Component>;
  using ComponentOptionsType = typename Traits::Options;
  static constexpr int kSize = Traits::kSize;
  static constexpr int kMaxComponents =
      RangeParameterisedEkfOptions::kMaxComponents;
  // Two components closer than this squared Mahalanobis distance in the sum
  // of their covariances are merged (adjacent intervals start at 3.6 to 6).
  static constexpr double kMergeDistanceSquared = 1.0;

  // `component` is every component's own options (Traits::Prepare).
  RangeParameterisedBank(const EstimatorBeliefs& options,
                         const RangeParameterisedEkfOptions& bank,
                         const ComponentOptionsType& component);

  std::string_view name() const override { return Traits::kName; }
  EstimatedState state() const override {
    return kSize == 6 ? EstimatedState::kPositionVelocity
                      : EstimatedState::kPosition;
  }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  // A moving state's Step 5: spread as Reinitialize does, then every
  // component's velocity restarted around `velocity`.
  Status ReinitializeState(const UavState& uav, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& velocity) override;
  // The mixture's mean and covariance, in F_I.
  Eigen::Vector3d InertialPosition(const UavState&) const override {
    return moments_.mean.template head<3>();
  }
  Eigen::Matrix3d InertialCovariance(const UavState&) const override {
    return moments_.covariance.template topLeftCorner<3, 3>();
  }
  Eigen::Vector3d InertialVelocity(const UavState& uav) const override;
  Eigen::Matrix<double, 6, 6> InertialStateCovariance(
      const UavState& uav) const override;
  NativeEstimate Native() const override {
    return {moments_.mean, moments_.covariance};
  }
  Eigen::Vector3d NativeOf(const UavState&,
                           const Eigen::Vector3d& object) const override {
    return object;
  }
  NativeVector NativeOfState(const UavState& uav,
                             const Eigen::Vector3d& position,
                             const Eigen::Vector3d& velocity) const override;
  // Moment-matched over the components that updated, with their weights
  // before the update; applied when any of them applied it.
  const Innovation& LastInnovation() const override { return innovation_; }

  // What every component is built with: the shared beliefs with
  // e_r_fraction such that a1 e_R^2 = (c r)^2 at range guess r, c of
  // IntervalCoefficientOfVariation; the inertial frame.
  static EstimatorBeliefs ComponentBeliefs(
      const EstimatorBeliefs& options,
      const RangeParameterisedEkfOptions& bank);
  static ComponentOptionsType ComponentOptions(
      const ComponentOptionsType& component) {
    return Traits::Prepare(component);
  }
  // sigma / mean of a uniform density on [a, rho a]: 2 (rho - 1) /
  // (sqrt(12) (rho + 1)).
  static double IntervalCoefficientOfVariation(double rho);

  // The N slots: slot i was started at r_i; a dropped or merged one is not
  // live. The weights of the live ones sum to 1.
  int slots() const { return static_cast<int>(slots_.size()); }
  int live_components() const;
  bool live(int i) const { return slots_[Index(i)].live; }
  double weight(int i) const { return slots_[Index(i)].weight; }
  const Component& component(int i) const { return slots_[Index(i)].filter; }

 private:
  struct Slot {
    Component filter;
    double weight = 0.0;
    bool live = false;
  };
  static std::size_t Index(int i) { return static_cast<std::size_t>(i); }

  // Paper Steps 1-2 for the bank: every slot started along `bearing` at
  // range guess * rho^(i - (N-1)/2), weighted by the eq 19 belief at the
  // guess. With `centre`, the guess is scaled so that the mixture's mean
  // range is `range` (Reinitialize), else it is `range` (Initialize).
  Status Spread(const UavState& uav, const Bearing& bearing, double range,
                bool centre);
  // Drops the components below prune_weight (keeping the heaviest), then
  // merges adjacent live ones closer than kMergeDistanceSquared.
  void PruneAndMerge();
  void Normalize();
  void UpdateMoments();

  EstimatorBeliefs options_;
  RangeParameterisedEkfOptions bank_;
  std::vector<Slot> slots_;  // sized once: bank_.components
  WeightedGaussian<kSize> moments_;
  // Scratch of Update and UpdateMoments, so no step allocates.
  std::array<WeightedGaussian<2>, kMaxComponents> innovations_;
  std::array<WeightedGaussian<kSize>, kMaxComponents> parts_;
  Innovation innovation_;
  bool initialized_ = false;
};

// rp_ekf, the still object's bank.
using RangeParameterisedEkf = RangeParameterisedBank<CartesianEkf>;
// rp_cv_ekf, the moving object's bank.
using RangeParameterisedCvEkf = RangeParameterisedBank<CvEkf>;

extern template class RangeParameterisedBank<CartesianEkf>;
extern template class RangeParameterisedBank<CvEkf>;

}  // namespace avoidlab
