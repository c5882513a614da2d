#include "avoidlab/episode/associator.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "avoidlab/association/jpda_weights.h"
#include "avoidlab/association/optimal_assignment.h"
#include "avoidlab/association/ospa.h"
#include "avoidlab/association/pda_weights.h"
#include "avoidlab/common/not_a_number.h"
#include "avoidlab/estimators/bearing_jacobian.h"

namespace avoidlab {
namespace {

// The most tentative tracks kept at once; further starts wait.
constexpr std::size_t kMaxCandidates = 64;

Eigen::Vector2d BearingInnovation(const Bearing& z,
                                  const Eigen::Vector2d& predicted) {
  return {WrapAngle(z.azimuth - predicted(0)), z.elevation - predicted(1)};
}

double GateDistance(const Eigen::Vector2d& nu, const Eigen::Matrix2d& S) {
  return nu.dot(S.inverse() * nu);
}

}  // namespace

int ExtraTrackSlots(const Config& config) {
  return config.association.enabled() ? config.association.extra_tracks : 0;
}

Associator::Associator(const Config& config, const Scenario& scenario,
                       TrackBank& bank)
    : options_(config.association),
      camera_(config.camera),
      gate_(config.association.GateThreshold()),
      clutter_density_(config.camera.false_alarm_rate /
                       (config.camera.width_of_view_rad() *
                        config.camera.width_of_view_rad())),
      obstacles_(static_cast<int>(scenario.obstacles.size())),
      range_guesses_(scenario.range_guesses),
      slots_(static_cast<std::size_t>(bank.size())),
      ever_tracked_(static_cast<std::size_t>(obstacles_), 0),
      first_track_time_(kNaN) {
  for (int j = 0; j < bank.size(); ++j) {
    if (j == scenario.destination_index()) continue;
    obstacle_slots_.push_back(j);
    bank.Reset(j, RangeGuess(-1), -1);
  }
  live_.reserve(slots_.size());
  candidates_.reserve(kMaxCandidates);
}

double Associator::RangeGuess(int label) const {
  // The paper's Step 1 guess of the object the detection came from; a
  // false alarm has none, and takes the mean of the obstacles' guesses.
  if (label >= 0) return range_guesses_[static_cast<std::size_t>(label)];
  double sum = 0.0;
  for (int i = 0; i < obstacles_; ++i) {
    sum += range_guesses_[static_cast<std::size_t>(i)];
  }
  return sum / obstacles_;
}

void Associator::Assign(long long /*k*/, double t, const UavState& believed,
                        TrackBank& bank,
                        std::span<const std::optional<Sighting>> detections,
                        std::span<std::optional<Sighting>> assigned) {
  for (auto& a : assigned) a.reset();
  ++frames_;
  uav_ = believed;
  // The source's slots: the obstacles', the destination's (its own
  // track's), then false alarms.
  const std::size_t destination = static_cast<std::size_t>(obstacles_);
  if (destination < detections.size() && destination < assigned.size()) {
    assigned[destination] = detections[destination];
  }
  detections_.clear();
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (i == destination || !detections[i]) continue;
    const int label = i < destination ? static_cast<int>(i) : -1;
    false_alarms_ += label < 0;
    detections_.push_back({detections[i]->bearing, label});
  }
  // In the order of their azimuths, so that no choice below depends on
  // the labels' order.
  std::sort(detections_.begin(), detections_.end(),
            [](const Detection& a, const Detection& b) {
              return a.bearing.azimuth < b.bearing.azimuth ||
                     (a.bearing.azimuth == b.bearing.azimuth &&
                      a.bearing.elevation < b.bearing.elevation);
            });
  // Each live track's predicted bearing and innovation covariance,
  // S = H P H^T + sigma^2 I with the camera's sigma at the track's range.
  live_.clear();
  for (const int j : obstacle_slots_) {
    Slot& slot = slots_[static_cast<std::size_t>(j)];
    slot.live = bank.track(j).initialized() && !bank.frozen(j);
    if (!slot.live) continue;
    const Estimator& e = bank.track(j).estimator();
    const Eigen::Vector3d relative =
        e.InertialPosition(believed) - believed.position;
    const double rho = relative.head<2>().norm();
    if (!relative.allFinite() || !(rho > 1e-9)) {
      slot.live = false;
      continue;
    }
    const Eigen::Matrix<double, 2, 3> H = BearingJacobian<double>(relative);
    const double sigma = camera_.ReportedSigma(relative.norm());
    slot.predicted = BearingOf<double>(relative);
    slot.S = H * e.InertialCovariance(believed) * H.transpose() +
             sigma * sigma * Eigen::Matrix2d::Identity();
    live_.push_back(j);
  }
  if (options_.method == AssociationMethod::kGnn) {
    AssignGnn(bank, assigned);
  } else {
    AssignPda(bank, assigned);
  }
  // Coasting and deletion.
  for (const int j : live_) {
    Slot& slot = slots_[static_cast<std::size_t>(j)];
    if (assigned[static_cast<std::size_t>(j)]) {
      slot.misses = 0;
    } else if (++slot.misses >= options_.delete_after_misses) {
      bank.Reset(j, RangeGuess(-1), -1);
      slot = Slot{};
      ++deleted_tracks_;
    }
  }
  Initiate(t, bank, assigned);
}

