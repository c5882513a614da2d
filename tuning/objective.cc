#include "avoidlab/tuning/objective.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "avoidlab/common/fields.h"
#include "avoidlab/record/success_bands.h"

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
  return names;
}

double TermLoss(std::string_view name, const std::vector<EpisodeResult>& runs) {
  if (runs.empty()) return 1.0;
  const double n = static_cast<double>(runs.size());
  double sum = 0.0;
  int band = 0, obstacle = -1;
  if (ParseBandTerm(name, band, obstacle)) {
    for (const EpisodeResult& r : runs) sum += BandSuccess(r, band, obstacle);
    return 1.0 - sum / n;
  }
  for (const EpisodeResult& r : runs) {
    if (name == "failure_rate") {
      sum += r.status == RunStatus::kFailed;
    } else if (name == "timeout_rate") {
      sum += r.status == RunStatus::kTimeout;
    } else if (name == "miss") {
      sum += MissOfRun(r);
    } else {  // surrogate
      sum += SurrogateOfRun(r);
    }
  }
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

std::string Objective::ToString() const {
  std::string out;
  for (const ObjectiveTerm& t : terms_) {
    out += fmt::format("{}{} {}", out.empty() ? "" : " + ",
                       FormatReal(t.weight), t.name);
  }
  return out;
}

}  // namespace avoidlab
