#include "avoidlab/metrics/track_metrics_recorder.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "avoidlab/common/not_a_number.h"
#include "avoidlab/metrics/closest_approach_prediction.h"
#include "avoidlab/metrics/world_prior.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/camera.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/stats/chi_square_band.h"

namespace avoidlab {
namespace {

// x^T P^-1 x, NaN when P is not positive definite.
template <int N>
double Mahalanobis(const Eigen::Matrix<double, N, 1>& x,
                   const Eigen::Matrix<double, N, N>& P) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(P);
  if (llt.info() != Eigen::Success || !x.allFinite()) return kNaN;
  return x.dot(llt.solve(x));
}

// The same in native coordinates of any size; NaN when the sizes disagree.
double NativeMahalanobis(const NativeVector& x, const NativeMatrix& P) {
  if (P.rows() != x.size() || P.cols() != x.size()) return kNaN;
  const Eigen::LLT<NativeMatrix> llt(P);
  if (llt.info() != Eigen::Success || !x.allFinite()) return kNaN;
  return x.dot(llt.solve(x));
}

// The sample nearest time `t` (null when none is that close).
const TrackSample* Nearest(const std::vector<TrackSample>& samples, double t,
                           double dt) {
  if (!std::isfinite(t)) return nullptr;
  const TrackSample* best = nullptr;
  for (const TrackSample& s : samples) {
    if (!best || std::abs(s.t - t) < std::abs(best->t - t)) best = &s;
  }
  // Within a step and a half: the destination's track stops one step
  // before its arrival time.
  if (best && std::abs(best->t - t) > 1.5 * dt + 1e-9) return nullptr;
  return best;
}

double RootOr(double variance) {
  return std::isfinite(variance) ? std::sqrt(variance) : kNaN;
}

}  // namespace

TrackMetricsRecorder::TrackMetricsRecorder(const Config& config)
    : config_(config),
      nees_lo_(AverageChiSquareBand(3, 1).lo),
      nees_hi_(AverageChiSquareBand(3, 1).hi) {}

