#include "avoidlab/tuning/tuning_study.h"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "avoidlab/config/config_io.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/tuning/candidate.h"
#include "avoidlab/tuning/tuning_report.h"

namespace avoidlab {
namespace {

// The folder of a study in memory: "" at the top, "tuning/x/" inside.
std::string MemoryPrefix(const std::filesystem::path& folder) {
  return folder.empty() ? std::string() : folder.string() + "/";
}

// Keys that may differ between an interrupted study and its resumption:
// they change neither the search nor any recorded value.
bool MayDifferOnResume(const std::string& key) {
  return key == "monte_carlo.threads" || key == "tuning.max_evaluations" ||
         key == "tuning.max_time";
}

nlohmann::json JournalHeader(const TuningPlan& plan) {
  nlohmann::json h;
  h["type"] = "header";
  h["format"] = 1;
  h["tool"] = "avoidlab tune";
  h["build"] = BuildAndHostInfo()["git"];
  h["config_toml"] = DumpConfigToml(plan.config);
  nlohmann::json parameters = nlohmann::json::array();
  for (const Parameter& p : plan.space.parameters()) {
    parameters.push_back(
        {{"key", p.key},
         {"lo", p.lo},
         {"hi", p.hi},
         {"scale", kSearchScaleNames[static_cast<int>(p.scale)]},
         {"integer", p.integer},
         {"start", p.start}});
  }
  h["parameters"] = parameters;
  h["objective"] = plan.objective.ToString();
  h["training"] = {{"seed", plan.config.monte_carlo.seed},
                   {"runs", plan.config.monte_carlo.runs}};
  h["validation"] = {{"seed", plan.config.tuning.validation_seed},
                     {"runs", plan.config.tuning.validation_runs}};
  // What each overlay made of the config: a changed file is a mismatch.
  if (plan.family()) {
    nlohmann::json scenarios = nlohmann::json::array();
    for (const TuningScenario& s : plan.scenarios) {
      scenarios.push_back({{"name", s.name},
                           {"overlay", s.overlay},
                           {"weight", s.weight},
                           {"transfer", s.transfer},
                           {"config_toml", DumpConfigToml(s.config)}});
    }
    h["scenarios"] = scenarios;
  }
  return h;
}

// The first key whose value differs between the journal's config and this
// one (keys that may differ on resume excepted); empty when they agree.
std::string FirstDifference(const Config& recorded, const Config& now,
                            std::string& was, std::string& is) {
  const std::vector<ConfigKey> a = ListConfigKeys(recorded);
  const std::vector<ConfigKey> b = ListConfigKeys(now);
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (MayDifferOnResume(a[i].key)) continue;
    if (a[i].key != b[i].key || a[i].default_value != b[i].default_value) {
      was = a[i].default_value;
      is = b[i].default_value;
      return a[i].key;
    }
  }
  return a.size() == b.size() ? "" : "(the list of keys)";
}

}  // namespace

TuningStudy::TuningStudy(TuneRequest request)
    : request_(std::move(request)),
      dir_(request_.memory
               ? StudyDirectory(request_.memory, OutputKind::kTune,
                                MemoryPrefix(request_.out_dir))
               : StudyDirectory(request_.out_dir, OutputKind::kTune)),
      manifest_(request_.plan.config, request_.invocation) {}
TuningStudy::~TuningStudy() = default;

