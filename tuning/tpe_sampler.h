#pragma once

// The tree-structured Parzen estimator (TPE; Bergstra, Bardenet, Bengio and
// Kégl, "Algorithms for hyper-parameter optimization", NeurIPS 2011), a
// sequential model-based search in the unit box [0, 1]^n. The tuning space
// maps log-scaled parameters linearly into the box, so the densities below
// are log-scaled for them.
//
// After `startup` evaluations (the start point, then uniform random
// points) every proposal splits the evaluations so far into the best
// gamma(n) = min(ceil(n / 10), 25) ("good") and the rest ("bad"), fits one
// Parzen density to each, l(x) and g(x), draws `candidates` points from
// l and proposes the one with the largest l(x) / g(x), which maximises the
// expected improvement under the TPE model. By default each coordinate is
// modelled and chosen on its own (the paper's independent TPE).
//
// The choices the paper leaves open are Optuna's defaults (its TPESampler,
// version 3.1), so the two can be compared on the same study: a prior
// component N(0.5, 1) of weight 1 in each density, recency weights, the
// neighbour bandwidths and the "magic clip" (ParzenMixture::Fit).
//
// Deterministic: the points depend only on the seed and on the values
// observed, so a search replayed from its journal asks for the same points.

#include <random>
#include <span>
#include <vector>

#include "avoidlab/tuning/unit_box_function.h"

namespace avoidlab {

inline constexpr const char* kTpeAlgorithm = "TPE";

struct TpeSettings {
  int startup = 10;     // evaluations before the model: start, then random
  int candidates = 24;  // draws from l(x) per proposal
  // false: each coordinate modelled and chosen on its own; true: one
  // joint density (the multivariate TPE of Falkner, Klein and Hutter,
  // BOHB, ICML 2018), product kernels of Scott's-rule width.
  bool multivariate = false;
};

// One coordinate's Parzen density: a mixture of Gaussians truncated to
// [0, 1], one per observation plus the prior (the last component).
class ParzenMixture {
 public:
  // The density of `observations` (one coordinate, oldest first):
  //  - a component at each observation and the prior N(0.5, 1);
  //  - weights: 1 for each of the newest 25 observations, a linear ramp
  //    from 1/m to 1 over the m - 25 older ones, 1 for the prior;
  //  - bandwidths: `bandwidth` for every observation if given, else the
  //    larger of the gaps to the neighbours among the sorted centres (the
  //    prior's among them, 0 and 1 as the outer neighbours; the outermost
  //    centres take the inner gap only when there are two or more); then
  //    clipped to [1 / min(100, k + 1), 1] for k components; the prior's
  //    is 1.
  static ParzenMixture Fit(std::span<const double> observations,
                           double bandwidth = 0.0);

  double LogDensity(double x) const;
  // Component i's own log density at x (its truncated normal).
  double ComponentLogDensity(std::size_t i, double x) const;
  // The component a uniform u in (0, 1) picks by the weights.
  std::size_t PickComponent(double u) const;
  // A draw from component i by inversion of its truncated normal.
  double SampleComponent(std::size_t i, double u) const;
  // A draw: the component by u_component, the point in it by u_point.
  double Sample(double u_component, double u_point) const {
    return SampleComponent(PickComponent(u_component), u_point);
  }

  const std::vector<double>& centres() const { return mu_; }
  const std::vector<double>& bandwidths() const { return sigma_; }
  const std::vector<double>& weights() const { return weight_; }

 private:
  std::vector<double> mu_, sigma_, weight_;
  std::vector<double> log_weight_;
  std::vector<double> log_norm_;  // -log(sigma sqrt(2 pi) Z)
  std::vector<double> cdf_low_;   // Phi((0 - mu) / sigma)
  std::vector<double> mass_;      // Z = Phi((1 - mu) / sigma) - cdf_low
};

// The size of the good set among n evaluations: min(ceil(n / 10), 25).
int TpeGoodCount(long long n);

class TpeSampler {
 public:
  TpeSampler(int dimensions, TpeSettings settings, unsigned long seed);

  // The next point to evaluate: uniform while fewer than `startup` values
  // are observed, the TPE proposal after.
  std::vector<double> Propose();
  // A value at a point (NaN counts as worse than any number).
  void Observe(const std::vector<double>& x, double value);

 private:
  using Rows = std::vector<std::size_t>;  // indices of observations
  // The densities of coordinate d over `rows`.
  ParzenMixture Fit(const Rows& rows, int d, double bandwidth) const;
  std::vector<double> ProposeEachCoordinate(const Rows& good, const Rows& bad);
  std::vector<double> ProposeJointly(const Rows& good, const Rows& bad);
  double Uniform();  // in (0, 1)
  int dimensions_;
  TpeSettings settings_;
  std::mt19937_64 random_;  // its sequence is fixed by the C++ standard
  std::vector<std::vector<double>> points_;
  std::vector<double> values_;
};

// Minimises f with TPE: the first evaluation at x0 (the config's values),
// at most max_evaluations of them. Returns whether f asked to stop.
bool MinimiseByTpe(const TpeSettings& settings, long long max_evaluations,
                   unsigned long seed, const std::vector<double>& x0,
                   const UnitBoxFunction& f);

}  // namespace avoidlab
