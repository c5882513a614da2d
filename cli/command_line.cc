#include "avoidlab/cli/command_line.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <array>
#include <charconv>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/cli/commands.h"
#include "avoidlab/cli/data_files.h"
#include "avoidlab/cli/flag_parsing.h"
#include "avoidlab/cli/shared_flags.h"
#include "avoidlab/cli/study_recording.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/study/manifest.h"
#ifdef AVOIDLAB_WITH_MPI
#include "avoidlab/mpi/mpi_runs.h"
#endif

namespace {

using avoidlab::Status;

// `--tables 2,3 --tables 4`: every item is 2, 3 or 4, spelt so.
Status ParseTables(const std::vector<std::string>& lists,
                   std::vector<int>& tables) {
  constexpr std::string_view kExpected = "a comma-separated list of 2, 3, 4";
  std::vector<int> parsed;
  for (const std::string& list : lists) {
    const std::string quoted = avoidlab::QuoteFlagText(list);
    if (list.empty()) {
      return Status::Error(
          fmt::format("--tables '': empty value; expected {}", kExpected));
    }
    std::string_view rest = list;
    while (true) {
      const std::size_t comma = rest.find(',');
      const std::string_view item = rest.substr(0, comma);
      if (item.empty()) {
        return Status::Error(fmt::format("--tables {}: empty item; expected {}",
                                         quoted, kExpected));
      }
      if (item != "2" && item != "3" && item != "4") {
        return Status::Error(
            fmt::format("--tables {}: {} is not one of 2, 3, 4", quoted,
                        avoidlab::QuoteFlagText(item)));
      }
      parsed.push_back(item[0] - '0');
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  tables = parsed;
  return Status::Ok();
}

// `--range-guess 300`: a finite range > 0 [m], the whole text a number.
Status ParseRangeGuess(const std::string& text, double& value) {
  const std::string quoted = avoidlab::QuoteFlagText(text);
  const char* end = text.data() + text.size();
  double parsed = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), end, parsed);
  if (text.empty() || ec != std::errc() || ptr != end ||
      !std::isfinite(parsed) || parsed <= 0.0) {
    return Status::Error(fmt::format(
        "--range-guess {}: expected a finite range > 0 in metres", quoted));
  }
  value = parsed;
  return Status::Ok();
}

// A study id of `studies show|diff|table`: an integer >= 1.
long long ParseStudyId(const std::string& text) {
  long long id = 0;
  if (Status s = avoidlab::ParseIntegerFlag(
          "study id", text, 1, std::numeric_limits<long long>::max(), "", id);
      !s.ok()) {
    throw CLI::ValidationError(s.reason());
  }
  return id;
}

// `count` positional study ids (CLI11 lets a vector option take every
// positional, so each id is its own option).
void AddStudyIds(CLI::App* sub, const std::vector<std::string>& names,
                 std::array<long long, 2>& ids,
                 const std::string& description) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    sub->add_option_function<std::string>(
           names[i],
           [&ids, i](const std::string& text) { ids[i] = ParseStudyId(text); },
           description)
        ->required();
  }
}

// `avoidlab bogus`: CLI11 would only say that a subcommand is required.
Status CheckSubcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return Status::Ok();  // "A subcommand is required"
  const std::string_view first = argv[1];
  if (!first.empty() && first.front() == '-') return Status::Ok();
  std::string names;
  for (const CLI::App* sub :
       app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->check_name(std::string(first))) return Status::Ok();
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return Status::Error(fmt::format("unknown subcommand {}; expected one of: {}",
                                   avoidlab::QuoteFlagText(first), names));
}

// "--out=" as "--out ''": CLI11 would take the next argument as the value
// ("--config= --quiet" reads a file named --quiet). Only options that take
// a value are split; anything else is left to CLI11.
std::vector<std::string> SplitEmptyValues(const CLI::App& app, int argc,
                                          char** argv) {
  std::vector<std::string> args;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool empty_value = i > 0 && arg.size() > 3 && arg.starts_with("--") &&
                             arg.find('=') == arg.size() - 1;
    bool takes_value = false;
    if (empty_value) {
      const std::string name = arg.substr(0, arg.size() - 1);
      for (const CLI::App* sub :
           app.get_subcommands([](const CLI::App*) { return true; })) {
        const CLI::Option* option = sub->get_option_no_throw(name);
        if (option && option->get_expected_min() > 0) takes_value = true;
      }
    }
    if (takes_value) {
      args.push_back(arg.substr(0, arg.size() - 1));
      args.emplace_back();
    } else {
      args.push_back(arg);
    }
  }
  return args;
}

