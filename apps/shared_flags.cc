#include "apps/shared_flags.h"

#include <fmt/format.h>

#include <iostream>

#include "sim/config_io.h"

namespace avoidlab {

void AddSharedFlags(CLI::App* sub, SharedFlags& flags) {
  flags.app = sub;
  sub->add_option("--config", flags.config_file,
                  "TOML config file (default: the built-in paper setup)");
  sub->add_option("--overlay", flags.overlays,
                  "TOML overlay applied after --config (repeatable, in order)")
      ->allow_extra_args(false);
  sub->add_option("--set", flags.sets,
                  "Override one key: --set key.path=value (repeatable)")
      ->allow_extra_args(false);
  sub->add_option("--estimator", flags.estimator,
                  "Estimator of every track: spherical_ekf | cartesian_ekf | "
                  "batch_smoother (estimator.obstacles and "
                  "estimator.destination)");
  sub->add_option("--runs", flags.runs, "Monte Carlo runs (monte_carlo.runs)");
  sub->add_option("--seed", flags.seed,
                  "Seed of all random streams "
                  "(monte_carlo.seed)");
  sub->add_option("--threads", flags.threads,
                  "Worker threads, 0 = all cores (monte_carlo.threads)");
  sub->add_option("--out", flags.out,
                  "Output directory (default: results/<command>)");
  sub->add_flag("--quiet", flags.quiet, "No progress line on stderr");
}

int BadInput(const Status& s) {
  std::cerr << "avoidlab: error: " << s.reason() << "\n";
  return kExitBadInput;
}

int Failure(const Status& s) {
  std::cerr << "avoidlab: failed: " << s.reason() << "\n";
  return kExitFailure;
}

Status CheckOutputDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) &&
      !std::filesystem::is_directory(dir, ec)) {
    return Status::Error(
        fmt::format("--out {}: exists and is not a directory", dir.string()));
  }
  return Status::Ok();
}

Status ResolveConfig(const SharedFlags& flags, Config& config) {
  config = Config{};
  if (!flags.config_file.empty()) {
    if (Status s = ApplyTomlFile(flags.config_file, config); !s.ok()) return s;
  }
  return ApplyCommandLine(flags, config);
}

Status ApplyCommandLine(const SharedFlags& flags, Config& config) {
  for (const std::string& overlay : flags.overlays) {
    if (Status s = ApplyTomlFile(overlay, config); !s.ok()) return s;
  }
  for (const std::string& set : flags.sets) {
    if (Status s = ApplySetting(set, config); !s.ok()) return s;
  }
  if (!flags.estimator.empty()) {
    for (const char* key : {"estimator.obstacles", "estimator.destination"}) {
      const std::string set = std::string(key) + "=" + flags.estimator;
      if (Status s = ApplySetting(set, config); !s.ok()) {
        return Status::Error("--estimator " + flags.estimator + ": " +
                             s.reason());
      }
    }
  }
  if (flags.app->count("--runs")) config.monte_carlo.runs = flags.runs;
  if (flags.app->count("--seed")) config.monte_carlo.seed = flags.seed;
  if (flags.app->count("--threads")) config.monte_carlo.threads = flags.threads;
  return config.Validate();
}

std::string OutputDirectory(const SharedFlags& flags,
                            const std::string& command) {
  return flags.out.empty() ? "results/" + command : flags.out;
}

nlohmann::json Invocation(int argc, char** argv) {
  nlohmann::json args = nlohmann::json::array();
  for (int i = 0; i < argc; ++i) args.push_back(argv[i]);
  return args;
}

}  // namespace avoidlab
