#include "avoidlab/tuning/tuning_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "avoidlab/common/fields.h"
#include "avoidlab/record/markdown_table.h"
#include "avoidlab/record/success_bands.h"
#include "avoidlab/stats/mcnemar.h"
#include "avoidlab/stats/paired_t.h"
#include "avoidlab/study/summary.h"
#include "avoidlab/tuning/candidate.h"
#include "avoidlab/tuning/pareto_front.h"

namespace avoidlab {
namespace {

std::string Number(double x) { return fmt::format("{:.4g}", x); }

std::string Percent(const Proportion& p) {
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", p.percent, p.lo, p.hi);
}

// Band successes of a record: "all" or "ob1", "ob2", ...
Proportion Band(const EvaluationRecord& r, const std::string& which, int band) {
  const long long runs = r.details.value("runs", 0LL);
  const auto& counts = r.details.at("band_successes").at(which);
  return WilsonProportion(
      counts.at(static_cast<std::size_t>(band - 1)).get<long long>(), runs);
}

std::vector<bool> Flags(const EvaluationRecord& r, int band) {
  const std::string text =
      r.details.at("success_flags").at(BandKey(band)).get<std::string>();
  std::vector<bool> flags;
  for (char c : text) flags.push_back(c == '1');
  return flags;
}

std::string Reasons(const EvaluationRecord& r) {
  const long long failed = r.details.value("failed", 0LL);
  const long long timeouts = r.details.value("timeouts", 0LL);
  std::string out = fmt::format("{} of {} runs failed, {} timed out", failed,
                                r.details.value("runs", 0LL), timeouts);
  if (r.details.contains("failure_reasons")) {
    std::string list;
    for (const auto& [reason, count] : r.details["failure_reasons"].items()) {
      list += fmt::format("{}{} x \"{}\"", list.empty() ? "" : "; ",
                          count.get<long long>(), reason);
    }
    if (!list.empty()) out += " (" + list + ")";
  }
  if (r.details.contains("invalid")) {
    out += "; invalid candidate: " + r.details["invalid"].get<std::string>();
  }
  return out;
}

double Term(const EvaluationRecord& r, const std::string& name) {
  for (const auto& [n, v] : r.terms) {
    if (n == name) return v;
  }
  return std::nan("");
}

// Exact (shortest round trip) for tuned.toml; 4 digits for the report.
std::string ParameterValue(const Parameter& p, double x) {
  return p.integer ? fmt::format("{}", static_cast<long long>(x))
                   : FormatReal(x);
}
std::string ShortValue(const Parameter& p, double x) {
  return p.integer ? fmt::format("{}", static_cast<long long>(x))
                   : fmt::format("{:.4g}", x);
}

// Runs an evaluation flew in each training scenario (a search evaluation
// at the untuned point reuses the baseline's).
long long RunsFlown(const EvaluationRecord& r) {
  return r.details.value("same_as_baseline", false)
             ? 0
             : r.details.value("runs", 0LL);
}

// Training episodes flown by the study, and what the same evaluations
// would have flown on every training run.
struct TrainingEpisodes {
  long long flown = 0;
  long long without_racing = 0;
  // Search evaluations stopped after each look (index k: after stage k).
  std::vector<long long> stopped_at;
};

TrainingEpisodes CountTrainingEpisodes(const TuningResults& res) {
  const long long scenarios = res.plan->training_scenarios();
  const long long runs = res.plan->config.monte_carlo.runs * scenarios;
  TrainingEpisodes e;
  e.stopped_at.assign(std::max(res.plan->race.looks(), 0), 0);
  auto add = [&](const EvaluationRecord& r) {
    const long long flown = scenarios * RunsFlown(r);
    e.flown += flown;
    e.without_racing += flown > 0 ? runs : 0;
  };
  add(res.baseline_train);
  for (const EvaluationRecord& r : res.search.evaluations) {
    add(r);
    const nlohmann::json race = r.details.value("race", nlohmann::json());
    if (race.is_object() && race.value("stopped", false)) {
      const std::size_t look = race["looks"].size() - 1;
      if (look < e.stopped_at.size()) ++e.stopped_at[look];
    }
  }
  for (const auto* r : {&res.baseline_final_train, &res.tuned_final_train}) {
    if (*r) add(**r);
  }
  return e;
}

// Tuned minus untuned per-run validation losses, when both kept them.
std::optional<PairedTTest> ValidationPairedTest(const ScenarioValidation& v) {
  if (!v.untuned || !v.tuned) return std::nullopt;
  const nlohmann::json& a = v.tuned->details;
  const nlohmann::json& b = v.untuned->details;
  if (!a.contains("run_losses") || !b.contains("run_losses")) {
    return std::nullopt;
  }
  const auto tuned = a["run_losses"].get<std::vector<double>>();
  const auto untuned = b["run_losses"].get<std::vector<double>>();
  if (tuned.size() != untuned.size() || tuned.size() < 2) return std::nullopt;
  return PairedT(tuned, untuned);
}

// "table3 (training, weight 1)", "table4 (transfer)".
std::string ScenarioTitle(const TuningScenario& s) {
  return s.transfer ? fmt::format("{} (transfer)", s.name)
                    : fmt::format("{} (training, weight {})", s.name,
                                  FormatReal(s.weight));
}

// The weighted sum of the training scenarios' validation objectives.
std::optional<std::pair<double, double>> TrainingScenariosValidation(
    const TuningResults& res) {
  double untuned = 0.0, tuned = 0.0;
  bool any = false;
  for (const ScenarioValidation& v : res.validations) {
    if (v.scenario->transfer || !v.untuned || !v.tuned) continue;
    untuned += v.scenario->weight * v.untuned->objective;
    tuned += v.scenario->weight * v.tuned->objective;
    any = true;
  }
  if (!any) return std::nullopt;
  return std::make_pair(untuned, tuned);
}

// The success bands of one scenario's validation, untuned against tuned.
std::string BandsSection(const ScenarioValidation& v) {
  const EvaluationRecord& before = *v.untuned;
  const EvaluationRecord& after = *v.tuned;
  const int obstacles = v.scenario->config.scenario.obstacles;
  MarkdownTable all({"band", "untuned", "tuned", "change",
                     "only untuned / only tuned", "McNemar p"});
  for (int b = 1; b <= kBandCount; ++b) {
    const Proportion p0 = Band(before, "all", b);
    const Proportion p1 = Band(after, "all", b);
    const McNemarResult m = ExactMcNemar(Flags(before, b), Flags(after, b));
    all.Row({fmt::format("S-{}", b), Percent(p0), Percent(p1),
             fmt::format("{:+.1f}", p1.percent - p0.percent),
             fmt::format("{} / {}", m.only_before, m.only_after),
             fmt::format("{:.3g}", m.p_value)});
  }
  std::string md =
      fmt::format(
          "## Success bands on the {} validation runs{}\n\n"
          "Percent of runs with every obstacle in the band and the "
          "destination missed by less than 10 m (paper Table 1), 95 % Wilson "
          "intervals. McNemar: the exact test on the paired runs (runs in "
          "the band only untuned / only tuned); a small p says the change is "
          "unlikely to be chance.\n\n",
          before.details.value("runs", 0LL),
          v.scenario->name.empty()
              ? ""
              : fmt::format(": {}, {} obstacle(s), {} guidance",
                            ScenarioTitle(*v.scenario), obstacles,
                            kGuidanceLawNames[static_cast<int>(
                                v.scenario->config.guidance.law)])) +
      all.Text();
  if (obstacles > 1) {
    for (int i = 1; i <= obstacles; ++i) {
      MarkdownTable alone({"band", "untuned", "tuned"});
      const std::string which = ObstacleKey(i);
      for (int b = 1; b <= kBandCount; ++b) {
        alone.Row({fmt::format("S-{}", b), Percent(Band(before, which, b)),
                   Percent(Band(after, which, b))});
      }
      md += fmt::format("\nObstacle {} alone:\n\n", i) + alone.Text();
    }
  }
  md += fmt::format("\nFailures: untuned {}; tuned {}.\n\n", Reasons(before),
                    Reasons(after));
  return md;
}

nlohmann::json BandsJson(const EvaluationRecord& r, const std::string& which) {
  nlohmann::json j;
  for (int b = 1; b <= kBandCount; ++b) {
    const Proportion p = Band(r, which, b);
    j[BandKey(b)] = {{"successes", p.successes},
                     {"runs", p.trials},
                     {"percent", p.percent},
                     {"wilson95_lo", p.lo},
                     {"wilson95_hi", p.hi}};
  }
  return j;
}

// summary.json's "validation" of one scenario.
nlohmann::json ValidationJson(const TuningPlan& plan,
                              const ScenarioValidation& sv) {
  const EvaluationRecord& before = *sv.untuned;
  const EvaluationRecord& after = *sv.tuned;
  nlohmann::json v;
  v["seed"] = plan.config.tuning.validation_seed;
  v["runs"] = plan.config.tuning.validation_runs;
  v["untuned"]["bands_all_obstacles"] = BandsJson(before, "all");
  v["tuned"]["bands_all_obstacles"] = BandsJson(after, "all");
  for (int i = 1; i <= sv.scenario->config.scenario.obstacles; ++i) {
    const std::string which = ObstacleKey(i);
    v["untuned"]["bands_obstacle"].push_back(BandsJson(before, which));
    v["tuned"]["bands_obstacle"].push_back(BandsJson(after, which));
  }
  for (const char* side : {"untuned", "tuned"}) {
    const EvaluationRecord& r = std::string(side) == "tuned" ? after : before;
    v[side]["objective"] = r.objective;
    v[side]["failed"] = r.details.value("failed", 0LL);
    v[side]["timeouts"] = r.details.value("timeouts", 0LL);
    v[side]["failure_reasons"] =
        r.details.value("failure_reasons", nlohmann::json::object());
    v[side]["terms"] = nlohmann::json::object();
    for (const auto& [name, loss] : r.terms) v[side]["terms"][name] = loss;
  }
  for (int b = 1; b <= kBandCount; ++b) {
    const McNemarResult m = ExactMcNemar(Flags(before, b), Flags(after, b));
    v["mcnemar"][BandKey(b)] = {{"only_untuned", m.only_before},
                                {"only_tuned", m.only_after},
                                {"p_value", m.p_value}};
  }
  if (const std::optional<PairedTTest> t = ValidationPairedTest(sv)) {
    v["paired_t_tuned_minus_untuned"] = {
        {"mean_difference", t->mean_difference},
        {"standard_error", t->standard_error},
        {"p_two_sided", t->p_two_sided}};
  }
  return v;
}

// The evaluations on the Pareto front of the objective's terms and the
// estimators' cost per track-step: the baseline and the search evaluations
// flown on every training run (a stopped or invalid candidate was not).
struct ParetoPoint {
  const EvaluationRecord* record;
  std::vector<double> criteria;  // the terms' losses, then us per step
};

std::vector<ParetoPoint> ParetoFrontOf(const TuningResults& res) {
  std::vector<ParetoPoint> points;
  auto add = [&](const EvaluationRecord& r) {
    const nlohmann::json race = r.details.value("race", nlohmann::json());
    if (r.details.contains("invalid") ||
        r.details.contains("same_as_baseline") ||
        (race.is_object() && race.value("stopped", false))) {
      return;
    }
    ParetoPoint p{&r, {}};
    for (const auto& [name, loss] : r.terms) p.criteria.push_back(loss);
    p.criteria.push_back(r.cpu_us_per_track_step);
    points.push_back(std::move(p));
  };
  add(res.baseline_train);
  for (const EvaluationRecord& r : res.search.evaluations) add(r);
  std::vector<std::vector<double>> criteria;
  for (const ParetoPoint& p : points) criteria.push_back(p.criteria);
  std::vector<ParetoPoint> front;
  for (std::size_t i : NonDominated(criteria)) front.push_back(points[i]);
  std::stable_sort(front.begin(), front.end(),
                   [](const ParetoPoint& a, const ParetoPoint& b) {
                     return a.record->objective < b.record->objective;
                   });
  return front;
}

std::string EvaluationName(const EvaluationRecord& r) {
  return r.phase == "search" ? std::to_string(r.index) : "untuned";
}

}  // namespace

std::string TunedOverlayToml(const TuningResults& res) {
  const std::vector<Parameter>& params = res.plan->space.parameters();
  std::string out = fmt::format(
      "# avoidlab tune: {} parameters{}\n"
      "# training objective {} ({}), untuned {}\n"
      "# use: avoidlab mc --config <the study's config> --overlay tuned.toml\n",
      res.tuned_is_baseline ? "untuned (no candidate beat the config's)"
                            : "tuned",
      res.tuned_is_baseline
          ? ""
          : fmt::format(" from search evaluation {}", res.tuned_train.index),
      Number(res.tuned_train.objective), res.plan->objective.ToString(),
      Number(res.baseline_train.objective));
  if (res.interrupted) {
    out += "# INTERRUPTED: best so far, not validated (resume with --resume)\n";
  }
  // Group the keys by their table, in the order of the parameters.
  std::vector<std::string> tables;
  std::map<std::string, std::string> body;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string& key = params[i].key;
    const std::size_t dot = key.rfind('.');
    const std::string table = key.substr(0, dot);
    if (!body.contains(table)) tables.push_back(table);
    body[table] +=
        fmt::format("{} = {}\n", key.substr(dot + 1),
                    ParameterValue(params[i], res.tuned_train.physical[i]));
  }
  for (const std::string& table : tables) {
    out += fmt::format("\n[{}]\n{}", table, body[table]);
  }
  return out;
}