int RunCommands(int argc, char** argv) {
  using namespace avoidlab;
  CLI::App app{
      "avoidlab: vision-based reactive collision avoidance of UAVs "
      "(Padhi & Gupta 2012) - estimators, guidance, Monte Carlo."};
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionText());
  // Before the subcommands, which copy it: "PROGRAM: error: ..." (exit 2).
  app.failure_message(FlagErrorMessage);
#ifdef AVOIDLAB_WITH_MPI
  app.footer(
      "MPI: under `mpirun -np N` (or srun), mc, reproduce, compare and tune "
      "spread their runs over the N ranks, --threads threads each; rank 0 "
      "prints and writes every file, and runs.csv is byte-identical to one "
      "process (docs/mpi.md).");
#else
  app.footer(
      "MPI: not built in (configure with MPI installed, AVOIDLAB_MPI=ON, to "
      "spread runs over the ranks of `mpirun -np N`).");
#endif

  SharedFlags run_shared, mc_shared, reproduce_shared, tune_shared,
      compare_shared, config_shared, replay_shared;
  CompareFlags compare_flags;
  RunFlags run_flags;
  ReplayFlags replay_flags;
  ReproduceFlags reproduce_flags;
  TuneFlags tune_flags;
  ConfigFlags config_flags;

  CLI::App* run = app.add_subcommand(
      "run", "One closed-loop episode with a per-step trace (trace.csv)");
  AddSharedFlags(run, run_shared);
  // Any run of the seed: the streams take the index as an unsigned 64-bit
  // counter, so every long long >= 0 names a distinct episode.
  AddIntegerOption(run, "--run-index", run_flags.run_index, 0,
                   std::numeric_limits<long long>::max(), "",
                   "Which run of the seed to fly (same as run i of `mc`)");
  AddTextOption(run, "--record-log", run_flags.record_log, "a file",
                "Also write the episode as a bearing log to FILE, the input "
                "of `avoidlab replay` (docs/replay.md)")
      ->type_name("FILE");

  CLI::App* mc = app.add_subcommand("mc", "Monte Carlo study of the config");
  AddSharedFlags(mc, mc_shared);

  CLI::App* reproduce = app.add_subcommand(
      "reproduce",
      "The paper's Tables 2-4 (DGG and NGG), measured beside published");
  AddSharedFlags(reproduce, reproduce_shared);
  reproduce->add_option_function<std::vector<std::string>>(
      "--tables",
      [&reproduce_flags](const std::vector<std::string>& lists) {
        if (Status s = ParseTables(lists, reproduce_flags.tables); !s.ok()) {
          throw CLI::ValidationError(s.reason());
        }
      },
      "Which tables (2, 3, 4, comma-separated; default all)");

  CLI::App* tune = app.add_subcommand(
      "tune",
      "Auto-tune filter parameters (raced TPE or NLopt) against closed-loop "
      "Monte "
      "Carlo success ([tuning] section), validated on held-out runs");
  AddSharedFlags(tune, tune_shared);
  tune->add_flag("--list", tune_flags.list,
                 "Print the tunable parameters of the config and exit");
  AddTextOption(tune, "--resume", tune_flags.resume, "a directory",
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
  // The --out policy (docs/cli.md, The --out policy) and resumption.
  for (auto [sub, shared] : {std::pair{run, &run_shared},
                             {mc, &mc_shared},
                             {reproduce, &reproduce_shared},
                             {compare, &compare_shared}}) {
    sub->add_flag("--force", shared->force,
                  "Write into a non-empty --out that is not an output of "
                  "this command (its own files there are replaced)");
  }
  AddTextOption(mc, "--resume", mc_shared.resume, "a directory",
                "Continue the interrupted study in DIR: only its missing runs "
                "are run (same --config, --overlay, --set, --runs, --seed)");
  AddTextOption(reproduce, "--resume", reproduce_shared.resume, "a directory",
                "Continue the interrupted reproduction in DIR (same flags)");

  CLI::App* config = app.add_subcommand(
      "config",
      "Print the resolved config (--dump, default), the keys or the output "
      "tables' columns");
  AddSharedFlags(config, config_shared);
  auto* dump = config->add_flag("--dump", config_flags.dump,
                                "Resolved config as TOML (feeds back in)");
  auto* keys = config
                   ->add_flag("--keys", config_flags.keys,
                              "Reference table of every key (Markdown)")
                   ->excludes(dump);
  config
      ->add_flag("--columns", config_flags.columns,
                 "Reference tables of every output table's columns: runs.csv, "
                 "timing.csv and the declared tables (Markdown)")
      ->excludes(dump)
      ->excludes(keys);

  CLI::App* estimators =
      app.add_subcommand("estimators", "List the estimators and their options");

  CLI::App* replay = app.add_subcommand(
      "replay",
      "Run the configured estimators open loop over a recorded bearing log "
      "(docs/replay.md); writes trace.csv, runs.csv with track metrics");
  AddSharedFlags(replay, replay_shared);
  replay
      ->add_option_function<std::string>(
          "log",
          [&replay_flags](const std::string& text) {
            if (Status s = RequireNonEmptyFlag("LOG", text, "a bearing log");
                !s.ok()) {
              throw CLI::ValidationError(s.reason());
            }
            replay_flags.log = text;
          },
          "The bearing log (CSV, docs/replay.md)")
      ->required()
      ->type_name("LOG");
  replay
      ->add_option_function<std::string>(
          "--range-guess",
          [&replay_flags](const std::string& text) {
            if (Status s = ParseRangeGuess(text, replay_flags.range_guess);
                !s.ok()) {
              throw CLI::ValidationError(s.reason());
            }
          },
          "Range guess [m] of a first sighting whose row has no range_guess "
          "(default: such a row is an error)")
      ->type_name("M");
  for (auto [sub, shared] : {std::pair{run, &run_shared},
                             {mc, &mc_shared},
                             {reproduce, &reproduce_shared},
                             {tune, &tune_shared},
                             {compare, &compare_shared},
                             {replay, &replay_shared}}) {
    AddStudyDatabaseFlags(sub, *shared);
  }
  replay->add_flag("--force", replay_shared.force,
                   "Write into a non-empty --out that is not an output of "
                   "this command (its own files there are replaced)");

  StudiesFlags studies_flags;
  CLI::App* studies = app.add_subcommand(
      "studies",
      "The study database: list and filter the studies (default), show one, "
      "diff two, import study folders (docs/outputs.md)");
  AddTextOption(studies, "--db", studies_flags.db, "an SQLite file",
                "The study database (default: results/avoidlab.sqlite)")
      ->type_name("FILE");
  AddTextOption(studies, "--command", studies_flags.command, "a command",
                "Only studies of this command (run, mc, reproduce, tune, "
                "compare, replay)");
  AddTextOption(studies, "--status", studies_flags.status, "a status",
                "Only studies with this status (running, interrupted, "
                "complete, failed)");
  AddTextOption(studies, "--grep", studies_flags.grep, "a text",
                "Only studies whose folder or command line contains this "
                "text");
  studies
      ->add_option("--where", studies_flags.where,
                   "Only studies whose config has key.path=value "
                   "(guidance.law=ngg; repeatable)")
      ->allow_extra_args(false);
  AddIntegerOption(studies, "--last", studies_flags.last, 1,
                   std::numeric_limits<long long>::max(), "",
                   "Only the last N studies");
  CLI::App* studies_show =
      studies->add_subcommand("show",
                              "One study: its build, settings that "
                              "differ from the default, bands, tables");
  AddStudyIds(studies_show, {"ID"}, studies_flags.ids, "The study's id");
  studies_show->add_flag("--config", studies_flags.config,
                         "Print the study's whole config (TOML)");
  CLI::App* studies_diff = studies->add_subcommand(
      "diff",
      "Two studies: the settings that differ, the bands side by "
      "side, paired tests where the runs are common");
  AddStudyIds(studies_diff, {"A", "B"}, studies_flags.ids,
              "The two studies' ids");
  CLI::App* studies_table = studies->add_subcommand(
      "table", "One stored table of a study as its CSV (stdout)");
  AddStudyIds(studies_table, {"ID"}, studies_flags.ids, "The study's id");
  studies_table
      ->add_option("NAME", studies_flags.table,
                   "The table (runs, timing, trace, bands, ...: `studies show "
                   "ID` lists them)")
      ->required();
  AddTextOption(studies_table, "--part", studies_flags.part, "a part",
                "The part of the study holding it (variants/NAME, "
                "table2/row3, ...; default: the study's own)");
  CLI::App* studies_import = studies->add_subcommand(
      "import", "Record existing study folders (an avoidlab command's --out)");
  studies_import
      ->add_option("DIR", studies_flags.dirs, "Study folders (repeatable)")
      ->required()
      ->expected(1, std::numeric_limits<int>::max());
  studies->require_subcommand(0, 1);
  // --db and the filters may follow the action too.
  for (CLI::App* action :
       {studies_show, studies_diff, studies_table, studies_import}) {
    action->fallthrough();
  }

  ReportFlags report_flags;
  CLI::App* report = app.add_subcommand(
      "report",
      "A study as one self-contained HTML page that works offline: bands, "
      "paired differences, estimation against the bound, trajectories, "
      "tuning, configuration (docs/report.md)");
  AddTextOption(report, "STUDY", report_flags.study,
                "a study folder or a study id",
                "The study: its folder (a command's --out), or its id in the "
                "study database")
      ->required();
  AddTextOption(report, "--html", report_flags.html, "a file",
                "Write the page to FILE (its folder must exist)")
      ->required()
      ->type_name("FILE");
  AddTextOption(report, "--db", report_flags.db, "an SQLite file",
                "The study database of a study id (default: "
                "results/avoidlab.sqlite)")
      ->type_name("FILE");

  if (Status s = CheckSubcommand(app, argc, argv); !s.ok()) {
    std::cerr << ProgramName() << ": error: " << s.reason()
              << "\nRun with --help for more information.\n";
    return kExitBadInput;
  }
  const std::vector<std::string> args = SplitEmptyValues(app, argc, argv);
  std::vector<const char*> arg_pointers;
  for (const std::string& arg : args) arg_pointers.push_back(arg.c_str());
  try {
    app.parse(static_cast<int>(arg_pointers.size()), arg_pointers.data());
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
      // The comparison plan parses its --config itself: the same limits on
      // the file first (config/config_io.h).
      if (!compare_shared.config_file.empty()) {
        if (Status s = CheckConfigFile(compare_shared.config_file); !s.ok()) {
          return BadInput(s);
        }
      }
      return CompareCommand(compare_shared, compare_flags, invocation);
    }
    if (*config) return ConfigCommand(config_shared, config_flags);
    if (*estimators) return EstimatorsCommand();
    if (*replay) return ReplayCommand(replay_shared, replay_flags, invocation);
    if (*report) return ReportCommand(report_flags);
    if (*studies) {
      if (*studies_show) studies_flags.action = "show";
      if (*studies_diff) studies_flags.action = "diff";
      if (*studies_import) studies_flags.action = "import";
      if (*studies_table) studies_flags.action = "table";
      return StudiesCommand(studies_flags);
    }
  } catch (const std::exception& e) {
    std::cerr << ProgramName() << ": failed: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitBadInput;
}

}  // namespace

