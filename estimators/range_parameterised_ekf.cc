#include "avoidlab/estimators/range_parameterised_ekf.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <utility>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/plant/bearing.h"

namespace avoidlab {

namespace {

// P(lo < Z < hi) for a standard normal Z, from the tail nearer to the
// interval, so that far intervals keep their small mass.
double StandardNormalMass(double lo, double hi) {
  const double s = std::numbers::sqrt2;
  if (lo >= 0.0) return 0.5 * (std::erfc(lo / s) - std::erfc(hi / s));
  if (hi <= 0.0) return 0.5 * (std::erfc(-hi / s) - std::erfc(-lo / s));
  return 0.5 * (std::erf(hi / s) - std::erf(lo / s));
}

Status EveryComponentFailed(std::string_view bank, const Status& last) {
  return Status::Error(
      last.code(), fmt::format("{}: every component failed; the last: {}", bank,
                               last.reason()));
}

}  // namespace

template <class C>
RangeParameterisedBank<C>::RangeParameterisedBank(
    const EstimatorBeliefs& options, const RangeParameterisedEkfOptions& bank,
    const ComponentOptionsType& component)
    : options_(options), bank_(bank) {
  const C prototype(ComponentBeliefs(options, bank),
                    ComponentOptions(component));
  // Sized once; at least one slot even for options that fail Validate().
  slots_.assign(
      static_cast<std::size_t>(std::clamp(bank.components, 1, kMaxComponents)),
      Slot{prototype});
}

template <class C>
double RangeParameterisedBank<C>::IntervalCoefficientOfVariation(double rho) {
  return 2.0 * (rho - 1.0) / (std::sqrt(12.0) * (rho + 1.0));
}

template <class C>
EstimatorBeliefs RangeParameterisedBank<C>::ComponentBeliefs(
    const EstimatorBeliefs& options, const RangeParameterisedEkfOptions& bank) {
  EstimatorBeliefs component = options;
  // eq 19's range variance is a1 e_R^2 with e_R = e_r_fraction r.
  component.e_r_fraction = IntervalCoefficientOfVariation(bank.interval_ratio) /
                           std::sqrt(options.a1);
  component.e_r = 0.0;  // each component's e_R is its interval's
  return component;
}

template <class C>
int RangeParameterisedBank<C>::live_components() const {
  return static_cast<int>(std::count_if(slots_.begin(), slots_.end(),
                                        [](const Slot& s) { return s.live; }));
}

template <class C>
Status RangeParameterisedBank<C>::Initialize(const UavState& uav,
                                             const Bearing& first,
                                             double range_guess) {
  if (Status s = CheckFiniteBearing(Traits::kName, first, "first bearing");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite())
    return NonFinite(Traits::kName, "UAV position");
  if (Status s =
          CheckRangeGuess(Traits::kName, range_guess, options_.min_range);
      !s.ok()) {
    return s;
  }
  if (Status s = Spread(uav, first, range_guess, false); !s.ok()) return s;
  innovation_ = {};
  return Status::Ok();
}

template <class C>
Status RangeParameterisedBank<C>::Spread(const UavState& uav,
                                         const Bearing& bearing, double range,
                                         bool centre) {
  const int n = slots();
  const double rho = bank_.interval_ratio;
  const double root_rho = std::sqrt(rho);
  // sigma / g of eq 19's range belief N(g, a1 e_R^2).
  const double spread = options_.e_r > 0.0
                            ? std::sqrt(options_.a1) * options_.e_r / range
                            : std::sqrt(options_.a1) * options_.e_r_fraction;
  std::array<double, kMaxComponents> unit;  // r_i / g
  std::array<double, kMaxComponents> mass;  // of the belief on interval i
  std::array<bool, kMaxComponents> use;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = Index(i);
    unit[k] = std::pow(rho, i - 0.5 * (n - 1));
    mass[k] = n == 1 ? 1.0
                     : StandardNormalMass((unit[k] / root_rho - 1.0) / spread,
                                          (unit[k] * root_rho - 1.0) / spread);
    use[k] = mass[k] > 0.0;
  }
  // The slots below min_range cannot start. With `centre` the guess depends
  // on which start and they on the guess; the set only shrinks, and the
  // farthest slot (at or beyond the mean) always stays.
  double guess = range;
  for (bool dropped = true; dropped;) {
    if (centre) {
      double total = 0.0, mean_unit = 0.0;
      for (std::size_t k = 0; k < Index(n); ++k) {
        if (!use[k]) continue;
        total += mass[k];
        mean_unit += mass[k] * unit[k];
      }
      guess = range * total / mean_unit;
    }
    dropped = false;
    for (std::size_t k = 0; k < Index(n); ++k) {
      if (use[k] && !(guess * unit[k] >= options_.min_range)) {
        use[k] = false;
        dropped = centre;
      }
    }
  }
  std::array<bool, kMaxComponents> started{};
  int count = 0;
  Status failure;
  for (std::size_t k = 0; k < Index(n); ++k) {
    if (!use[k]) continue;
    Status s = slots_[k].filter.Initialize(uav, bearing, guess * unit[k]);
    started[k] = s.ok();
    if (s.ok()) {
      ++count;
    } else {
      failure = std::move(s);
    }
  }
  if (count == 0) {
    if (failure.ok()) {
      return Status::Error(
          FailureCode::kRangeBelowMinimum,
          fmt::format("{}: no component's range is above min_range",
                      Traits::kName));
    }
    return EveryComponentFailed(Traits::kName, failure);
  }
  for (std::size_t k = 0; k < Index(n); ++k) {
    slots_[k].live = started[k];
    slots_[k].weight = started[k] ? mass[k] : 0.0;
  }
  Normalize();
  UpdateMoments();
  initialized_ = true;
  return Status::Ok();
}

