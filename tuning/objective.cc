#include "avoidlab/tuning/objective.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/not_a_number.h"
#include "avoidlab/record/success_bands.h"
#include "avoidlab/stats/chi_square_band.h"

namespace avoidlab {
namespace {

// Pseudo-Huber penalty of the relative closest-approach error, the width of
// band S-1, normalised so that touching the obstacle (D = 0) scores 1.
double ClosenessPenalty(double ratio) {
  auto psi = [](double e) {
    return std::sqrt(1.0 + (e / 0.1) * (e / 0.1)) - 1.0;
  };
  if (!std::isfinite(ratio)) return 1.0;
  return std::min(psi(ratio - 1.0) / psi(1.0), 1.0);
}

double SurrogateOfRun(const EpisodeResult& r) {
  if (r.status != RunStatus::kOk || r.obstacles.empty()) return 1.0;
  double closeness = 0.0;
  for (const ObstacleOutcome& o : r.obstacles) {
    closeness += ClosenessPenalty(o.closest_approach / o.safety_radius);
  }
  closeness /= static_cast<double>(r.obstacles.size());
  const double m = r.destination_miss / kDestinationMissLimit;
  const double miss = std::isfinite(m) ? std::min(m * m, 1.0) : 1.0;
  return 0.5 * (closeness + miss);
}

double MissOfRun(const EpisodeResult& r) {
  if (r.status == RunStatus::kFailed) return 1.0;
  const double m = r.destination_miss / kDestinationMissLimit;
  return std::isfinite(m) ? std::min(m, 1.0) : 1.0;
}

constexpr const char* kEstimationTerms[] = {
    "crlb_ratio", "crlb_outliers", "rmse_crlb", "nees_coverage", "anees_band"};

// Obstacle i's per-run metrics (null without them).
const TrackMetrics* ObstacleMetrics(const EpisodeResult& r, int i) {
  const auto iu = static_cast<std::size_t>(i);
  return r.has_metrics && iu < r.tracks.size() ? &r.tracks[iu].metrics
                                               : nullptr;
}

double BoundRatio(const TrackMetrics* m, double TrackMetrics::*error,
                  double TrackMetrics::*bound) {
  return m ? m->*error / (m->*bound) : kNaN;
}

double CrlbRatioOfRun(const EpisodeResult& r) {
  const int obstacles = r.obstacle_count();
  if (obstacles == 0) return 1.0;
  double sum = 0.0;
  for (int i = 0; i < obstacles; ++i) {
    const double ratio =
        BoundRatio(ObstacleMetrics(r, i), &TrackMetrics::error_tgo5,
                   &TrackMetrics::crlb_tgo5);
    sum +=
        std::isfinite(ratio) ? std::clamp((ratio - 1.0) / 9.0, 0.0, 1.0) : 1.0;
  }
  return sum / obstacles;
}

double CrlbOutlierOfRun(const EpisodeResult& r) {
  for (int i = 0; i < r.obstacle_count(); ++i) {
    const TrackMetrics* m = ObstacleMetrics(r, i);
    for (const double ratio :
         {BoundRatio(m, &TrackMetrics::error_tgo5, &TrackMetrics::crlb_tgo5),
          BoundRatio(m, &TrackMetrics::error_closest,
                     &TrackMetrics::crlb_closest)}) {
      if (!(ratio <= 10.0)) return 1.0;
    }
  }
  return r.obstacle_count() > 0 ? 0.0 : 1.0;
}

double NeesCoverageLossOfRun(const EpisodeResult& r) {
  const int obstacles = r.obstacle_count();
  if (r.status == RunStatus::kFailed || obstacles == 0) return 1.0;
  double sum = 0.0;
  for (int i = 0; i < obstacles; ++i) {
    const TrackMetrics* m = ObstacleMetrics(r, i);
    sum += m && std::isfinite(m->nees_coverage) ? 1.0 - m->nees_coverage : 1.0;
  }
  return sum / obstacles;
}

double RmseCrlbLoss(const std::vector<EpisodeResult>& runs) {
  double se = 0.0, sb = 0.0;
  for (const EpisodeResult& r : runs) {
    for (int i = 0; i < r.obstacle_count(); ++i) {
      const TrackMetrics* m = ObstacleMetrics(r, i);
      if (!m || !std::isfinite(m->error_tgo5) || !std::isfinite(m->crlb_tgo5))
        continue;
      se += m->error_tgo5 * m->error_tgo5;
      sb += m->crlb_tgo5 * m->crlb_tgo5;
    }
  }
  if (!(se > 0.0)) return sb > 0.0 ? 0.0 : 1.0;
  return 1.0 - std::min(1.0, std::sqrt(sb / se));
}

// Per obstacle, the steps' ANEES over the runs (samples grouped by their
// time, which every run computes the same way), and the share of the
// post-pre-run steps inside the 95 % band; averaged over the obstacles.
double AneesBandLoss(const std::vector<EpisodeResult>& runs) {
  int obstacles = 0;
  for (const EpisodeResult& r : runs) {
    obstacles = std::max(obstacles, r.obstacle_count());
  }
  if (obstacles == 0) return 1.0;
  double loss = 0.0;
  for (int i = 0; i < obstacles; ++i) {
    std::vector<std::pair<double, double>> nees;  // (t, NEES), closed loop
    for (const EpisodeResult& r : runs) {
      if (!r.series || static_cast<std::size_t>(i) >= r.series->samples.size())
        continue;
      for (const TrackSample& s :
           r.series->samples[static_cast<std::size_t>(i)]) {
        if (s.closed_loop && std::isfinite(s.nees_inertial)) {
          nees.emplace_back(s.t, s.nees_inertial);
        }
      }
    }
    std::sort(nees.begin(), nees.end());
    long long steps = 0, inside = 0;
    for (std::size_t a = 0; a < nees.size();) {
      std::size_t b = a;
      double sum = 0.0;
      while (b < nees.size() && nees[b].first == nees[a].first) {
        sum += nees[b++].second;
      }
      const auto n = static_cast<long long>(b - a);
      ++steps;
      inside +=
          AverageChiSquareBand(3, n).Contains(sum / static_cast<double>(n));
      a = b;
    }
    loss += steps > 0 ? 1.0 - static_cast<double>(inside) / steps : 1.0;
  }
  return loss / obstacles;
}

// "s3" -> band 3, obstacle -1; "s3_ob2" -> band 3, obstacle 1.
bool ParseBandTerm(std::string_view name, int& band, int& obstacle) {
  if (name.size() < 2 || name[0] != 's' || name[1] < '1' || name[1] > '5') {
    return false;
  }
  band = name[1] - '0';
  if (name.size() == 2) {
    obstacle = -1;
    return true;
  }
  if (name.size() == 6 && name.substr(2, 3) == "_ob" && name[5] >= '1' &&
      name[5] <= '9') {
    obstacle = name[5] - '1';
    return true;
  }
  return false;
}

// The loss of a per-run term in one run (s1 scores 1 - success, so the
// term's loss over a batch is the mean of these).
double RunTermLoss(std::string_view name, const EpisodeResult& r) {
  int band = 0, obstacle = -1;
  if (ParseBandTerm(name, band, obstacle)) {
    return BandSuccess(r, band, obstacle) ? 0.0 : 1.0;
  }
  if (name == "failure_rate") return r.status == RunStatus::kFailed;
  if (name == "timeout_rate") return r.status == RunStatus::kTimeout;
  if (name == "miss") return MissOfRun(r);
  if (name == "crlb_ratio") return CrlbRatioOfRun(r);
  if (name == "crlb_outliers") return CrlbOutlierOfRun(r);
  if (name == "nees_coverage") return NeesCoverageLossOfRun(r);
  return SurrogateOfRun(r);
}

bool IsBatchTerm(std::string_view name) {
  return name == "rmse_crlb" || name == "anees_band";
}

}  // namespace

std::vector<std::string> Objective::TermNames(int obstacles) {
  std::vector<std::string> names;
  for (int b = 1; b <= kBandCount; ++b) names.push_back(fmt::format("s{}", b));
  for (int i = 1; i <= obstacles; ++i) {
    for (int b = 1; b <= kBandCount; ++b) {
      names.push_back(fmt::format("s{}_ob{}", b, i));
    }
  }
  for (const char* n : {"failure_rate", "timeout_rate", "miss", "surrogate"}) {
    names.emplace_back(n);
  }
  for (const char* n : kEstimationTerms) names.emplace_back(n);
  return names;
}

bool Objective::IsEstimationTerm(std::string_view name) {
  return std::find(std::begin(kEstimationTerms), std::end(kEstimationTerms),
                   name) != std::end(kEstimationTerms);
}

std::string Objective::BatchTerms() const {
  std::string out;
  for (const ObjectiveTerm& t : terms_) {
    if (IsBatchTerm(t.name)) {
      out += (out.empty() ? "" : ", ") + t.name;
    }
  }
  return out;
}

bool Objective::NeedsMetrics() const {
  return std::any_of(terms_.begin(), terms_.end(), [](const ObjectiveTerm& t) {
    return IsEstimationTerm(t.name);
  });
}

double TermLoss(std::string_view name, const std::vector<EpisodeResult>& runs) {
  if (runs.empty()) return 1.0;
  const double n = static_cast<double>(runs.size());
  double sum = 0.0;
  int band = 0, obstacle = -1;
  if (ParseBandTerm(name, band, obstacle)) {  // 1 - the success fraction
    for (const EpisodeResult& r : runs) sum += BandSuccess(r, band, obstacle);
    return 1.0 - sum / n;
  }
  if (name == "rmse_crlb") return RmseCrlbLoss(runs);
  if (name == "anees_band") return AneesBandLoss(runs);
  for (const EpisodeResult& r : runs) sum += RunTermLoss(name, r);
  return sum / n;
}

Status Objective::Parse(std::string_view text, int obstacles,
                        std::string_view key, Objective& objective) {
  const std::vector<std::string> names = TermNames(obstacles);
  auto known = [&names](const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  auto error = [&](const std::string& why) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    return Status::Error(
        fmt::format("{} = \"{}\": {}; terms are {}", key, text, why, list));
  };
  std::vector<ObjectiveTerm> terms;
  std::size_t i = 0;
  auto skip_space = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i])))
      ++i;
  };
  while (true) {
    skip_space();
    ObjectiveTerm term;
    // Optional weight: a number, then optionally '*'.
    if (i < text.size() &&
        (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) {
      double w = 0.0;
      const auto [end, ec] =
          std::from_chars(text.data() + i, text.data() + text.size(), w);
      if (ec != std::errc()) return error("bad weight");
      i = static_cast<std::size_t>(end - text.data());
      if (!std::isfinite(w) || w <= 0.0) {
        return error("weights must be finite and > 0");
      }
      term.weight = w;
      skip_space();
      if (i < text.size() && text[i] == '*') {
        ++i;
        skip_space();
      }
    }
    std::size_t start = i;
    while (
        i < text.size() &&
        (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) {
      ++i;
    }
    term.name = std::string(text.substr(start, i - start));
    if (term.name.empty()) return error("expected a term name");
    if (!known(term.name)) {
      return error(fmt::format("unknown term '{}'", term.name));
    }
    for (const ObjectiveTerm& t : terms) {
      if (t.name == term.name) {
        return error(fmt::format("term '{}' appears twice", term.name));
      }
    }
    terms.push_back(term);
    skip_space();
    if (i == text.size()) break;
    if (text[i] != '+')
      return error(fmt::format("expected '+' at '{}'", text.substr(i)));
    ++i;
  }
  objective.terms_ = std::move(terms);
  return Status::Ok();
}

double Objective::Worst() const {
  double sum = 0.0;
  for (const ObjectiveTerm& t : terms_) sum += t.weight;
  return sum;
}

ObjectiveValue Objective::Evaluate(
    const std::vector<EpisodeResult>& runs) const {
  ObjectiveValue v;
  for (const ObjectiveTerm& t : terms_) {
    const double loss = TermLoss(t.name, runs);
    v.terms.emplace_back(t.name, loss);
    v.value += t.weight * loss;
  }
  return v;
}

std::vector<double> Objective::RunLosses(
    const std::vector<EpisodeResult>& runs) const {
  std::vector<double> losses;
  losses.reserve(runs.size());
  for (const EpisodeResult& r : runs) {
    double value = 0.0;
    for (const ObjectiveTerm& t : terms_) {
      value += t.weight * (IsBatchTerm(t.name) ? TermLoss(t.name, {r})
                                               : RunTermLoss(t.name, r));
    }
    losses.push_back(value);
  }
  return losses;
}

std::string Objective::ToString() const {
  std::string out;
  for (const ObjectiveTerm& t : terms_) {
    out += fmt::format("{}{} {}", out.empty() ? "" : " + ",
                       FormatReal(t.weight), t.name);
  }
  return out;
}

}  // namespace avoidlab
