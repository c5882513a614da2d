#include "avoidlab/association/jpda_weights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace avoidlab {
namespace {

constexpr double kLogZero = -std::numeric_limits<double>::infinity();

// Depth-first enumeration of the feasible events over the tracks that have
// a detection in their gate, each event's log weight and choices kept.
class Events {
 public:
  Events(const Eigen::MatrixXd& log_assigned, double log_unassigned,
         const std::vector<int>& tracks, long long max_events)
      : a_(log_assigned),
        u_(log_unassigned),
        tracks_(tracks),
        max_(max_events),
        used_(static_cast<std::size_t>(log_assigned.cols()), 0),
        choice_(tracks.size(), -1) {}

  // False when there are more than max_events.
  bool Enumerate() { return Visit(0, 0.0); }

  std::vector<double> weights;
  std::vector<int> choices;  // tracks_.size() per event: -1 or the detection

 private:
  bool Visit(std::size_t k, double log_weight) {
    if (k == tracks_.size()) {
      if (static_cast<long long>(weights.size()) >= max_) return false;
      weights.push_back(log_weight);
      choices.insert(choices.end(), choice_.begin(), choice_.end());
      return true;
    }
    const int i = tracks_[k];
    choice_[k] = -1;
    if (!Visit(k + 1, log_weight + u_)) return false;
    for (Eigen::Index j = 0; j < a_.cols(); ++j) {
      const double w = a_(i, j);
      if (w == kLogZero || used_[static_cast<std::size_t>(j)]) continue;
      used_[static_cast<std::size_t>(j)] = 1;
      choice_[k] = static_cast<int>(j);
      const bool ok = Visit(k + 1, log_weight + w);
      used_[static_cast<std::size_t>(j)] = 0;
      if (!ok) return false;
    }
    choice_[k] = -1;
    return true;
  }

  const Eigen::MatrixXd& a_;
  double u_;
  const std::vector<int>& tracks_;
  long long max_;
  std::vector<char> used_;
  std::vector<int> choice_;
};

}  // namespace

std::optional<Eigen::MatrixXd> JpdaWeights(const Eigen::MatrixXd& log_assigned,
                                           double log_unassigned,
                                           long long max_events) {
  const Eigen::Index n = log_assigned.rows();
  const Eigen::Index m = log_assigned.cols();
  Eigen::MatrixXd beta = Eigen::MatrixXd::Zero(n, m + 1);
  beta.col(0).setOnes();
  // Only the tracks with something in their gate take part.
  std::vector<int> tracks;
  for (Eigen::Index i = 0; i < n; ++i) {
    if ((log_assigned.row(i).array() > kLogZero).any()) {
      tracks.push_back(static_cast<int>(i));
    }
  }
  if (tracks.empty()) return beta;
  Events events(log_assigned, log_unassigned, tracks, max_events);
  if (!events.Enumerate()) return std::nullopt;
  const double largest =
      *std::max_element(events.weights.begin(), events.weights.end());
  if (largest == kLogZero) return beta;  // every event impossible
  for (const int i : tracks) beta(i, 0) = 0.0;
  double total = 0.0;
  const std::size_t t = tracks.size();
  for (std::size_t e = 0; e < events.weights.size(); ++e) {
    const double w = std::exp(events.weights[e] - largest);
    total += w;
    for (std::size_t k = 0; k < t; ++k) {
      const int j = events.choices[e * t + k];
      beta(tracks[k], j + 1) += w;
    }
  }
  for (const int i : tracks) beta.row(i) /= total;
  return beta;
}

}  // namespace avoidlab
