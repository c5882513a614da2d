#pragma once

// The subcommands of `avoidlab`. Each returns the process exit status.

#include <nlohmann/json.hpp>

#include "apps/shared_flags.h"

namespace avoidlab {

struct RunFlags {
  long long run_index = 0;
};
struct ReproduceFlags {
  std::vector<int> tables = {2, 3, 4};
};
struct TuneFlags {
  bool list = false;
  std::string resume;  // directory of an interrupted study
};
struct CompareFlags {};
struct ConfigFlags {
  bool dump = false;
  bool keys = false;
};

int RunCommand(const SharedFlags& flags, const RunFlags& run,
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

}  // namespace avoidlab