template <class C>
Status RangeParameterisedBank<C>::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(Traits::kName);
  std::array<bool, kMaxComponents> failed{};
  int live = 0, ok = 0;
  Status failure;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (!slots_[k].live) continue;
    ++live;
    Status s = slots_[k].filter.Predict(motion);
    if (s.ok()) {
      ++ok;
    } else {
      failed[k] = true;
      failure = std::move(s);
    }
  }
  // A failed component keeps its state: if all failed, nothing changed.
  if (ok == 0) return EveryComponentFailed(Traits::kName, failure);
  if (ok < live) {
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      if (!failed[k]) continue;
      slots_[k].live = false;
      slots_[k].weight = 0.0;
    }
    Normalize();
  }
  UpdateMoments();
  return Status::Ok();
}

template <class C>
Status RangeParameterisedBank<C>::Update(const UavState& uav,
                                         const Bearing& measurement) {
  if (!initialized_) return NotInitialized(Traits::kName);
  if (Status s = CheckFiniteBearing(Traits::kName, measurement, "measurement");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite())
    return NonFinite(Traits::kName, "UAV position");
  // log w_i + log N(nu_i; 0, S_i) of each component that updated (eq 24-26
  // in each); -inf for one that failed.
  std::array<double, kMaxComponents> log_weight;
  log_weight.fill(-std::numeric_limits<double>::infinity());
  double max_log_weight = -std::numeric_limits<double>::infinity();
  std::size_t updated = 0;
  Status failure;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    Slot& slot = slots_[k];
    if (!slot.live) continue;
    Status s = slot.filter.Update(uav, measurement);
    if (!s.ok()) {
      failure = std::move(s);
      continue;
    }
    const Innovation& in = slot.filter.LastInnovation();
    const double log_likelihood = LogGaussianDensity<2>(in.nu, in.S);
    if (!std::isfinite(log_likelihood)) {
      failure =
          NotPositiveDefinite(Traits::kName, "component innovation covariance");
      continue;
    }
    innovations_[updated++] = {slot.weight, in.nu, in.S};
    log_weight[k] = std::log(slot.weight) + log_likelihood;
    max_log_weight = std::max(max_log_weight, log_weight[k]);
  }
  if (updated == 0) {
    innovation_.applied = false;
    return EveryComponentFailed(Traits::kName, failure);
  }
  const WeightedGaussian<2> innovation = MomentMatch<2>(
      std::span<const WeightedGaussian<2>>(innovations_.data(), updated));
  innovation_ = {innovation.mean, innovation.covariance, true, true};
  // Bayes' rule for the weights, in the log domain: w_i N(nu_i; 0, S_i)
  // normalised, the largest term exp(0).
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    Slot& slot = slots_[k];
    if (!slot.live) continue;
    if (log_weight[k] == -std::numeric_limits<double>::infinity()) {
      slot.live = false;
      slot.weight = 0.0;
    } else {
      slot.weight = std::exp(log_weight[k] - max_log_weight);
    }
  }
  Normalize();
  PruneAndMerge();
  UpdateMoments();
  return Status::Ok();
}

template <class C>
Status RangeParameterisedBank<C>::Reinitialize(
    const UavState& uav, const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized(Traits::kName);
  if (!inertial_point.allFinite() || !uav.position.allFinite()) {
    return NonFinite(Traits::kName, "re-initialisation point");
  }
  const Eigen::Vector3d relative = inertial_point - uav.position;
  const double range = relative.norm();
  if (Status s =
          CheckReinitializationRange(Traits::kName, range, options_.min_range);
      !s.ok()) {
    return s;
  }
  // Steps 5-6: the bank spread again along the point's line of sight, its
  // mean on the point.
  const Eigen::Vector2d b = BearingOf<double>(relative);
  return Spread(uav, {b(0), b(1)}, range, true);
}

