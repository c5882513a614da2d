#include "avoidlab/tuning/tpe_sampler.h"

#include <algorithm>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace avoidlab {
namespace {

constexpr double kPriorCentre = 0.5;
constexpr double kPriorBandwidth = 1.0;  // the range of the box
constexpr double kPriorWeight = 1.0;
constexpr int kFlatWeights = 25;  // newest observations at full weight

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  return -std::sqrt(2.0) * boost::math::erfc_inv(2.0 * p);
}

// Recency weights of m observations, oldest first.
std::vector<double> RecencyWeights(std::size_t m) {
  std::vector<double> w(m, 1.0);
  if (m < kFlatWeights) return w;
  const std::size_t ramp = m - kFlatWeights;
  const double first = 1.0 / static_cast<double>(m);
  for (std::size_t i = 0; i < ramp; ++i) {
    w[i] = ramp == 1 ? first
                     : first + (1.0 - first) * static_cast<double>(i) /
                                   static_cast<double>(ramp - 1);
  }
  return w;
}

// Indices of `values` by increasing value (NaN last), ties in order.
std::vector<std::size_t> Ranking(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto key = [&](std::size_t i) {
    return std::isnan(values[i]) ? std::numeric_limits<double>::infinity()
                                 : values[i];
  };
  std::stable_sort(
      order.begin(), order.end(),
      [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  return order;
}

}  // namespace

ParzenMixture ParzenMixture::Fit(std::span<const double> observations,
                                 double bandwidth) {
  ParzenMixture m;
  const std::size_t k = observations.size() + 1;  // the prior last
  m.mu_.assign(observations.begin(), observations.end());
  m.mu_.push_back(kPriorCentre);
  m.weight_ = RecencyWeights(observations.size());
  m.weight_.push_back(kPriorWeight);
  const double total = std::accumulate(m.weight_.begin(), m.weight_.end(), 0.0);
  for (double& w : m.weight_) w /= total;

  m.sigma_.assign(k, bandwidth);
  if (bandwidth <= 0.0) {
    // The gaps between sorted centres, 0 and 1 outside.
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(
        order.begin(), order.end(),
        [&](std::size_t a, std::size_t b) { return m.mu_[a] < m.mu_[b]; });
    for (std::size_t r = 0; r < k; ++r) {
      const double left = r == 0 ? 0.0 : m.mu_[order[r - 1]];
      const double right = r + 1 == k ? 1.0 : m.mu_[order[r + 1]];
      const double here = m.mu_[order[r]];
      double sigma = std::max(here - left, right - here);
      if (k >= 2 && r == 0) sigma = right - here;
      if (k >= 2 && r + 1 == k) sigma = here - left;
      m.sigma_[order[r]] = sigma;
    }
  }
  const double min_sigma = 1.0 / std::min(100.0, static_cast<double>(k) + 1.0);
  for (double& s : m.sigma_) s = std::clamp(s, min_sigma, 1.0);
  m.sigma_.back() = kPriorBandwidth;

  m.log_weight_.resize(k);
  m.log_norm_.resize(k);
  m.cdf_low_.resize(k);
  m.mass_.resize(k);
  const double log_root_two_pi = 0.5 * std::log(2.0 * std::numbers::pi);
  for (std::size_t i = 0; i < k; ++i) {
    // Every centre is in [0, 1], so the truncation holds the centre and the
    // mass is at least a half-tail: never tiny.
    m.cdf_low_[i] = NormalCdf((0.0 - m.mu_[i]) / m.sigma_[i]);
    m.mass_[i] = NormalCdf((1.0 - m.mu_[i]) / m.sigma_[i]) - m.cdf_low_[i];
    m.log_weight_[i] = std::log(m.weight_[i]);
    m.log_norm_[i] =
        -std::log(m.sigma_[i]) - log_root_two_pi - std::log(m.mass_[i]);
  }
  return m;
}

double ParzenMixture::ComponentLogDensity(std::size_t i, double x) const {
  const double z = (x - mu_[i]) / sigma_[i];
  return log_norm_[i] - 0.5 * z * z;
}

double ParzenMixture::LogDensity(double x) const {
  // log sum_i exp(t_i), t_i = log w_i + component i's, shifted by the top.
  const auto term = [&](std::size_t i) {
    return log_weight_[i] + ComponentLogDensity(i, x);
  };
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < mu_.size(); ++i) top = std::max(top, term(i));
  double sum = 0.0;
  for (std::size_t i = 0; i < mu_.size(); ++i) sum += std::exp(term(i) - top);
  return top + std::log(sum);
}

std::size_t ParzenMixture::PickComponent(double u) const {
  std::size_t i = 0;
  double cumulative = weight_[0];
  while (i + 1 < weight_.size() && u >= cumulative) cumulative += weight_[++i];
  return i;
}

double ParzenMixture::SampleComponent(std::size_t i, double u) const {
  const double p =
      std::clamp(cdf_low_[i] + u * mass_[i], std::numeric_limits<double>::min(),
                 std::nextafter(1.0, 0.0));
  return std::clamp(mu_[i] + sigma_[i] * NormalQuantile(p), 0.0, 1.0);
}