Status TuningStudy::Prepare(bool& bad_input) {
  bad_input = true;
  if (request_.memory) {
    if (request_.resume) {
      return Status::Error("--resume: a study in memory cannot be resumed");
    }
    bad_input = false;
    return journal_.Create(request_.memory, dir_.Entry("journal.jsonl"),
                           JournalHeader(request_.plan));
  }
  const std::filesystem::path journal = request_.out_dir / "journal.jsonl";
  std::error_code ec;
  const bool exists = std::filesystem::exists(journal, ec);
  if (!request_.resume) {
    if (exists) {
      return Status::Error(fmt::format(
          "--out {}: holds the journal of another tuning study; continue it "
          "with --resume {} or choose another --out",
          request_.out_dir.string(), request_.out_dir.string()));
    }
    bad_input = false;
    if (Status s = EnsureDirectory(request_.out_dir); !s.ok()) return s;
    return journal_.Create(journal, JournalHeader(request_.plan));
  }
  if (!exists) {
    return Status::Error(fmt::format("--resume {}: no journal.jsonl there",
                                     request_.out_dir.string()));
  }
  nlohmann::json header;
  if (Status s = journal_.Open(journal, header, recorded_); !s.ok()) {
    return Status::Error("--resume: " + s.reason());
  }
  Config recorded;
  if (Status s = ApplyTomlText(header.value("config_toml", ""),
                               "journal header", recorded);
      !s.ok()) {
    return Status::Error("--resume: " + s.reason());
  }
  std::string was, is;
  const std::string key =
      FirstDifference(recorded, request_.plan.config, was, is);
  if (!key.empty()) {
    return Status::Error(fmt::format(
        "--resume {}: the journal does not match this config: {} was {} "
        "and is now {}; resume with the same --config, --overlay and --set "
        "as the interrupted study",
        request_.out_dir.string(), key, was, is));
  }
  // The parameter space and the objective come from the code's
  // declarations as well as the config: a rebuild may change them.
  const nlohmann::json expected = JournalHeader(request_.plan);
  for (const char* part :
       {"parameters", "objective", "training", "validation", "scenarios"}) {
    const nlohmann::json now = expected.value(part, nlohmann::json());
    if (header.value(part, nlohmann::json()) != now) {
      return Status::Error(fmt::format(
          "--resume {}: the journal's {} differ from this build's: {} was {} "
          "and is now {}",
          request_.out_dir.string(), part, part,
          header.value(part, nlohmann::json()).dump(), now.dump()));
    }
  }
  long long searched = 0;
  for (const EvaluationRecord& r : recorded_) searched += r.phase == "search";
  const TuningOptions& was_tuning = recorded.tuning;
  const TuningOptions& now_tuning = request_.plan.config.tuning;
  if (now_tuning.starts > 1 &&
      now_tuning.max_evaluations != was_tuning.max_evaluations) {
    return Status::Error(fmt::format(
        "--resume {}: tuning.max_evaluations was {} and is now {}; with "
        "tuning.starts = {} the budget decides where each local search "
        "starts, so it cannot change on resume",
        request_.out_dir.string(), was_tuning.max_evaluations,
        now_tuning.max_evaluations, now_tuning.starts));
  }
  if (searched > request_.plan.config.tuning.max_evaluations) {
    return Status::Error(fmt::format(
        "tuning.max_evaluations = {} is below the {} search evaluations the "
        "journal in {} holds",
        request_.plan.config.tuning.max_evaluations, searched,
        request_.out_dir.string()));
  }
  bad_input = false;
  if (Status s = journal_.PrepareAppend(); !s.ok()) return s;
  const std::string build = BuildAndHostInfo()["git"];
  if (header.value("build", build) != build && request_.callbacks.on_message) {
    request_.callbacks.on_message(fmt::format(
        "warning: the journal was written by build {}, this is {}; recorded "
        "evaluations are replayed as they are",
        header.value("build", std::string("?")), build));
  }
  return Status::Ok();
}