void TrackMetricsRecorder::OnStep(const EpisodeStep& step) {
  const Scenario& scenario = *step.scenario;
  const int objects = scenario.object_count();
  if (series_.samples.empty()) {
    series_.samples.resize(static_cast<std::size_t>(objects));
    information_.assign(static_cast<std::size_t>(objects), {});
    posterior_.assign(
        static_cast<std::size_t>(objects),
        PosteriorFisherInformation(config_.scenario.motion_model()));
    posterior_time_.assign(static_cast<std::size_t>(objects), kNaN);
    start_ = scenario;
    bearings_only_.assign(static_cast<std::size_t>(objects), {});
    seen_.assign(static_cast<std::size_t>(objects), 0);
    frozen_.assign(static_cast<std::size_t>(objects), 0);
    range_origin_.assign(static_cast<std::size_t>(objects), {});
  }
  for (std::size_t j = 0; j < step.frozen.size() && j < frozen_.size(); ++j) {
    frozen_[j] = frozen_[j] || step.frozen[j];
  }
  if (!step.tracking) return;
  const UavState& uav = *step.uav;
  for (int j = 0; j < objects; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const Eigen::Vector3d object = scenario.ObjectPosition(j);
    const Eigen::Vector3d relative = object - uav.position;
    // Cramér-Rao bound: every bearing adds H^T R^-1 H at the truth with
    // the world's own sigma, and what its range-dependent size says; the first
    // sighting's range guess adds its information along that line of sight
    // (RangeGuessSigma).
    // A moving obstacle has the posterior bound of its motion, with the
    // world's prior on its velocity (world_prior.h).
    const bool still = j == scenario.destination_index() ||
                       !config_.scenario.motion_model().moves();
    if (!still) {
      PosteriorFisherInformation& pcrb = posterior_[ju];
      const bool sighted = ju < step.sightings.size() && step.sightings[ju];
      if (std::isfinite(posterior_time_[ju])) {
        pcrb.Predict(step.t - posterior_time_[ju]);
        posterior_time_[ju] = step.t;
      }
      if (sighted) {
        if (!seen_[ju]) {
          seen_[ju] = 1;
          posterior_time_[ju] = step.t;
          pcrb.AddRangePrior(relative,
                             RangeGuessStd(config_.scenario, relative.norm()));
          pcrb.AddVelocityPrior(
              VelocityPriorCovariance(config_.scenario, start_, j, relative));
        }
        pcrb.AddBearing(relative, step.sightings[ju]->sigma,
                        Camera(config_.camera).NoiseLogSlope(relative.norm()));
      }
    }
    if (still && ju < step.sightings.size() && step.sightings[ju]) {
      const double sigma = step.sightings[ju]->sigma;
      if (!seen_[ju]) {
        seen_[ju] = 1;
        information_[ju].AddRangePrior(
            relative, RangeGuessStd(config_.scenario, relative.norm()));
      }
      // The world's noise grows with the range (eq 16-17), and its size is
      // information about the range too.
      const double log_slope =
          Camera(config_.camera).NoiseLogSlope(relative.norm());
      information_[ju].AddBearing(relative, sigma, log_slope);
      bearings_only_[ju].AddBearing(relative, sigma, log_slope);
    }
    // The track slot that follows object j (with data association, any).
    const int found = SlotOfObject(step, j);
    if (found < 0) continue;
    const auto slot = static_cast<std::size_t>(found);
    const Track& track = (*step.tracks)[slot];
    if (!track.initialized() ||
        (slot < step.frozen.size() && step.frozen[slot])) {
      continue;
    }
    const Estimator& estimator = track.estimator();
    TrackSample s;
    s.t = step.t;
    s.closed_loop = track.phase() == Track::Phase::kClosedLoop;
    const Eigen::Vector3d e = estimator.InertialPosition(uav) - object;
    const Eigen::Vector3d u = relative.normalized();
    s.error = e.norm();
    s.error_los = e.dot(u);
    s.error_cross = (e - s.error_los * u).norm();
    const Eigen::Matrix3d P = estimator.InertialCovariance(uav);
    s.nees_inertial = Mahalanobis<3>(e, P);
    s.reported_sigma = std::sqrt(std::max(0.0, P.trace()));
    const NativeEstimate native = estimator.Native();
    const NativeVector en =
        NativeError(estimator, uav, object, scenario.ObjectVelocity(j));
    s.nees_native = NativeMahalanobis(en, native.P);
    for (int c = 0; c < 3 && c < en.size(); ++c) {
      const double var = native.P(c, c);
      s.sigma_ratio[c] = var > 0.0 ? std::abs(en(c)) / std::sqrt(var) : kNaN;
    }
    const Innovation& innovation = estimator.LastInnovation();
    if (slot < step.updated.size() && step.updated[slot] && innovation.valid) {
      s.nis = Mahalanobis<2>(innovation.nu, innovation.S);
    }
    const double range = relative.norm();
    const Track::RangeChanges changes = track.range_changes(uav);
    RangeOrigin& origin = range_origin_[ju];
    if (!origin.set) origin = {true, range, changes};
    const Eigen::Vector3d estimate_relative =
        estimator.InertialPosition(uav) - uav.position;
    s.range_error = estimate_relative.norm() - range;
    s.range_error_rel = s.range_error / range;
    s.range_by_updates = changes.by_updates - origin.changes.by_updates;
    s.range_prediction_excess =
        (changes.by_prediction - origin.changes.by_prediction) -
        (range - origin.range);
    s.range_by_reinitialization =
        changes.by_reinitialization - origin.changes.by_reinitialization;
    if (j != scenario.destination_index()) {
      // The closest approach the track predicts against the truth's.
      const Eigen::Vector3d v = scenario.ObjectVelocity(j);
      const Eigen::Vector3d v_hat = estimator.InertialVelocity(uav);
      s.velocity_error = (v_hat - v).norm();
      const Eigen::Vector3d w_hat = v_hat - uav.velocity;
      const CpaPrediction predicted = PredictCpa(estimate_relative, w_hat);
      const CpaPrediction truth = PredictCpa(relative, v - uav.velocity);
      s.cpa_miss_error = predicted.miss - truth.miss;
      s.cpa_time_error = predicted.time - truth.time;
      const double variance = PredictedMissVariance(
          estimate_relative, w_hat, estimator.InertialStateCovariance(uav));
      s.cpa_miss_nees = variance > 0.0
                            ? s.cpa_miss_error * s.cpa_miss_error / variance
                            : kNaN;
    }
    if (!still) {
      if (const auto bound = posterior_[ju].Bound()) {
        const Eigen::Matrix3d position = bound->topLeftCorner<3, 3>();
        s.crlb_trace = position.trace();
        s.crlb_range_variance = u.dot(position * u);
      }
    } else if (const auto bound = information_[ju].Bound()) {
      s.crlb_trace = bound->trace();
      s.crlb_range_variance = u.dot(*bound * u);
    }
    if (const auto bound = bearings_only_[ju].Bound()) {
      s.crlb_bearings_only_trace = bound->trace();
    }
    series_.samples[ju].push_back(s);
  }
}