void Associator::AssignGnn(const TrackBank& bank,
                           std::span<std::optional<Sighting>> out) {
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(live_.size()),
                       static_cast<Eigen::Index>(detections_.size()));
  for (std::size_t r = 0; r < live_.size(); ++r) {
    const Slot& slot = slots_[static_cast<std::size_t>(live_[r])];
    for (std::size_t c = 0; c < detections_.size(); ++c) {
      const double d2 = GateDistance(
          BearingInnovation(detections_[c].bearing, slot.predicted), slot.S);
      cost(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
          d2 < gate_ ? d2 : std::numeric_limits<double>::infinity();
    }
  }
  const std::vector<int> assignment = OptimalAssignment(cost, gate_);
  for (std::size_t r = 0; r < live_.size(); ++r) {
    const int c = assignment[r];
    if (c < 0) continue;
    Detection& d = detections_[static_cast<std::size_t>(c)];
    d.used = true;
    const int j = live_[r];
    out[static_cast<std::size_t>(j)] = Sighting{d.bearing};
    const int object = bank.object_of(j);
    Slot& slot = slots_[static_cast<std::size_t>(j)];
    if (object >= 0) {
      ++real_assignments_;
      correct_assignments_ += d.label == object;
    }
    if (d.label >= 0) {
      if (slot.last_label >= 0 && slot.last_label != d.label) ++swaps_;
      slot.last_label = d.label;
    }
  }
}

void Associator::AssignPda(const TrackBank& bank,
                           std::span<std::optional<Sighting>> out) {
  // Every live track's innovation against every detection, and log(P_D
  // N(nu; 0, S)) inside its gate (-infinity outside).
  const auto tracks = static_cast<Eigen::Index>(live_.size());
  const auto m = static_cast<Eigen::Index>(detections_.size());
  const double p_d = camera_.options().detection_probability;
  const double log_zero = -std::numeric_limits<double>::infinity();
  innovations_.resize(live_.size() * detections_.size());
  Eigen::MatrixXd log_assigned = Eigen::MatrixXd::Constant(tracks, m, log_zero);
  Eigen::MatrixXd beta = Eigen::MatrixXd::Zero(tracks, m + 1);
  for (Eigen::Index r = 0; r < tracks; ++r) {
    const Slot& slot = slots_[static_cast<std::size_t>(live_[r])];
    const double normaliser =
        std::sqrt((2.0 * std::numbers::pi * slot.S).determinant());
    nis_.clear();
    members_.clear();
    for (Eigen::Index c = 0; c < m; ++c) {
      const Eigen::Vector2d nu = BearingInnovation(
          detections_[static_cast<std::size_t>(c)].bearing, slot.predicted);
      innovations_[static_cast<std::size_t>(r * m + c)] = nu;
      const double d2 = GateDistance(nu, slot.S);
      if (!(d2 < gate_)) continue;
      nis_.push_back(d2);
      members_.push_back(static_cast<std::size_t>(c));
      if (p_d > 0.0) {
        log_assigned(r, c) = std::log(p_d) - std::log(normaliser) - 0.5 * d2;
      }
    }
    // PDA: each track on its own (also JPDA's fallback).
    const std::vector<double> b = PdaWeights(
        nis_, normaliser, {p_d, options_.gate_probability, clutter_density_});
    beta(r, 0) = b[0];
    for (std::size_t i = 0; i < members_.size(); ++i) {
      beta(r, static_cast<Eigen::Index>(members_[i]) + 1) = b[i + 1];
    }
  }
  if (options_.method == AssociationMethod::kJpda && tracks > 1) {
    const double miss =
        std::max(1.0 - p_d * options_.gate_probability, 0.0) * clutter_density_;
    if (auto joint =
            JpdaWeights(log_assigned, miss > 0.0 ? std::log(miss) : log_zero)) {
      beta = *joint;
    } else {
      ++jpda_fallbacks_;
    }
  }
  for (Eigen::Index r = 0; r < tracks; ++r) {
    if (beta(r, 0) >= 1.0) continue;  // nothing in the gate: coasts
    const int j = live_[static_cast<std::size_t>(r)];
    Slot& slot = slots_[static_cast<std::size_t>(j)];
    // The PDA mean update x + K sum_i beta_i nu_i is the filter's update
    // with the bearing predicted + sum_i beta_i nu_i (the estimator seam
    // takes one bearing; the spread-of-innovations term of PDA's
    // covariance is not applied, docs/world.md).
    Eigen::Vector2d combined = slot.predicted;
    Eigen::Index heaviest = -1;
    for (Eigen::Index c = 0; c < m; ++c) {
      const double w = beta(r, c + 1);
      if (w <= 0.0) continue;
      combined += w * innovations_[static_cast<std::size_t>(r * m + c)];
      detections_[static_cast<std::size_t>(c)].used = true;
      if (heaviest < 0 || w > beta(r, heaviest + 1)) heaviest = c;
    }
    if (heaviest < 0) continue;
    out[static_cast<std::size_t>(j)] =
        Sighting{Bearing{WrapAngle(combined(0)), combined(1)}};
    const int label = detections_[static_cast<std::size_t>(heaviest)].label;
    const int object = bank.object_of(j);
    if (object >= 0) {
      ++real_assignments_;
      correct_assignments_ += label == object;
    }
    if (label >= 0) {
      if (slot.last_label >= 0 && slot.last_label != label) ++swaps_;
      slot.last_label = label;
    }
  }
}

