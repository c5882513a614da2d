#include "avoidlab/cli/shared_flags.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "avoidlab/cli/flag_parsing.h"
#include "avoidlab/config/config_io.h"

namespace avoidlab {

namespace {

// Finds one integer field by its key path.
class IntegerRangeFinder final : public FieldVisitor {
 public:
  explicit IntegerRangeFinder(std::string_view key) : key_(key) {}

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    path_ += std::string(name) + ".";
    fields(*this);
    path_.resize(path_.size() - name.size() - 1);
  }
  void Integer(const IntegerField& field, long long&) override {
    if (path_ + std::string(field.name) == key_) range_ = {field.lo, field.hi};
  }
  void Real(const RealField&, double&) override {}
  void Boolean(const BooleanField&, bool&) override {}
  void Choice(const ChoiceField&, int&) override {}
  void Text(const TextField&, std::string&) override {}
  void TextList(const TextListField&, std::vector<std::string>&) override {}
  void IntegerList(const IntegerListField&, std::vector<long long>&) override {}
  void RealList(const RealListField&, std::vector<double>&) override {}
  void BoundsTable(const BoundsTableField&, BoundsOverrides&) override {}
  void SettingsTable(const SettingsTableField&, Settings&) override {}
  // The fields of a list's elements as "name[].field".
  void TableList(const TableListField& field, TableListAccess& list) override {
    const std::size_t size = path_.size();
    path_ += std::string(field.name) + "[].";
    list.DescribeDefault(*this);
    path_.resize(size);
  }

  const std::optional<IntegerRange>& range() const { return range_; }

 private:
  std::string key_;
  std::string path_;
  std::optional<IntegerRange> range_;
};

// A refused flag value: CLI11 stops parsing and main prints the message.
[[noreturn]] void Refuse(const Status& s) {
  throw CLI::ValidationError(s.reason());
}

// A repeatable option (one value each time), every value non-empty.
void AddTextListOption(CLI::App* sub, const std::string& name,
                       std::vector<std::string>& target,
                       const std::string& expected,
                       const std::string& description) {
  sub->add_option_function<std::vector<std::string>>(
         name,
         [&target, name, expected](const std::vector<std::string>& texts) {
           for (const std::string& text : texts) {
             if (Status s = RequireNonEmptyFlag(name, text, expected);
                 !s.ok()) {
               Refuse(s);
             }
           }
           target = texts;
         },
         description)
      ->allow_extra_args(false);
}

std::string EstimatorChoices() {
  for (const ConfigKey& k : ListConfigKeys(Config{})) {
    if (k.key == "estimator.obstacles") return k.allowed;
  }
  return "an estimator name";
}

}  // namespace

IntegerRange IntegerKeyRange(std::string_view key) {
  Config defaults;
  IntegerRangeFinder finder(key);
  defaults.DescribeFields(finder);
  if (!finder.range()) {
    throw std::logic_error(fmt::format("no integer config key '{}'", key));
  }
  return *finder.range();
}

CLI::Option* AddIntegerOption(CLI::App* sub, const std::string& name,
                              long long& target, long long lo, long long hi,
                              std::string_view key,
                              const std::string& description) {
  return sub
      ->add_option_function<std::string>(
          name,
          [&target, name, lo, hi,
           key = std::string(key)](const std::string& text) {
            if (Status s = ParseIntegerFlag(name, text, lo, hi, key, target);
                !s.ok()) {
              Refuse(s);
            }
          },
          description)
      ->type_name("INT");
}

CLI::Option* AddTextOption(CLI::App* sub, const std::string& name,
                           std::string& target, const std::string& expected,
                           const std::string& description) {
  return sub->add_option_function<std::string>(
      name,
      [&target, name, expected](const std::string& text) {
        if (Status s = RequireNonEmptyFlag(name, text, expected); !s.ok()) {
          Refuse(s);
        }
        target = text;
      },
      description);
}

