// avoidlab: the command line of the framework. See README.md.

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/commands.h"
#include "apps/shared_flags.h"

int main(int argc, char** argv) {
  using namespace avoidlab;
  CLI::App app{
      "avoidlab: vision-based reactive collision avoidance of UAVs "
      "(Padhi & Gupta 2012) - estimators, guidance, Monte Carlo."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "avoidlab " AVOIDLAB_VERSION);

  SharedFlags run_shared, mc_shared, reproduce_shared, tune_shared,
      compare_shared, config_shared;
  CompareFlags compare_flags;
  RunFlags run_flags;
  ReproduceFlags reproduce_flags;
  TuneFlags tune_flags;
  ConfigFlags config_flags;

  CLI::App* run = app.add_subcommand(
      "run", "One closed-loop episode with a per-step trace (trace.csv)");
  AddSharedFlags(run, run_shared);
  run->add_option("--run-index", run_flags.run_index,
                  "Which run of the seed to fly (same as run i of `mc`)");

  CLI::App* mc = app.add_subcommand("mc", "Monte Carlo study of the config");
  AddSharedFlags(mc, mc_shared);

  CLI::App* reproduce = app.add_subcommand(
      "reproduce",
      "The paper's Tables 2-4 (DGG and NGG), measured beside published");
  AddSharedFlags(reproduce, reproduce_shared);
  reproduce
      ->add_option("--tables", reproduce_flags.tables,
                   "Which tables (2, 3, 4; default all)")
      ->delimiter(',');

  CLI::App* tune = app.add_subcommand(
      "tune",
      "Auto-tune filter parameters with NLopt against closed-loop Monte "
      "Carlo success ([tuning] section), validated on held-out runs");
  AddSharedFlags(tune, tune_shared);
  tune->add_flag("--list", tune_flags.list,
                 "Print the tunable parameters of the config and exit");
  tune->add_option("--resume", tune_flags.resume,
                   "Continue the interrupted study in DIR (same --config, "
                   "--overlay and --set)");

  CLI::App* compare = app.add_subcommand(
      "compare",
      "Compare estimators / guidance laws / tunings ([compare] variants of "
      "a config) on the same runs: bands, paired tests, NEES/NIS, CRLB");
  AddSharedFlags(compare, compare_shared);
  compare->add_flag("--plots", compare_shared.plots,
                    "Make the figures into DIR/plots (python3-matplotlib)");
  run->add_flag("--plots", run_shared.plots,
                "Trajectory 3-D/XY/XZ, accelerations and sigma bounds next "
                "to trace.csv (python3-matplotlib)");
  mc->add_flag("--plots", mc_shared.plots,
               "Closest-approach histogram (and with metrics.enabled the "
               "ANEES/ANIS and RMSE-vs-CRLB plots) in DIR/plots");

  CLI::App* config = app.add_subcommand(
      "config", "Print the resolved config (--dump, default) or the keys");
  AddSharedFlags(config, config_shared);
  auto* dump = config->add_flag("--dump", config_flags.dump,
                                "Resolved config as TOML (feeds back in)");
  config
      ->add_flag("--keys", config_flags.keys,
                 "Reference table of every key (Markdown)")
      ->excludes(dump);

  CLI::App* estimators =
      app.add_subcommand("estimators", "List the estimators and their options");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  const nlohmann::json invocation = Invocation(argc, argv);
  try {
    if (*run) return RunCommand(run_shared, run_flags, invocation);
    if (*mc) return MonteCarloCommand(mc_shared, invocation);
    if (*reproduce) {
      return ReproduceCommand(reproduce_shared, reproduce_flags, invocation);
    }
    if (*tune) return TuneCommand(tune_shared, tune_flags, invocation);
    if (*compare) {
      return CompareCommand(compare_shared, compare_flags, invocation);
    }
    if (*config) return ConfigCommand(config_shared, config_flags);
    if (*estimators) return EstimatorsCommand();
  } catch (const std::exception& e) {
    std::cerr << "avoidlab: failed: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitBadInput;
}