int TpeGoodCount(long long n) {
  return static_cast<int>(std::min<long long>((n + 9) / 10, 25));
}

TpeSampler::TpeSampler(int dimensions, TpeSettings settings, unsigned long seed)
    : dimensions_(dimensions), settings_(settings), random_(seed) {}

double TpeSampler::Uniform() {
  // 53 random bits, centred in their cell: never 0, never 1.
  return (static_cast<double>(random_() >> 11) + 0.5) * 0x1.0p-53;
}

void TpeSampler::Observe(const std::vector<double>& x, double value) {
  points_.push_back(x);
  values_.push_back(value);
}

ParzenMixture TpeSampler::Fit(const Rows& rows, int d, double bandwidth) const {
  std::vector<double> column;
  column.reserve(rows.size());
  for (std::size_t r : rows) {
    column.push_back(points_[r][static_cast<std::size_t>(d)]);
  }
  return ParzenMixture::Fit(column, bandwidth);
}

std::vector<double> TpeSampler::Propose() {
  if (static_cast<long long>(values_.size()) < settings_.startup) {
    std::vector<double> x(static_cast<std::size_t>(dimensions_));
    for (double& xi : x) xi = Uniform();
    return x;
  }
  const Rows ranking = Ranking(values_);
  const auto good_count =
      static_cast<long>(TpeGoodCount(static_cast<long long>(values_.size())));
  Rows good(ranking.begin(), ranking.begin() + good_count);
  Rows bad(ranking.begin() + good_count, ranking.end());
  std::sort(good.begin(), good.end());  // oldest first, for the weights
  std::sort(bad.begin(), bad.end());
  return settings_.multivariate ? ProposeJointly(good, bad)
                                : ProposeEachCoordinate(good, bad);
}

std::vector<double> TpeSampler::ProposeEachCoordinate(const Rows& good,
                                                      const Rows& bad) {
  std::vector<double> x(static_cast<std::size_t>(dimensions_));
  for (int d = 0; d < dimensions_; ++d) {
    const ParzenMixture l = Fit(good, d, 0.0);
    const ParzenMixture g = Fit(bad, d, 0.0);
    double best_score = -std::numeric_limits<double>::infinity();
    double best = 0.5;
    for (int c = 0; c < settings_.candidates; ++c) {
      const double u_component = Uniform();
      const double candidate = l.Sample(u_component, Uniform());
      const double score = l.LogDensity(candidate) - g.LogDensity(candidate);
      if (c == 0 || score > best_score) {
        best_score = score;
        best = candidate;
      }
    }
    x[static_cast<std::size_t>(d)] = best;
  }
  return x;
}

std::vector<double> TpeSampler::ProposeJointly(const Rows& good,
                                               const Rows& bad) {
  // Scott's rule, as BOHB: 0.2 n^(-1 / (d + 4)) of the range.
  const auto bandwidth = [&](const Rows& rows) {
    return 0.2 *
           std::pow(static_cast<double>(std::max<std::size_t>(rows.size(), 1)),
                    -1.0 / (dimensions_ + 4));
  };
  std::vector<ParzenMixture> l, g;
  for (int d = 0; d < dimensions_; ++d) {
    l.push_back(Fit(good, d, bandwidth(good)));
    g.push_back(Fit(bad, d, bandwidth(bad)));
  }
  // log sum_i w_i prod_d component i of coordinate d at x_d.
  const auto joint = [&](const std::vector<ParzenMixture>& m,
                         const std::vector<double>& x) {
    const std::size_t k = m[0].weights().size();
    std::vector<double> terms(k);
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < k; ++i) {
      terms[i] = std::log(m[0].weights()[i]);
      for (int d = 0; d < dimensions_; ++d) {
        const auto du = static_cast<std::size_t>(d);
        terms[i] += m[du].ComponentLogDensity(i, x[du]);
      }
      top = std::max(top, terms[i]);
    }
    double sum = 0.0;
    for (double t : terms) sum += std::exp(t - top);
    return top + std::log(sum);
  };
  std::vector<double> best, candidate(static_cast<std::size_t>(dimensions_));
  double best_score = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < settings_.candidates; ++c) {
    const std::size_t i = l[0].PickComponent(Uniform());
    for (int d = 0; d < dimensions_; ++d) {
      candidate[static_cast<std::size_t>(d)] =
          l[static_cast<std::size_t>(d)].SampleComponent(i, Uniform());
    }
    const double score = joint(l, candidate) - joint(g, candidate);
    if (c == 0 || score > best_score) {
      best_score = score;
      best = candidate;
    }
  }
  return best;
}

bool MinimiseByTpe(const TpeSettings& settings, long long max_evaluations,
                   unsigned long seed, const std::vector<double>& x0,
                   const UnitBoxFunction& f) {
  TpeSampler sampler(static_cast<int>(x0.size()), settings, seed);
  for (long long k = 0; k < max_evaluations; ++k) {
    const std::vector<double> x = k == 0 ? x0 : sampler.Propose();
    bool stop = false;
    const double value = f(x, stop);
    if (stop) return true;
    sampler.Observe(x, value);
  }
  return false;
}

}  // namespace avoidlab
