#include "avoidlab/tuning/tuning_study.h"

#include <fmt/format.h>

#include <chrono>
#include <optional>

#include "avoidlab/config/config_io.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/tuning/candidate.h"
#include "avoidlab/tuning/tuning_phases.h"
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
  const auto t0 = std::chrono::steady_clock::now();
  const int threads =
      StudyThreadCount(plan.config, plan.config.monte_carlo.threads);
  const std::filesystem::path& out = request_.out_dir;
  EvaluationLog log(&journal_, recorded_, request_.clock);
  TuningRun run(plan, request_.callbacks, log, dir_, threads,
                outcome.validation_runs);
  try {
    for (const TuningPhase& phase : kTuningPhases) {
      if (Status s = (run.*phase.run)(); !s.ok()) return s;
    }
  } catch (const JournalMismatch& e) {
    return Status::Error(
        fmt::format("--resume {}: {}", out.string(), e.what()));
  } catch (const std::exception& e) {
    return Status::Error(e.what());
  }
  TuningResults& results = run.results();
  results.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  return WriteOutputs(results, outcome);
}

Status TuningStudy::WriteOutputs(const TuningResults& results,
                                 TuneOutcome& outcome) {
  const std::filesystem::path& out = request_.out_dir;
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
  manifest_.extra()["search_config_toml"] =
      DumpConfigToml(request_.plan.search_config);
  // The report, summary, overlay and manifest appear together.
  Status s = dir_.Stage("report.md", outcome.report);
  if (s.ok()) s = dir_.Stage("summary.json", summary.dump(2) + "\n");
  if (s.ok()) s = dir_.Stage("tuned.toml", outcome.tuned_overlay);
  if (s.ok()) {
    s = dir_.StageManifest(manifest_,
                           results.interrupted ? "interrupted" : "complete",
                           results.threads);
  }
  return s.ok() ? dir_.Commit() : s;
}

}  // namespace avoidlab
