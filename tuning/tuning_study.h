#pragma once

// One tuning study end to end: its declared phases (tuning_phases.h) in
// order: the untuned baseline on the training runs, the search, then the
// untuned and the tuned parameters re-evaluated on held-out validation runs
// (and on the training runs with the config as is when the search used
// search-only settings). Every evaluation goes to the
// journal as it finishes; the outputs are written atomically at the end, or
// as a partial report when the search is interrupted.
//   out/journal.jsonl  every evaluation (see journal.h)
//   out/tuned.toml     the tuned parameters as an overlay (--overlay)
//   out/report.md      the report: parameters, objective, bands, McNemar
//   out/summary.json   the same, machine-readable
//   out/manifest.json  config, seeds, build, host, times
//   out/validation/{untuned,tuned}/runs.csv  the validation runs; with
//       scenario families (tuning_scenario.h) one directory per scenario,
//       out/validation/<scenario>/{untuned,tuned}/runs.csv

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/record/run_record.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/output_files.h"
#include "avoidlab/study/study_directory.h"
#include "avoidlab/tuning/journal.h"
#include "avoidlab/tuning/tuning_plan.h"
#include "avoidlab/tuning/tuning_report.h"

namespace avoidlab {

struct TuneCallbacks {
  // After each search evaluation (replayed ones included).
  std::function<void(const EvaluationRecord&, const SearchProgress&)>
      on_evaluation;
  // A line of news: "validation: untuned parameters on 1000 runs".
  std::function<void(const std::string&)> on_message;
  // Runs done in a fixed (baseline / validation) evaluation.
  std::function<void(const std::string& label, long long done, long long total)>
      on_runs;
  std::function<bool()> stop_requested;
};

struct TuneRequest {
  TuningPlan plan;
  std::filesystem::path out_dir;
  bool resume = false;
  nlohmann::json invocation;
  TuneCallbacks callbacks;
  Clock clock = SteadyClock();
  // Keep the output here instead of a directory, out_dir naming its folder
  // ("" for the top, "tuning/x" inside a comparison; the report calls the
  // top "DIR"). Nothing to resume.
  OutputFiles* memory = nullptr;
};

struct TuneOutcome {
  bool interrupted = false;
  std::string report;      // report.md
  nlohmann::json summary;  // summary.json
  // The tuned point in the plan's parameter space (the untuned values when
  // no candidate beat them), in physical units.
  std::vector<double> tuned;
  long long evaluations = 0;
  long long replayed = 0;
  std::string tuned_overlay;  // tuned.toml
  // The validation runs flown by this process, by their folder below
  // validation/ ("untuned", "tuned"; "<scenario>/tuned" in a family);
  // those replayed from a resumed journal are not here.
  std::map<std::string, std::vector<EpisodeResult>> validation_runs;
};

class TuningStudy {
 public:
  explicit TuningStudy(TuneRequest request);
  ~TuningStudy();

  // Creates the journal, or opens it for --resume and checks that it was
  // made with this config (the message names the first key that differs).
  // Nothing is simulated. `bad_input` tells a refusal (an existing journal
  // without --resume, a mismatch) from an I/O failure.
  Status Prepare(bool& bad_input);
  // Runs the study and writes the outputs. An error here is a failure
  // (exit 1); an interrupted search is not an error (outcome.interrupted).
  Status Run(TuneOutcome& outcome);

 private:
  // report.md, summary.json, tuned.toml and the manifest, together.
  Status WriteOutputs(const TuningResults& results, TuneOutcome& outcome);
  TuneRequest request_;
  Journal journal_;
  std::vector<EvaluationRecord> recorded_;
  StudyDirectory dir_;
  Manifest manifest_;
};

}  // namespace avoidlab