namespace {

// report.md's sections, in order; each returns its Markdown.

std::string SearchSettingsText(const TuningOptions& t) {
  std::string settings;
  for (const std::string& s : t.search_settings) {
    settings += (settings.empty() ? "`" : ", `") + s + "`";
  }
  return settings;
}

std::string OverviewSection(const TuningResults& res,
                            const std::string& out_dir) {
  const TuningPlan& plan = *res.plan;
  const Config& config = plan.config;
  const TuningOptions& t = config.tuning;
  const SearchResult& search = res.search;
  const long long evaluations =
      static_cast<long long>(search.evaluations.size());
  std::string md = "# Tuning report\n\n";
  if (res.interrupted) {
    md += fmt::format(
        "**Interrupted** after {} of {} search evaluations, before the "
        "validation was complete: the best point so far is below, **not "
        "validated**. Continue with `avoidlab tune --resume {}` and the same "
        "--config, --overlay and --set.\n\n",
        evaluations, t.max_evaluations, out_dir);
  }
  const double per_eval =
      evaluations > 0 ? search.evaluation_seconds / evaluations : 0.0;
  MarkdownTable table({"", ""});
  for (const TuningScenario& sc : plan.scenarios) {
    const Config& c = sc.config;
    table.Row(
        {sc.name.empty() ? "scenario" : "scenario " + ScenarioTitle(sc),
         fmt::format(
             "{} obstacle(s), {} guidance{}", c.scenario.obstacles,
             kGuidanceLawNames[static_cast<int>(c.guidance.law)],
             sc.overlay.empty() ? "" : fmt::format(" (`{}`)", sc.overlay))});
  }
  table.Row({"estimators", fmt::format("obstacles {}, destination {}",
                                       config.estimator.obstacles,
                                       config.estimator.destination)});
  table.Row({"objective (minimised)",
             fmt::format("`{}`", plan.objective.ToString())});
  table.Row(
      {"algorithm",
       fmt::format(
           "{}{}, {} start(s), budget {} evaluations{}", t.algorithm,
           t.algorithm == kTpeAlgorithm
               ? fmt::format(" ({} start-up, {} candidates, {}, seed {})",
                             t.tpe_startup, t.tpe_candidates,
                             t.tpe_multivariate ? "multivariate"
                                                : "one density per parameter",
                             t.random_seed)
           : t.local_algorithm.empty() ? ""
                                       : " with " + t.local_algorithm,
           plan.search.kind == AlgorithmKind::kLocal ? t.starts : 1,
           t.max_evaluations,
           t.max_time > 0 ? fmt::format(" or {} s", FormatReal(t.max_time))
                          : "")});
  table.Row(
      {"stop",
       fmt::format(
           "{} after {} evaluations{}", search.stop_reason, evaluations,
           search.replayed
               ? fmt::format(" ({} replayed from the journal)", search.replayed)
               : "")});
  table.Row({"training runs",
             fmt::format("seed {}, runs 0..{}", config.monte_carlo.seed,
                         config.monte_carlo.runs - 1)});
  const TrainingEpisodes episodes = CountTrainingEpisodes(res);
  table.Row({"training episodes flown",
             fmt::format(
                 "{}{}", episodes.flown,
                 plan.race.on()
                     ? fmt::format(
                           " ({} without racing: {:.1f}x fewer)",
                           episodes.without_racing,
                           episodes.flown > 0
                               ? static_cast<double>(episodes.without_racing) /
                                     static_cast<double>(episodes.flown)
                               : 1.0)
                     : "")});
  const std::string settings = SearchSettingsText(t);
  table.Row({"search-only settings",
             settings.empty()
                 ? "none"
                 : settings + " (the baseline on the training runs "
                              "too; not the validation)"});
  table.Row({"validation runs",
             fmt::format("seed {}, runs 0..{}, the config as is",
                         t.validation_seed, t.validation_runs - 1)});
  table.Row({"time", fmt::format("search {:.0f} s ({:.2f} s per evaluation, "
                                 "{:.2f} evaluations/s), validation {:.0f} "
                                 "s, this session {:.0f} s, {} threads",
                                 search.evaluation_seconds, per_eval,
                                 per_eval > 0 ? 1.0 / per_eval : 0.0,
                                 res.validation_seconds, res.wall_seconds,
                                 res.threads)});
  return md + table.Text() + "\n";
}

std::string ParametersSection(const TuningResults& res) {
  const std::vector<Parameter>& params = res.plan->space.parameters();
  MarkdownTable table({"key", "untuned", "tuned", "search bounds", "unit"});
  for (std::size_t i = 0; i < params.size(); ++i) {
    table.Row({"`" + params[i].key + "`",
               ShortValue(params[i], params[i].start),
               ShortValue(params[i], res.tuned_train.physical[i]),
               params[i].BoundsText(), params[i].unit});
  }
  return "## Parameters\n\n" + table.Text() +
         (res.tuned_is_baseline
              ? "\nNo candidate beat the untuned values on the training "
                "runs; tuned.toml holds the untuned values.\n\n"
              : fmt::format("\nTuned = search evaluation {} (start {}).\n\n",
                            res.tuned_train.index, res.tuned_train.start + 1));
}

std::string ObjectiveSection(const TuningResults& res) {
  const TuningPlan& plan = *res.plan;
  const bool family = plan.family();
  MarkdownTable table({"runs", "untuned", "tuned"});
  table.Row({SearchSettingsText(plan.config.tuning).empty()
                 ? "training"
                 : "training (search settings)",
             Number(res.baseline_train.objective),
             Number(res.tuned_train.objective)});
  if (res.baseline_final_train && res.tuned_final_train) {
    table.Row({"training (config as is)",
               Number(res.baseline_final_train->objective),
               Number(res.tuned_final_train->objective)});
  }
  for (const ScenarioValidation& v : res.validations) {
    table.Row({"validation" +
                   (family ? ", " + ScenarioTitle(*v.scenario) : std::string()),
               Number(v.untuned->objective), Number(v.tuned->objective)});
  }
  if (family && plan.training_scenarios() > 1) {
    if (const auto sum = TrainingScenariosValidation(res)) {
      table.Row({"validation, training scenarios (weighted sum)",
                 Number(sum->first), Number(sum->second)});
    }
  }
  std::string md = "## Objective (lower is better)\n\n" + table.Text();
  for (const ScenarioValidation& v : res.validations) {
    if (const std::optional<PairedTTest> t = ValidationPairedTest(v)) {
      md += fmt::format(
          "\nPaired t-test on the validation runs' own losses{} (tuned - "
          "untuned, the same runs): mean {:+.4g} (standard error {:.3g}), "
          "two-sided p = {:.3g}.\n",
          family ? ", " + v.scenario->name : "", t->mean_difference,
          t->standard_error, t->p_two_sided);
    }
  }
  if (!res.validations.empty()) {
    std::vector<std::string> header = {"term", "weight"};
    for (const ScenarioValidation& v : res.validations) {
      const std::string at = family ? " " + v.scenario->name : "";
      header.push_back("untuned" + at);
      header.push_back("tuned" + at);
    }
    MarkdownTable terms(std::move(header));
    for (const ObjectiveTerm& term : plan.objective.terms()) {
      std::vector<std::string> row = {term.name, FormatReal(term.weight)};
      for (const ScenarioValidation& v : res.validations) {
        row.push_back(Number(Term(*v.untuned, term.name)));
        row.push_back(Number(Term(*v.tuned, term.name)));
      }
      terms.Row(std::move(row));
    }
    md += "\nLoss of each term on the validation runs (0 is perfect):\n\n" +
          terms.Text();
  }
  return md + "\n";
}

std::string RacingSection(const TuningResults& res) {
  const TuningPlan& plan = *res.plan;
  if (!plan.race.on()) return "";
  const TrainingEpisodes episodes = CountTrainingEpisodes(res);
  const long long evaluations =
      static_cast<long long>(res.search.evaluations.size());
  MarkdownTable table({"stopped after", "search evaluations"});
  long long stopped = 0;
  for (std::size_t k = 0; k < episodes.stopped_at.size(); ++k) {
    table.Row({fmt::format("{} runs", plan.race.stages[k]),
               std::to_string(episodes.stopped_at[k])});
    stopped += episodes.stopped_at[k];
  }
  table.Row({fmt::format("(flown on all {})", plan.config.monte_carlo.runs),
             std::to_string(evaluations - stopped)});
  return fmt::format(
             "## Racing\n\n"
             "Stages {} training runs; a candidate stops after a stage when "
             "a one-sided paired t-test on the runs flown so far says it is "
             "worse than the incumbent (the best candidate flown on every "
             "run) at level {} / {} = {:.3g}, and reports the incumbent's "
             "objective plus its mean paired difference (docs/tuning.md, "
             "Racing).\n\n",
             fmt::join(plan.race.stages, ", "), FormatReal(plan.race.alpha),
             plan.race.looks(), plan.race.AlphaPerLook()) +
         table.Text() +
         fmt::format("\nTraining episodes: {} flown, {} without racing.\n\n",
                     episodes.flown, episodes.without_racing);
}

std::string ParetoSection(const TuningResults& res,
                          const std::string& out_dir) {
  const std::vector<ParetoPoint> front = ParetoFrontOf(res);
  if (front.empty()) return "";
  constexpr std::size_t kRows = 20;
  std::vector<std::string> header = {"evaluation", "objective"};
  for (const ObjectiveTerm& term : res.plan->objective.terms()) {
    header.push_back(term.name);
  }
  header.push_back("CPU us per track-step");
  MarkdownTable table(std::move(header));
  for (std::size_t i = 0; i < front.size() && i < kRows; ++i) {
    const EvaluationRecord& r = *front[i].record;
    std::vector<std::string> row = {EvaluationName(r), Number(r.objective)};
    for (const auto& [name, loss] : r.terms) row.push_back(Number(loss));
    row.push_back(fmt::format("{:.3g}", r.cpu_us_per_track_step));
    table.Row(std::move(row));
  }
  return fmt::format(
             "## Pareto front\n\n"
             "The {} evaluations on the training runs that no other one "
             "beats on every term of the objective and on the CPU time per "
             "track-step at once (lower is better on each; the CPU time is "
             "that of the whole episodes over the track-steps they served, "
             "measured, so it varies by some 10 % between runs of the same "
             "point), by objective{}. Plot: `experiments/plots/pareto.py "
             "{}/journal.jsonl`.\n\n",
             front.size(),
             front.size() > kRows ? fmt::format(", the best {}", kRows) : "",
             out_dir) +
         table.Text() + "\n";
}

std::string SearchSection(const TuningResults& res,
                          const std::string& out_dir) {
  std::string md = "## Search\n\n";
  for (std::size_t s = 0; s < res.search.per_start.size(); ++s) {
    md += fmt::format("- local search {}: ended by {}\n", s + 1,
                      res.search.per_start[s]);
  }
  return md +
         fmt::format(
             "- training objective: untuned {}, best {} (evaluation {})\n\n"
             "Files: `journal.jsonl` (every evaluation), `tuned.toml` (the "
             "overlay), `summary.json`, `manifest.json`, "
             "`validation/*/runs.csv`. Convergence plot: "
             "`experiments/plots/convergence.py {}/journal.jsonl`. Use the "
             "tuned parameters: `avoidlab mc --config <this config> "
             "--overlay {}/tuned.toml`.\n",
             Number(res.baseline_train.objective),
             Number(res.tuned_train.objective),
             res.tuned_is_baseline ? "the untuned values"
                                   : std::to_string(res.tuned_train.index),
             out_dir, out_dir);
}

}  // namespace

