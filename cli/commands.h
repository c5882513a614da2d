#pragma once

// The subcommands of `avoidlab`. Each returns the process exit status.

#include <array>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "avoidlab/cli/shared_flags.h"

namespace avoidlab {

struct RunFlags {
  long long run_index = 0;
  std::string record_log;  // --record-log FILE: the episode as a bearing log
};
struct ReplayFlags {
  std::string log;  // the bearing log (docs/replay.md)
  // --range-guess: the range guess [m] of a first sighting without one
  // (NaN: such a sighting is an error).
  double range_guess = std::numeric_limits<double>::quiet_NaN();
};
struct ReproduceFlags {
  std::vector<int> tables = {2, 3, 4};
};
struct TuneFlags {
  bool list = false;
  std::string resume;  // directory of an interrupted study
};
struct CompareFlags {};
// `avoidlab studies [show ID | diff A B | import DIR...]`.
struct StudiesFlags {
  std::string db;           // --db FILE (default results/avoidlab.sqlite)
  std::string action;       // "", show, diff, table, import
  std::string table, part;  // table NAME [--part P]
  std::array<long long, 2> ids{};  // show, table: the first; diff: A, B
  std::vector<std::string> dirs;
  // The list's filters and show's --config.
  std::string command, status, grep;
  std::vector<std::string> where;  // key.path=value
  long long last = 0;
  bool config = false;
};
// `avoidlab report STUDY --html FILE [--db FILE]`.
struct ReportFlags {
  std::string study;  // a study folder or a study id
  std::string html;
  std::string db;
};
struct ConfigFlags {
  bool dump = false;
  bool keys = false;
  bool columns = false;  // every output table's columns
};

int RunCommand(const SharedFlags& flags, const RunFlags& run,
               const nlohmann::json& invocation);
int ReplayCommand(const SharedFlags& flags, const ReplayFlags& replay,
                  const nlohmann::json& invocation);
int MonteCarloCommand(const SharedFlags& flags,
                      const nlohmann::json& invocation);
int ReproduceCommand(const SharedFlags& flags, const ReproduceFlags& reproduce,
                     const nlohmann::json& invocation);
int TuneCommand(const SharedFlags& flags, const TuneFlags& tune,
                const nlohmann::json& invocation);
int CompareCommand(const SharedFlags& flags, const CompareFlags& compare,
                   const nlohmann::json& invocation);
int ConfigCommand(const SharedFlags& flags, const ConfigFlags& config_flags);
int EstimatorsCommand();
int StudiesCommand(const StudiesFlags& flags);
int ReportCommand(const ReportFlags& flags);

}  // namespace avoidlab