void Associator::Initiate(double t, TrackBank& bank,
                          std::span<std::optional<Sighting>> assigned) {
  // Each tentative track takes the nearest free detection inside its
  // gate: the difference of two bearings of one object has covariance
  // 2 sigma^2 I, sigma at its range guess.
  for (Candidate& c : candidates_) {
    const double sigma = camera_.ReportedSigma(RangeGuess(-1));
    const Eigen::Matrix2d S = 2.0 * sigma * sigma * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d at(c.bearing.azimuth, c.bearing.elevation);
    double best = gate_;
    Detection* hit = nullptr;
    for (Detection& d : detections_) {
      if (d.used) continue;
      const double d2 = GateDistance(BearingInnovation(d.bearing, at), S);
      if (d2 < best) {
        best = d2;
        hit = &d;
      }
    }
    ++c.frames;
    if (hit) {
      hit->used = true;
      c.bearing = hit->bearing;
      ++c.hits;
      if (c.votes == 0) {
        c.label = hit->label;
        c.votes = 1;
      } else {
        c.votes += hit->label == c.label ? 1 : -1;
      }
    }
  }
  // New tentative tracks from the detections left.
  for (const Detection& d : detections_) {
    if (d.used || candidates_.size() >= kMaxCandidates) continue;
    candidates_.push_back({.bearing = d.bearing, .label = d.label});
  }
  // Confirmation (M of N) into a free obstacle slot; a tentative track
  // that can no longer reach M is dropped, and so is one with no slot.
  const int m = options_.confirm_hits;
  const int n = options_.confirm_frames;
  auto next = candidates_.begin();
  for (Candidate& c : candidates_) {
    if (c.hits >= m) {
      int free = -1;
      for (const int j : obstacle_slots_) {
        if (!bank.track(j).initialized() &&
            !assigned[static_cast<std::size_t>(j)]) {
          free = j;
          break;
        }
      }
      if (free >= 0) {
        bank.Reset(free, RangeGuess(c.label), c.label);
        slots_[static_cast<std::size_t>(free)] = Slot{};
        slots_[static_cast<std::size_t>(free)].last_label = c.label;
        assigned[static_cast<std::size_t>(free)] = Sighting{c.bearing};
        if (c.label < 0) {
          ++false_tracks_;
        } else {
          ever_tracked_[static_cast<std::size_t>(c.label)] = 1;
          if (std::isnan(first_track_time_)) first_track_time_ = t;
        }
      }
      continue;
    }
    if (c.frames >= n) continue;  // cannot reach M any more
    *next++ = c;
  }
  candidates_.erase(next, candidates_.end());
}

void Associator::Score(const Scenario& truth, const TrackBank& bank,
                       const UavState& believed) {
  track_points_.clear();
  object_points_.clear();
  for (const int j : obstacle_slots_) {
    if (bank.track(j).initialized() && !bank.frozen(j)) {
      track_points_.push_back(bank.track(j).Current(believed));
    }
  }
  for (const Obstacle& o : truth.obstacles)
    object_points_.push_back(o.position);
  ospa_sum_ += OspaDistance(track_points_, object_points_,
                            options_.ospa_cutoff_m, options_.ospa_order);
  ++ospa_count_;
}

AssociationOutcome Associator::Outcome() const {
  AssociationOutcome a;
  a.frames = frames_;
  a.false_alarms = false_alarms_;
  a.correct_share = real_assignments_ > 0
                        ? static_cast<double>(correct_assignments_) /
                              static_cast<double>(real_assignments_)
                        : kNaN;
  a.false_tracks = false_tracks_;
  a.deleted_tracks = deleted_tracks_;
  a.swaps = swaps_;
  a.missed_objects = static_cast<int>(
      std::count(ever_tracked_.begin(), ever_tracked_.end(), 0));
  a.first_track_time = first_track_time_;
  a.ospa_mean =
      ospa_count_ > 0 ? ospa_sum_ / static_cast<double>(ospa_count_) : kNaN;
  return a;
}

}  // namespace avoidlab