std::string TuningReportMarkdown(const TuningResults& res,
                                 const std::string& out_dir) {
  std::string md = OverviewSection(res, out_dir) + ParametersSection(res) +
                   ObjectiveSection(res);
  for (const ScenarioValidation& v : res.validations) md += BandsSection(v);
  return md + RacingSection(res) + ParetoSection(res, out_dir) +
         SearchSection(res, out_dir);
}

nlohmann::json TuningSummaryJson(const TuningResults& res) {
  const TuningPlan& plan = *res.plan;
  const std::vector<Parameter>& params = plan.space.parameters();
  nlohmann::json j;
  j["status"] = res.interrupted ? "interrupted" : "complete";
  j["algorithm"] = plan.config.tuning.algorithm;
  j["local_algorithm"] = plan.config.tuning.local_algorithm;
  j["objective"] = plan.objective.ToString();
  j["stop_reason"] = res.search.stop_reason;
  j["per_start_stop_reasons"] = res.search.per_start;
  j["evaluations"] = res.search.evaluations.size();
  j["evaluations_replayed"] = res.search.replayed;
  j["search_evaluation_seconds"] = res.search.evaluation_seconds;
  j["validation_seconds"] = res.validation_seconds;
  j["session_wall_seconds"] = res.wall_seconds;
  j["threads"] = res.threads;
  const TrainingEpisodes episodes = CountTrainingEpisodes(res);
  j["training_episodes"] = {{"flown", episodes.flown},
                            {"without_racing", episodes.without_racing}};
  nlohmann::json pareto = nlohmann::json::array();
  for (const ParetoPoint& point : ParetoFrontOf(res)) {
    const EvaluationRecord& r = *point.record;
    nlohmann::json terms = nlohmann::json::object();
    for (const auto& [name, loss] : r.terms) terms[name] = loss;
    pareto.push_back(
        {{"evaluation", EvaluationName(r)},
         {"objective", r.objective},
         {"terms", terms},
         {"cpu_us_per_track_step", std::isfinite(r.cpu_us_per_track_step)
                                       ? nlohmann::json(r.cpu_us_per_track_step)
                                       : nlohmann::json(nullptr)}});
  }
  j["pareto_front"] = pareto;
  if (res.plan->race.on()) {
    j["race"] = {{"stages", res.plan->race.stages},
                 {"alpha", res.plan->race.alpha},
                 {"alpha_per_look", res.plan->race.AlphaPerLook()},
                 {"stopped_after_stage", episodes.stopped_at}};
  }
  j["search_settings"] = plan.config.tuning.search_settings;
  j["tuned_is_untuned"] = res.tuned_is_baseline;
  j["tuned_evaluation"] = res.tuned_is_baseline
                              ? nlohmann::json(nullptr)
                              : nlohmann::json(res.tuned_train.index);
  nlohmann::json p = nlohmann::json::array();
  for (std::size_t i = 0; i < params.size(); ++i) {
    p.push_back(
        {{"key", params[i].key},
         {"untuned", params[i].start},
         {"tuned", res.tuned_train.physical[i]},
         {"lo", params[i].lo},
         {"hi", params[i].hi},
         {"scale", kSearchScaleNames[static_cast<int>(params[i].scale)]},
         {"integer", params[i].integer}});
  }
  j["parameters"] = p;
  j["objective_values"]["training"] = {
      {"untuned", res.baseline_train.objective},
      {"tuned", res.tuned_train.objective}};
  if (res.baseline_final_train && res.tuned_final_train) {
    j["objective_values"]["training_config_as_is"] = {
        {"untuned", res.baseline_final_train->objective},
        {"tuned", res.tuned_final_train->objective}};
  }
  if (!plan.family() && !res.validations.empty()) {
    const ScenarioValidation& v = res.validations[0];
    j["objective_values"]["validation"] = {{"untuned", v.untuned->objective},
                                           {"tuned", v.tuned->objective}};
    j["validation"] = ValidationJson(plan, v);
  }
  if (plan.family()) {
    nlohmann::json scenarios = nlohmann::json::array();
    for (const TuningScenario& sc : plan.scenarios) {
      nlohmann::json one = {{"name", sc.name},
                            {"overlay", sc.overlay},
                            {"weight", sc.weight},
                            {"transfer", sc.transfer},
                            {"obstacles", sc.config.scenario.obstacles}};
      for (const ScenarioValidation& v : res.validations) {
        if (v.scenario == &sc) one["validation"] = ValidationJson(plan, v);
      }
      scenarios.push_back(one);
    }
    j["scenarios"] = scenarios;
    if (const auto sum = TrainingScenariosValidation(res)) {
      j["objective_values"]["validation"] = {{"untuned", sum->first},
                                             {"tuned", sum->second}};
    }
  }
  return j;
}

}  // namespace avoidlab