Status TuningStudy::Run(TuneOutcome& outcome) {
  const TuningPlan& plan = request_.plan;
  const TuneCallbacks& cb = request_.callbacks;
  const auto t0 = std::chrono::steady_clock::now();
  const int threads =
      StudyThreadCount(plan.config, plan.config.monte_carlo.threads);
  const std::filesystem::path& out = request_.out_dir;
  auto say = [&cb](const std::string& m) {
    if (cb.on_message) cb.on_message(m);
  };

  // The best candidate flown on every training run so far (racing).
  Incumbent incumbent;
  // Every evaluation keeps its per-run losses (the paired tests of a race
  // and of the validations use them, the study database stores them),
  // unless a term of the objective is a batch statistic: then there are
  // none.
  const bool per_run_objective = plan.objective.BatchTerms().empty();

  // One Monte Carlo batch of the scenarios at a point on (seed, runs).
  // `validation_dir`: keep the per-run success flags and write the runs to
  // out/validation/<validation_dir>/runs.csv (one scenario). `raced`: fly
  // it in the race's stages against the incumbent.
  auto evaluator = [&](const std::vector<CandidateScenario>& scenarios,
                       long long seed, long long runs, const std::string& label,
                       const std::string& validation_dir,
                       bool raced = false) -> Evaluator {
    CandidateRuns set{seed, runs, threads, !validation_dir.empty()};
    set.keep_losses = per_run_objective;
    if (raced && plan.race.on()) {
      set.race = &plan.race;
      set.incumbent = &incumbent;
    }
    return [&, scenarios, set, label,
            validation_dir](const std::vector<double>& physical) {
      MonteCarloCallbacks mc;
      if (!label.empty() && cb.on_runs) {
        mc.on_progress = [&cb, label](long long done, long long total) {
          cb.on_runs(label, done, total);
        };
      }
      std::vector<EpisodeResult> results;
      Evaluation e =
          EvaluateCandidate(plan, scenarios, physical, set, mc, &results);
      if (!validation_dir.empty() && !results.empty()) {
        // Written before the journal line, so a recorded validation always
        // has its runs.csv.
        const Config& base = *scenarios[0].base;
        if (Status s =
                dir_.Write("validation/" + validation_dir + "/runs.csv",
                           RunsCsv(results, {base.scenario.obstacles, false}));
            !s.ok()) {
          throw std::runtime_error(s.reason());
        }
        outcome.validation_runs[validation_dir] = std::move(results);
      }
      return e;
    };
  };
  // The training scenarios, with the search settings or the config as is.
  auto training = [&plan](bool search_settings) {
    std::vector<CandidateScenario> legs;
    for (const TuningScenario& s : plan.scenarios) {
      if (s.transfer) continue;
      legs.push_back({search_settings ? &s.search_config : &s.config,
                      &s.objective, s.weight, s.name});
    }
    return legs;
  };

  TuningResults results;
  results.plan = &plan;
  results.threads = threads;
  EvaluationLog log(&journal_, recorded_, request_.clock);
  const long long train_seed = plan.config.monte_carlo.seed;
  const long long train_runs = plan.config.monte_carlo.runs;
  const std::vector<double> start = plan.space.StartPhysical();
  const bool search_settings = !plan.config.tuning.search_settings.empty();
  try {
    say(
        fmt::format("baseline: the config's values on the {} training runs "
                    "(seed {})",
                    train_runs, train_seed));
    results.baseline_train = log.Fixed(
        "baseline", "untuned", start,
        evaluator(training(true), train_seed, train_runs, "baseline", ""));
    say(
        fmt::format("search: {} over {} parameter(s), budget {} evaluations of "
                    "{} runs",
                    plan.search.nlopt.algorithm, plan.space.size(),
                    plan.search.nlopt.max_evaluations, train_runs));
    ConsiderForIncumbent(results.baseline_train, incumbent);
    SearchCallbacks search_cb;
    // Every search evaluation, replayed or new and in the journal's order,
    // may become the incumbent, so a resumed race judges as the first did.
    search_cb.on_evaluation = [&](const EvaluationRecord& r,
                                  const SearchProgress& p) {
      ConsiderForIncumbent(r, incumbent);
      if (cb.on_evaluation) cb.on_evaluation(r, p);
    };
    search_cb.stop_requested = cb.stop_requested;
    // The search usually starts at the config's values, which the baseline
    // has just flown on the same runs with the same settings.
    const Evaluator train =
        evaluator(training(true), train_seed, train_runs, "", "", true);
    const EvaluationRecord& baseline = results.baseline_train;
    const Evaluator search_evaluator = [&](const std::vector<double>& x) {
      if (x == start) {
        Evaluation same{baseline.objective, baseline.terms, baseline.details};
        same.details["same_as_baseline"] = true;  // no run flown again
        return same;
      }
      return train(x);
    };
    results.search =
        RunSearch(plan.space, plan.search, search_evaluator, log, search_cb);
    const SearchResult& search = results.search;
    results.tuned_is_baseline =
        search.best < 0 ||
        !(search.evaluations[static_cast<std::size_t>(search.best)].objective <
          results.baseline_train.objective);
    results.tuned_train =
        results.tuned_is_baseline
            ? results.baseline_train
            : search.evaluations[static_cast<std::size_t>(search.best)];
    results.interrupted = search.interrupted;

    // The evaluations after the search; Ctrl-C stops before any that is not
    // already in the journal.
    auto fixed =
        [&](const std::string& phase, const std::string& label,
            const std::vector<double>& x,
            const Evaluator& evaluate) -> std::optional<EvaluationRecord> {
      if (results.interrupted) return std::nullopt;
      if (!log.HasFixed(phase, label, x) && cb.stop_requested &&
          cb.stop_requested()) {
        results.interrupted = true;
        return std::nullopt;
      }
      return log.Fixed(phase, label, x, evaluate);
    };
    const std::vector<double> tuned = results.tuned_train.physical;
    if (search_settings && !results.interrupted) {
      say("training runs with the config as is (without "
          "tuning.search_settings)");
      results.baseline_final_train =
          fixed("final_train", "untuned", start,
                evaluator(training(false), train_seed, train_runs,
                          "untuned (train)", ""));
      results.tuned_final_train =
          fixed("final_train", "tuned", tuned,
                evaluator(training(false), train_seed, train_runs,
                          "tuned (train)", ""));
    }
    const long long vseed = plan.config.tuning.validation_seed;
    const long long vruns = plan.config.tuning.validation_runs;
    if (!results.interrupted) {
      say(fmt::format(
          "validation: untuned and tuned parameters on {} held-out runs "
          "(seed {}){}",
          vruns, vseed,
          plan.family()
              ? fmt::format(" of each of {} scenarios", plan.scenarios.size())
              : ""));
    }
    // Every scenario, training then transfer, on its own: its bands, its
    // objective, its runs.csv.
    for (const TuningScenario& sc : plan.scenarios) {
      ScenarioValidation& v = results.validations.emplace_back();
      v.scenario = &sc;
      const std::vector<CandidateScenario> alone = {
          {&sc.config, &sc.objective, 1.0, ""}};
      const std::string prefix = plan.family() ? sc.name + ":" : "";
      const std::string dir = plan.family() ? sc.name + "/" : "";
      const std::string shown =
          plan.family() ? fmt::format(", {}", sc.name) : "";
      v.untuned = fixed("validation", prefix + "untuned", start,
                        evaluator(alone, vseed, vruns,
                                  fmt::format("untuned (validation{})", shown),
                                  dir + "untuned"));
      v.tuned = fixed(
          "validation", prefix + "tuned", tuned,
          evaluator(alone, vseed, vruns,
                    fmt::format("tuned (validation{})", shown), dir + "tuned"));
    }
    if (results.interrupted) {
      results.baseline_final_train.reset();
      results.tuned_final_train.reset();
      results.validations.clear();
    } else {
      for (const ScenarioValidation& v : results.validations) {
        for (const auto* r : {&*v.untuned, &*v.tuned}) {
          if (r->details.contains("invalid")) {
            return Status::Error(fmt::format(
                "the {} parameters are not valid with the config as is "
                "(without tuning.search_settings){}: {}",
                r->label,
                plan.family() ? " in scenario " + v.scenario->name : "",
                r->details["invalid"].get<std::string>()));
          }
        }
        results.validation_seconds +=
            v.untuned->wall_seconds + v.tuned->wall_seconds;
      }
    }
  } catch (const JournalMismatch& e) {
    return Status::Error(
        fmt::format("--resume {}: {}", out.string(), e.what()));
  } catch (const std::exception& e) {
    return Status::Error(e.what());
  }
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();

  outcome.interrupted = results.interrupted;
  outcome.evaluations =
      static_cast<long long>(results.search.evaluations.size());
  outcome.replayed = results.search.replayed;
  outcome.report =
      TuningReportMarkdown(results, !request_.memory ? out.string()
                                    : out.empty()    ? std::string("DIR")
                                                     : "DIR/" + out.string());
  nlohmann::json summary = TuningSummaryJson(results);
  outcome.summary = summary;
  outcome.tuned = results.tuned_train.physical;
  outcome.tuned_overlay = TunedOverlayToml(results);
  manifest_.extra()["resumed"] = request_.resume;
  manifest_.extra()["evaluations_replayed"] = results.search.replayed;
  manifest_.extra()["search_config_toml"] = DumpConfigToml(plan.search_config);
  // The report, summary, overlay and manifest appear together.
  Status s = dir_.Stage("report.md", outcome.report);
  if (s.ok()) s = dir_.Stage("summary.json", summary.dump(2) + "\n");
  if (s.ok()) s = dir_.Stage("tuned.toml", outcome.tuned_overlay);
  if (s.ok()) {
    s = dir_.StageManifest(
        manifest_, results.interrupted ? "interrupted" : "complete", threads);
  }
  return s.ok() ? dir_.Commit() : s;
}

}  // namespace avoidlab
