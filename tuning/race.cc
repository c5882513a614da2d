#include "avoidlab/tuning/race.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

namespace avoidlab {

double RacePlan::AlphaPerLook() const {
  return looks() > 0 ? alpha / looks() : alpha;
}

Status PlanRace(const TuningOptions& tuning, long long training_runs,
                const Objective& objective, RacePlan& plan) {
  plan = RacePlan{};
  if (tuning.stages.empty()) return Status::Ok();
  const std::vector<long long>& s = tuning.stages;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i] <= s[i - 1]) {
      return Status::Error(fmt::format(
          "tuning.stages = [{}]: stages must increase (element {} = {} follows "
          "{})",
          fmt::join(s, ", "), i, s[i], s[i - 1]));
    }
  }
  if (s.back() != training_runs) {
    return Status::Error(fmt::format(
        "tuning.stages = [{}]: the last stage must be the training run count "
        "monte_carlo.runs = {} (the incumbent and the tuned point fly every "
        "training run); give stages that end at it, or tuning.stages = [] to "
        "fly every candidate on every run",
        fmt::join(s, ", "), training_runs));
  }
  if (const std::string batch = objective.BatchTerms(); !batch.empty()) {
    return Status::Error(fmt::format(
        "tuning.stages: racing compares per-run losses, but {} in "
        "tuning.objective are statistics of the whole batch; remove them or "
        "the stages",
        batch));
  }
  plan.stages = s;
  plan.alpha = tuning.race_alpha;
  return Status::Ok();
}

bool ConsiderForIncumbent(const EvaluationRecord& record,
                          Incumbent& incumbent) {
  const auto losses = record.details.find("run_losses");
  if (losses == record.details.end() || !losses->is_array()) return false;
  if (!incumbent.empty() && !(record.objective < incumbent.objective)) {
    return false;
  }
  incumbent.objective = record.objective;
  incumbent.losses = losses->get<std::vector<double>>();
  return true;
}

nlohmann::json RaceLook::ToJson() const {
  return {{"runs", test.runs},
          {"mean_difference", test.mean_difference},
          {"standard_error", test.standard_error},
          {"p_worse", test.p_greater},
          {"stop", stop}};
}

RaceLook LookAtStage(const RacePlan& plan, const Incumbent& incumbent,
                     std::span<const double> losses) {
  if (losses.size() > incumbent.losses.size()) {
    throw std::logic_error("LookAtStage: more runs than the incumbent flew");
  }
  RaceLook look;
  look.test = PairedT(
      losses, std::span<const double>(incumbent.losses).first(losses.size()));
  look.stop = look.test.mean_difference > 0.0 &&
              look.test.p_greater < plan.AlphaPerLook();
  return look;
}

double StoppedValue(const Incumbent& incumbent, const RaceLook& look) {
  return incumbent.objective + look.test.mean_difference;
}

RaceOutcome RunRace(const RacePlan& plan, const Incumbent& incumbent,
                    const FlyRuns& fly) {
  RaceOutcome out;
  for (std::size_t k = 0; k < plan.stages.size(); ++k) {
    const long long done = static_cast<long long>(out.losses.size());
    const std::vector<double> more = fly(done, plan.stages[k] - done);
    out.losses.insert(out.losses.end(), more.begin(), more.end());
    if (k + 1 == plan.stages.size()) break;
    out.looks.push_back(LookAtStage(plan, incumbent, out.losses));
    if (out.looks.back().stop) {
      out.stopped_value = StoppedValue(incumbent, out.looks.back());
      break;
    }
  }
  return out;
}

}  // namespace avoidlab
