#pragma once

// runs.csv and timing.csv, written and read through the record's one
// declaration (EpisodeResult::DescribeColumns). runs.csv: one row per run,
// every per-run value and the failure reason. Numbers are printed in their
// shortest round-trip form, so the file is byte-identical whenever the
// results are bit-identical, and reads back to the same doubles. A value
// that does not exist is an empty cell; nan or inf only where the
// arithmetic produced one (record/record_visitor.h, Missing).

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/record/run_record.h"
#include "avoidlab/record/table.h"

namespace avoidlab {

// The columns of a study's runs.csv: the obstacle count, whether the
// track metrics are on (metrics.enabled appends their columns) and the
// data association's (association.method = gnn, pda or jpda appends theirs).
struct RunsCsvLayout {
  int obstacles = 1;
  bool with_metrics = false;
  bool with_association = false;
};

std::string RunsCsvHeader(const RunsCsvLayout& layout);
std::string RunsCsvRow(const EpisodeResult& result,
                       const RunsCsvLayout& layout);
// The header and one row per result, in the order given.
std::string RunsCsv(const std::vector<EpisodeResult>& results,
                    const RunsCsvLayout& layout);
// The number of runs.csv columns.
std::size_t RunsCsvColumnCount(const RunsCsvLayout& layout);

// runs.csv and timing.csv as declared tables (record/table.h), their
// schema made from the run record's declaration and each cell by its rules
// (record/record_visitor.h, Missing): the writers below render these, and
// the study database and the Python package read their typed cells.
TableSchema RunsSchema(const RunsCsvLayout& layout);
TableSchema TimingSchema();
Table RunsTable(const std::vector<EpisodeResult>& results,
                const RunsCsvLayout& layout);
Table TimingTable(const std::vector<EpisodeResult>& results);

// timing.csv: the wall and CPU time of each run, not deterministic (never
// in runs.csv).
std::string TimingCsv(const std::vector<EpisodeResult>& results);

// One row (without its newline) of a runs.csv of `layout` into `result`:
// every stored column, so the record equals the one written, but for its
// timings and per-step series. Errors name the column.
Status ParseRunsCsvRow(std::string_view row, const RunsCsvLayout& layout,
                       EpisodeResult& result);

// The whole rows of `text` (header first, as RunsCsvHeader writes it for
// `layout`), by run index, each row's text (newline included) kept byte
// for byte. A last row without its newline (a killed writer) is dropped;
// `whole_bytes` receives the length of the header and the whole rows.
// Run indices must lie in [0, runs). `source` names the file in messages.
struct RunsCsvRows {
  std::map<long long, std::pair<std::string, EpisodeResult>> rows;
  long long whole_bytes = 0;
};
Status ReadRunsCsv(std::string_view text, std::string_view source,
                   const RunsCsvLayout& layout, long long runs,
                   RunsCsvRows& out);

}  // namespace avoidlab
