#pragma once

// The flags every subcommand takes (DESIGN Command line) and how they
// resolve into a validated Config: built-in default <- --config <- each
// --overlay in order <- each --set in order <- --runs/--seed/--threads.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/status.h"
#include "sim/config.h"

namespace avoidlab {

// Exit statuses of the command line.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
// `tune` stopped by Ctrl-C (128 + SIGINT): journal intact, partial report.
inline constexpr int kExitInterrupted = 130;

struct SharedFlags {
  std::string config_file;
  std::vector<std::string> overlays;
  std::vector<std::string> sets;
  long long runs = 0;
  long long seed = 0;
  int threads = 0;
  std::string estimator;  // sets estimator.obstacles and .destination
  std::string out;
  bool quiet = false;
  bool plots = false;       // --plots (run, mc, compare)
  CLI::App* app = nullptr;  // the subcommand these flags belong to
};

void AddSharedFlags(CLI::App* subcommand, SharedFlags& flags);

// Print "avoidlab: error: ..." (bad input, exit 2) or "avoidlab: failed:
// ..." (exit 1) and return the exit status.
int BadInput(const Status& s);
int Failure(const Status& s);
// Refuses an --out that exists and is not a directory, before any work.
Status CheckOutputDirectory(const std::filesystem::path& dir);

// Applies --overlay..., --set..., --estimator, --runs, --seed, --threads to
// `config` (after its --config), then validates.
Status ApplyCommandLine(const SharedFlags& flags, Config& config);

// Resolves and validates; the error names the key and the allowed range.
// Order: default, --config, --overlay..., --set..., --estimator, --runs,
// --seed, --threads.
Status ResolveConfig(const SharedFlags& flags, Config& config);

// --out, or results/<command> when not given.
std::string OutputDirectory(const SharedFlags& flags,
                            const std::string& command);

// The command and arguments, for manifest.json.
nlohmann::json Invocation(int argc, char** argv);

}  // namespace avoidlab
