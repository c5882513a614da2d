#pragma once

// `avoidlab reproduce`: the paper's Tables 2-4, each study of a table a
// Monte Carlo study in its own folder (table2_dgg/, ...), measured beside
// the published values. The output (a directory, or in memory):
//   tables.txt    the tables, paper beside measured, and each study's footer
//   summary.json  every study's summary with the published percentages
//   manifest.json written first ("running"), last ("complete"), or marked
//                 "interrupted" with the finished studies and the stopped
//                 study's runs.partial.csv beside it (--resume continues)

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/study/output_files.h"
#include "avoidlab/study/paper_studies.h"
#include "avoidlab/study/study.h"

namespace avoidlab {

struct ReproductionRequest {
  Config base;                          // the resolved config
  std::vector<int> tables = {2, 3, 4};  // each 2, 3 or 4
  std::filesystem::path out_dir;        // or, with `memory`, nothing
  OutputFiles* memory = nullptr;        // keep the files here instead
  bool quiet = false;
  bool resume = false;
  nlohmann::json invocation;
  std::function<bool()> stop_requested;  // default: Ctrl-C or SIGTERM
  // Each table's text as it is finished, then the closing line: the parts
  // of tables.txt in order (the command line prints them).
  std::function<void(const std::string& text)> on_table = {};
};

struct ReproducedStudy {
  const PaperStudy* study = nullptr;
  StudyOutcome outcome;
};

struct ReproductionOutcome {
  std::vector<ReproducedStudy> studies;  // in table order, finished ones
  std::string tables_text;               // tables.txt
  nlohmann::json summary;                // summary.json
  int threads = 1;
  double wall_seconds = 0.0;
  // Stopped inside `interrupted_study` (its runs so far are in the study's
  // outcome, the last of `studies`).
  bool interrupted = false;
  std::string interrupted_study;
};

// The checks RunReproduction makes first, for a caller that must refuse bad
// input before it touches the output (the --out policy): the tables, and
// the memory preflight of every study's config.
Status CheckReproduction(const ReproductionRequest& request);

// CheckReproduction (a refusal is bad_input), then the studies in order. A
// non-ok status is bad input or a failed write; an interrupted reproduction is
// not an error.
Status RunReproduction(const ReproductionRequest& request,
                       ReproductionOutcome& outcome, bool* bad_input = nullptr);

}  // namespace avoidlab
