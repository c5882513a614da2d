#pragma once

// The results of a tuning study and the files made from them: report.md,
// summary.json and tuned.toml. Everything is computed from the journal's
// evaluation records, so a resumed study reports exactly what an
// uninterrupted one does.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "avoidlab/tuning/journal.h"
#include "avoidlab/tuning/search.h"
#include "avoidlab/tuning/tuning_plan.h"

namespace avoidlab {

// The untuned and tuned parameters on one scenario's validation runs.
struct ScenarioValidation {
  const TuningScenario* scenario = nullptr;
  std::optional<EvaluationRecord> untuned, tuned;
};

struct TuningResults {
  const TuningPlan* plan = nullptr;
  bool interrupted = false;
  SearchResult search;
  EvaluationRecord baseline_train;  // untuned, training runs, search settings
  EvaluationRecord tuned_train;     // the tuned point, same runs and settings
  bool tuned_is_baseline = false;   // no candidate beat the untuned values
  // Training runs with the config as is (only with tuning.search_settings).
  std::optional<EvaluationRecord> baseline_final_train, tuned_final_train;
  // One per scenario of the plan, in its order (empty when interrupted).
  std::vector<ScenarioValidation> validations;
  int threads = 1;
  double wall_seconds = 0.0;        // this session
  double validation_seconds = 0.0;  // recorded wall time of the validation
};

std::string TuningReportMarkdown(const TuningResults& results,
                                 const std::string& out_dir);
nlohmann::json TuningSummaryJson(const TuningResults& results);
// The tuned parameters as a TOML overlay, grouped by section.
std::string TunedOverlayToml(const TuningResults& results);

}  // namespace avoidlab