void TrackMetricsRecorder::OnEnd(const EpisodeResult& result) {
  const int obstacles = static_cast<int>(result.obstacles.size());
  const int objects = obstacles + 1;
  series_.samples.resize(static_cast<std::size_t>(objects));
  // What time-to-go counts down to: an obstacle's closest approach, the
  // destination's arrival (tracks stop there) or else the end of the run.
  // A failed run never reached them: NaN, so its samples stay out of the
  // time-to-go bins and of the tgo 5 s and closest-approach moments.
  const bool failed = result.status == RunStatus::kFailed;
  series_.reference_time.assign(
      static_cast<std::size_t>(objects),
      failed ? kNaN
             : (std::isfinite(result.arrival_time) ? result.arrival_time
                                                   : result.final_time));
  for (int i = 0; i < obstacles && !failed; ++i) {
    series_.reference_time[static_cast<std::size_t>(i)] =
        result.obstacles[static_cast<std::size_t>(i)].time_of_closest_approach;
  }
  const double dt = config_.sim.dt;
  const double prerun_end = config_.track.prerun_duration;
  metrics_.assign(static_cast<std::size_t>(objects), TrackMetrics{});
  for (int j = 0; j < objects; ++j) {
    const auto& samples = series_.samples[static_cast<std::size_t>(j)];
    const double reference =
        series_.reference_time[static_cast<std::size_t>(j)];
    double sum_sq = 0.0, nees = 0.0, nees_native = 0.0, nis = 0.0;
    long long n = 0, n_nees = 0, n_native = 0, n_nis = 0, n_ratio[3] = {};
    long long within[3][3] = {};
    long long nees_inside = 0;
    for (const TrackSample& s : samples) {
      if (!s.closed_loop || !std::isfinite(s.error)) continue;
      sum_sq += s.error * s.error;
      ++n;
      if (std::isfinite(s.nees_inertial)) {
        nees += s.nees_inertial;
        ++n_nees;
        nees_inside +=
            s.nees_inertial >= nees_lo_ && s.nees_inertial <= nees_hi_;
      }
      if (std::isfinite(s.nees_native))
        nees_native += s.nees_native, ++n_native;
      if (std::isfinite(s.nis)) nis += s.nis, ++n_nis;
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(s.sigma_ratio[c])) continue;
        ++n_ratio[c];
        for (int kappa = 1; kappa <= 3; ++kappa) {
          within[kappa - 1][c] += s.sigma_ratio[c] <= kappa;
        }
      }
    }
    auto mean = [](double sum, long long count) {
      return count > 0 ? sum / static_cast<double>(count) : kNaN;
    };
    const TrackSample* at_prerun = Nearest(samples, prerun_end, dt);
    const TrackSample* at_tgo5 = Nearest(samples, reference - 5.0, dt);
    const TrackSample* at_closest = Nearest(samples, reference, dt);
    auto error_at = [](const TrackSample* s) { return s ? s->error : kNaN; };
    auto bound_at = [](const TrackSample* s) {
      return s ? RootOr(s->crlb_trace) : kNaN;
    };
    auto bearings_only_at = [](const TrackSample* s) {
      return s ? RootOr(s->crlb_bearings_only_trace) : kNaN;
    };
    TrackMetrics& m = metrics_[static_cast<std::size_t>(j)];
    m.rmse = n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : kNaN;
    m.error_prerun_end = error_at(at_prerun);
    m.error_tgo5 = error_at(at_tgo5);
    m.error_closest = error_at(at_closest);
    m.crlb_prerun_end = bound_at(at_prerun);
    m.crlb_tgo5 = bound_at(at_tgo5);
    m.crlb_closest = bound_at(at_closest);
    m.crlb_bearings_only_tgo5 = bearings_only_at(at_tgo5);
    m.crlb_bearings_only_closest = bearings_only_at(at_closest);
    m.anees = mean(nees, n_nees);
    m.nees_coverage = mean(static_cast<double>(nees_inside), n_nees);
    m.anees_native = mean(nees_native, n_native);
    m.anis = mean(nis, n_nis);
    // Divergence: the run failed or the track froze after a failure, or the
    // final error is beyond the stated multiple of the track's own sigma
    // sqrt(trace P) at its last step.
    const bool froze =
        static_cast<std::size_t>(j) < frozen_.size() && frozen_[j];
    double diverged = result.status == RunStatus::kFailed || froze ? 1.0 : 0.0;
    if (diverged == 0.0 && samples.empty()) diverged = kNaN;  // never ran
    if (diverged == 0.0 && !samples.empty()) {
      const TrackSample& last = samples.back();
      diverged = !(last.error <=
                   config_.metrics.divergence_sigmas * last.reported_sigma);
    }
    m.diverged = diverged;
    // The range-bias diagnostic: the relative error at the stated moments,
    // and at 5 s to go the signed error [m] split into where the track
    // started (its first sample's error plus the Step 5 re-initialisation),
    // what the updates added and what the predictions added beyond the
    // true range change.
    m.range_error_rel_tgo5 = at_tgo5 ? at_tgo5->range_error_rel : kNaN;
    m.range_error_rel_closest = at_closest ? at_closest->range_error_rel : kNaN;
    m.range_error_tgo5 = at_tgo5 ? at_tgo5->range_error : kNaN;
    m.range_start_tgo5 =
        at_tgo5 && !samples.empty()
            ? samples.front().range_error + at_tgo5->range_by_reinitialization
            : kNaN;
    m.range_by_updates_tgo5 = at_tgo5 ? at_tgo5->range_by_updates : kNaN;
    m.range_prediction_excess_tgo5 =
        at_tgo5 ? at_tgo5->range_prediction_excess : kNaN;
    m.velocity_error_tgo5 = at_tgo5 ? at_tgo5->velocity_error : kNaN;
    m.cpa_miss_error_tgo5 = at_tgo5 ? at_tgo5->cpa_miss_error : kNaN;
    m.cpa_time_error_tgo5 = at_tgo5 ? at_tgo5->cpa_time_error : kNaN;
    m.cpa_miss_nees_tgo5 = at_tgo5 ? at_tgo5->cpa_miss_nees : kNaN;
    for (int kappa = 1; kappa <= 3; ++kappa) {
      for (int c = 0; c < 3; ++c) {
        m.within_sigma[kappa - 1][c] =
            mean(static_cast<double>(within[kappa - 1][c]), n_ratio[c]);
      }
    }
  }
}

void TrackMetricsRecorder::StoreMetrics(EpisodeResult& result) const {
  result.tracks.resize(metrics_.size());
  for (std::size_t j = 0; j < metrics_.size(); ++j) {
    result.tracks[j].metrics = metrics_[j];
  }
  result.has_metrics = true;
}

}  // namespace avoidlab