namespace avoidlab {

std::string VersionText() {
  const nlohmann::json build = BuildAndHostInfo();
  return fmt::format(
      "avoidlab {} (git {}, {} build)\nestimators: {}",
      build["version"].get<std::string>(), build["git"].get<std::string>(),
      build["build_type"].get<std::string>(), RegisteredEstimatorList());
}

int RunCommandLine(int argc, char** argv, const CommandLineOptions& options) {
#ifdef AVOIDLAB_WITH_MPI
  // Under mpirun or srun: rank 0 runs the command, the others serve it
  // runs (docs/mpi.md); every rank registers the same estimators first.
  // Without a launcher this only returns rank 0.
  const MpiWorld world = StartMpi(argc, argv);
#endif
  if (argc > 0 && argv[0]) SetProgramName(argv[0]);
  Status registered = Status::Ok();
  for (const EstimatorRegistration& e : options.estimators) {
    if (registered = RegisterEstimator(e); !registered.ok()) break;
  }
  SetDataDirectoryFallback(options.data_directory);
#ifdef AVOIDLAB_WITH_MPI
  if (world.rank > 0) return ServeRuns();
#endif
  int status = kExitBadInput;
  if (!registered.ok()) {
    std::cerr << ProgramName() << ": error: " << registered.reason() << "\n";
  } else {
    status = RunCommands(argc, argv);
  }
#ifdef AVOIDLAB_WITH_MPI
  return FinishMpi(status);
#else
  return status;
#endif
}

}  // namespace avoidlab