namespace {

std::string& ProgramNameStorage() {
  static std::string name = "avoidlab";
  return name;
}

}  // namespace

void SetProgramName(std::string_view argv0) {
  const std::size_t slash = argv0.rfind('/');
  const std::string_view base =
      slash == std::string_view::npos ? argv0 : argv0.substr(slash + 1);
  if (!base.empty()) ProgramNameStorage() = std::string(base);
}

const std::string& ProgramName() { return ProgramNameStorage(); }

const char* CommandLabel(std::string_view command) {
  // Never freed: a stop handler may print a label at any time.
  static std::mutex mutex;
  static auto* labels = new std::map<std::string, std::unique_ptr<std::string>>;
  std::lock_guard<std::mutex> lock(mutex);
  const std::string label = ProgramName() + " " + std::string(command);
  auto& slot = (*labels)[label];
  if (!slot) slot = std::make_unique<std::string>(label);
  return slot->c_str();
}

std::string FlagErrorMessage(const CLI::App*, const CLI::Error& e) {
  std::string message = fmt::format("{}: error: {}\n", ProgramName(), e.what());
  // A refused value says what is expected; CLI11's own errors get a hint.
  if (e.get_name() != "ValidationError") {
    message += "Run with --help for more information.\n";
  }
  return message;
}

void AddSharedFlags(CLI::App* sub, SharedFlags& flags) {
  flags.app = sub;
  AddTextOption(sub, "--config", flags.config_file, "a TOML config file",
                "TOML config file (default: the built-in paper setup)");
  AddTextListOption(sub, "--overlay", flags.overlays, "a TOML config file",
                    "TOML overlay applied after --config (repeatable, in "
                    "order)");
  AddTextListOption(sub, "--set", flags.sets, "key.path=value",
                    "Override one key: --set key.path=value (repeatable)");
  AddTextOption(sub, "--estimator", flags.estimator,
                "one of " + EstimatorChoices(),
                "Estimator of every track: " + EstimatorChoices() +
                    " (estimator.obstacles and estimator.destination)");
  const IntegerRange runs = IntegerKeyRange("monte_carlo.runs");
  AddIntegerOption(sub, "--runs", flags.runs, runs.lo, runs.hi,
                   "monte_carlo.runs", "Monte Carlo runs (monte_carlo.runs)");
  const IntegerRange seed = IntegerKeyRange("monte_carlo.seed");
  AddIntegerOption(sub, "--seed", flags.seed, seed.lo, seed.hi,
                   "monte_carlo.seed",
                   "Seed of all random streams (monte_carlo.seed)");
  const IntegerRange threads = IntegerKeyRange("monte_carlo.threads");
  sub->add_option_function<std::string>(
         "--threads",
         [&flags, threads](const std::string& text) {
           long long n = 0;
           if (Status s =
                   ParseIntegerFlag("--threads", text, threads.lo, threads.hi,
                                    "monte_carlo.threads", n);
               !s.ok()) {
             Refuse(s);
           }
           flags.threads = static_cast<int>(n);  // within the field's int range
         },
         "Worker threads (per MPI rank under mpirun), 0 = all cores (under "
         "MPI: the node's cores / its ranks) (monte_carlo.threads)")
      ->type_name("INT");
  AddTextOption(sub, "--out", flags.out, "a directory",
                "Output directory (default: results/<command>)");
  sub->add_flag("--quiet", flags.quiet, "No progress line on stderr");
}

int BadInput(const Status& s) {
  std::cerr << ProgramName() << ": error: " << s.reason() << "\n";
  return kExitBadInput;
}

int Failure(const Status& s) {
  std::cerr << ProgramName() << ": failed: " << s.reason() << "\n";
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
  return ResolveConfig(flags, Config{}, config);
}

Status ResolveConfig(const SharedFlags& flags, const Config& start,
                     Config& config) {
  config = start;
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