template <class C>
Status RangeParameterisedBank<C>::ReinitializeState(
    const UavState& uav, const Eigen::Vector3d& position,
    const Eigen::Vector3d& velocity) {
  if (Status s = Reinitialize(uav, position); !s.ok()) return s;
  if constexpr (kSize == 6) {
    if (!velocity.allFinite()) {
      return NonFinite(Traits::kName, "re-initialisation velocity");
    }
    for (Slot& slot : slots_) {
      if (!slot.live) continue;
      if (Status s = slot.filter.ReinitializeState(
              uav, slot.filter.InertialPosition(uav), velocity);
          !s.ok()) {
        return s;
      }
    }
    UpdateMoments();
  }
  return Status::Ok();
}

template <class C>
void RangeParameterisedBank<C>::Normalize() {
  double total = 0.0;
  for (const Slot& s : slots_) {
    if (s.live) total += s.weight;
  }
  for (Slot& s : slots_) {
    if (s.live) s.weight /= total;
  }
}

template <class C>
void RangeParameterisedBank<C>::PruneAndMerge() {
  std::size_t heaviest = slots_.size();
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (slots_[k].live && (heaviest == slots_.size() ||
                           slots_[k].weight > slots_[heaviest].weight)) {
      heaviest = k;
    }
  }
  bool pruned = false;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    Slot& s = slots_[k];
    if (!s.live || k == heaviest) continue;
    if (!(s.weight >= bank_.prune_weight) || !(s.weight > 0.0)) {
      s.live = false;
      s.weight = 0.0;
      pruned = true;
    }
  }
  if (pruned) Normalize();
  // Merge neighbours in range order (the slots' order) that have met: a
  // bank collapsed onto one range costs as one filter.
  auto gaussian = [this](std::size_t k) {
    const NativeEstimate e = slots_[k].filter.Native();
    return WeightedGaussian<kSize>{slots_[k].weight, e.x, e.P};
  };
  std::size_t previous = slots_.size();
  bool merged_any = false;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    if (!slots_[k].live) continue;
    if (previous != slots_.size()) {
      const WeightedGaussian<kSize> a = gaussian(previous);
      const WeightedGaussian<kSize> b = gaussian(k);
      if (SquaredDistance(a, b) < kMergeDistanceSquared) {
        const WeightedGaussian<kSize> merged = Merge(a, b);
        const std::size_t keep = a.weight >= b.weight ? previous : k;
        const std::size_t drop = keep == k ? previous : k;
        if (slots_[keep].filter.SetState(merged.mean, merged.covariance).ok()) {
          slots_[keep].weight = merged.weight;
          slots_[drop].live = false;
          slots_[drop].weight = 0.0;
          previous = keep;
          merged_any = true;
          continue;
        }
      }
    }
    previous = k;
  }
  if (merged_any) Normalize();
}

template <class C>
void RangeParameterisedBank<C>::UpdateMoments() {
  std::size_t count = 0;
  for (const Slot& s : slots_) {
    if (!s.live) continue;
    const NativeEstimate e = s.filter.Native();
    parts_[count++] = {s.weight, e.x, e.P};
  }
  moments_ = MomentMatch<kSize>(
      std::span<const WeightedGaussian<kSize>>(parts_.data(), count));
}

template <class C>
Eigen::Vector3d RangeParameterisedBank<C>::InertialVelocity(
    const UavState&) const {
  if constexpr (kSize == 6) {
    return moments_.mean.template tail<3>();
  } else {
    return Eigen::Vector3d::Zero();
  }
}

template <class C>
Eigen::Matrix<double, 6, 6> RangeParameterisedBank<C>::InertialStateCovariance(
    const UavState& uav) const {
  if constexpr (kSize == 6) {
    return moments_.covariance;
  } else {
    return Estimator::InertialStateCovariance(uav);
  }
}

template <class C>
NativeVector RangeParameterisedBank<C>::NativeOfState(
    const UavState& uav, const Eigen::Vector3d& position,
    const Eigen::Vector3d& velocity) const {
  if constexpr (kSize == 6) {
    NativeVector x(6);
    x << position, velocity;
    return x;
  } else {
    return Estimator::NativeOfState(uav, position, velocity);
  }
}

template class RangeParameterisedBank<CartesianEkf>;
template class RangeParameterisedBank<CvEkf>;

}  // namespace avoidlab
