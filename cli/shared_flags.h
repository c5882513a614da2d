#pragma once

// The flags every subcommand takes (docs/cli.md, Shared flags) and how they
// resolve into a validated Config: built-in default <- --config <- each
// --overlay in order <- each --set in order <- --runs/--seed/--threads.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"

// CLI11 stays in the two files that build the command line (main.cc,
// shared_flags.cc): it is the heaviest header of the project.
namespace CLI {
class App;
class Option;
class Error;
}  // namespace CLI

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
  bool plots = false;  // --plots (run, mc, compare)
  bool force = false;  // --force: write into any --out (see PrepareOut)
  std::string resume;  // --resume DIR (mc, reproduce)
  std::string db;      // --db FILE: the study database (cli/study_recording.h)
  bool no_db = false;  // --no-db: record the study nowhere
  CLI::App* app = nullptr;  // the subcommand these flags belong to
};

// Every value is checked when CLI11 parses it (cli/flag_parsing.h): an
// empty --config, --overlay, --estimator or --out, and a --runs, --seed or
// --threads that is not a decimal integer in the range of its config key
// (monte_carlo.runs, .seed, .threads, read from the field declarations) are
// refused with a message quoting the text given (exit 2).
void AddSharedFlags(CLI::App* subcommand, SharedFlags& flags);

// An option holding a decimal integer in [lo, hi] (ParseIntegerFlag);
// `key` names the config key it sets, "" for none.
CLI::Option* AddIntegerOption(CLI::App* subcommand, const std::string& name,
                              long long& target, long long lo, long long hi,
                              std::string_view key,
                              const std::string& description);
// An option holding a non-empty text; `expected` says what it takes ("a
// directory") in the message for an empty one.
CLI::Option* AddTextOption(CLI::App* subcommand, const std::string& name,
                           std::string& target, const std::string& expected,
                           const std::string& description);
// The allowed range of an integer config key ("monte_carlo.runs"), from its
// field declaration.
struct IntegerRange {
  long long lo;
  long long hi;
};
IntegerRange IntegerKeyRange(std::string_view key);

// The name messages start with: the last part of argv[0] ("avoidlab", or
// a plug-in's own tool), set by RunCommandLine.
void SetProgramName(std::string_view argv0);
const std::string& ProgramName();
// "PROGRAM COMMAND" ("avoidlab-pl mc"), the label of one command's
// messages, kept for the life of the process (the stop handlers print it).
const char* CommandLabel(std::string_view command);

// How a command-line parse error is printed: "PROGRAM: error: ...".
std::string FlagErrorMessage(const CLI::App* app, const CLI::Error& e);

// Print "PROGRAM: error: ..." (bad input, exit 2) or "PROGRAM: failed:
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
// The same from `start` instead of the built-in default (replay: the values
// a log's header states).
Status ResolveConfig(const SharedFlags& flags, const Config& start,
                     Config& config);

// --out, or results/<command> when not given.
std::string OutputDirectory(const SharedFlags& flags,
                            const std::string& command);

// The command and arguments, for manifest.json.
nlohmann::json Invocation(int argc, char** argv);

}  // namespace avoidlab
