#include "avoidlab/tuning/tuning_scenario.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <map>
#include <set>

#include "avoidlab/config/config_io.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

// What a scenario overlay may not change, and why.
struct KeptSection {
  const char* prefix;
  const char* why;
};
constexpr KeptSection kKept[] = {
    {"monte_carlo.",
     "every scenario flies the study's training and validation runs"},
    {"estimator.",
     "it is the estimator under test, the same filter in every scenario"},
    {"tuning.", "the study's settings are given once, in the config"},
    {"compare.", "a tuning scenario is not a comparison"},
};

// The first kept key whose value differs between `base` and `scenario`.
Status CheckKeeps(const Config& base, const Config& scenario,
                  const std::string& at) {
  std::map<std::string, std::string> before;
  for (const ConfigKey& k : ListConfigKeys(base)) {
    before[k.key] = k.default_value;
  }
  for (const ConfigKey& k : ListConfigKeys(scenario)) {
    for (const KeptSection& kept : kKept) {
      if (k.key.rfind(kept.prefix, 0) != 0) continue;
      const auto found = before.find(k.key);
      const std::string was = found == before.end() ? "unset" : found->second;
      if (was != k.default_value) {
        return Status::Error(fmt::format(
            "{}: changes {} (from {} to {}); a scenario changes the world, "
            "not this: {}",
            at, k.key, was, k.default_value, kept.why));
      }
    }
  }
  return Status::Ok();
}

std::string WithoutSourcePrefix(std::string why, const std::string& setting) {
  // "--set key=value:1: why" -> "why".
  const std::string prefix = "--set " + setting;
  if (const std::size_t colon = why.find(": ", prefix.size());
      why.rfind(prefix, 0) == 0 && colon != std::string::npos) {
    why = why.substr(colon + 2);
  }
  return why;
}

std::vector<std::string> Keys(const ParameterSpace& space) {
  std::vector<std::string> keys;
  for (const Parameter& p : space.parameters()) keys.push_back(p.key);
  return keys;
}

// One overlay of tuning.scenarios or tuning.transfer resolved on `config`.
Status PlanOne(const Config& config, const ParameterSpace& space,
               const Objective& objective, const std::string& at,
               const std::string& overlay, TuningScenario& out) {
  if (overlay.empty()) return Status::Error(at + ": empty path");
  out.overlay = overlay;
  out.name = fs::path(overlay).stem().string();
  if (out.name.empty() || out.name == "." || out.name == "..") {
    return Status::Error(fmt::format(
        "{}: \"{}\" has no file name to name the scenario by", at, overlay));
  }
  out.config = config;
  if (Status s = ApplyTomlFile(overlay, out.config); !s.ok()) {
    return Status::Error(fmt::format("{}: {}", at, s.reason()));
  }
  if (Status s = CheckKeeps(config, out.config, at); !s.ok()) return s;
  if (Status s = out.config.Validate(); !s.ok()) {
    return Status::Error(fmt::format("{}: {}", at, s.reason()));
  }
  ParameterSpace own;
  if (Status s = ParameterSpace::Build(out.config, own); !s.ok()) {
    return Status::Error(fmt::format("{}: {}", at, s.reason()));
  }
  if (Keys(own) != Keys(space)) {
    return Status::Error(fmt::format(
        "{}: the searched parameters differ from the config's ({} against "
        "{}); every scenario must search the same parameters",
        at, fmt::join(Keys(own), ", "), fmt::join(Keys(space), ", ")));
  }
  if (Status s = Objective::Parse(config.tuning.objective,
                                  out.config.scenario.obstacles,
                                  "tuning.objective", out.objective);
      !s.ok()) {
    return Status::Error(fmt::format("{}: {}", at, s.reason()));
  }
  if (out.objective.ToString() != objective.ToString()) {
    return Status::Error(fmt::format(
        "{}: the objective reads \"{}\" here and \"{}\" in the config", at,
        out.objective.ToString(), objective.ToString()));
  }
  out.search_config = out.config;
  return ApplySearchSettings(config.tuning, space, out.search_config);
}

}  // namespace

Status ApplySearchSettings(const TuningOptions& t, const ParameterSpace& space,
                           Config& config) {
  for (const std::string& setting : t.search_settings) {
    const std::string key = setting.substr(0, setting.find('='));
    for (const Parameter& p : space.parameters()) {
      if (p.key == key) {
        return Status::Error(fmt::format(
            "tuning.search_settings: \"{}\" sets {}, which is searched",
            setting, key));
      }
    }
    if (key.rfind("monte_carlo.", 0) == 0 || key.rfind("tuning.", 0) == 0) {
      return Status::Error(fmt::format(
          "tuning.search_settings: \"{}\": monte_carlo.* and tuning.* cannot "
          "differ between the search and the validation",
          setting));
    }
    if (Status s = ApplySetting(setting, config); !s.ok()) {
      return Status::Error(
          fmt::format("tuning.search_settings: \"{}\": {}", setting,
                      WithoutSourcePrefix(s.reason(), setting)));
    }
  }
  if (Status s = config.Validate(); !s.ok()) {
    return Status::Error("tuning.search_settings: " + s.reason());
  }
  return Status::Ok();
}

Status PlanScenarios(const Config& config, const Config& search_config,
                     const ParameterSpace& space, const Objective& objective,
                     std::vector<TuningScenario>& scenarios) {
  const TuningOptions& t = config.tuning;
  scenarios.clear();
  if (!t.scenario_weights.empty() &&
      t.scenario_weights.size() != t.scenarios.size()) {
    return Status::Error(fmt::format(
        "tuning.scenario_weights: {} weight(s) for {} tuning.scenarios; give "
        "one per scenario, in order, or none (all 1)",
        t.scenario_weights.size(), t.scenarios.size()));
  }
  if (t.scenarios.empty()) {
    TuningScenario alone;
    // Beside transfer scenarios it needs a name for its directory.
    if (!t.transfer.empty()) alone.name = "config";
    alone.config = config;
    alone.search_config = search_config;
    alone.objective = objective;
    scenarios.push_back(std::move(alone));
  }
  std::map<std::string, std::string> names;  // name -> key
  if (!scenarios.empty() && !scenarios[0].name.empty()) {
    names[scenarios[0].name] = "the config's own scenario";
  }
  std::map<std::string, std::string> paths;  // normal path -> key
  auto add = [&](const std::string& list, std::size_t i,
                 const std::string& overlay, bool transfer) -> Status {
    const std::string at = fmt::format("{}[{}]", list, i);
    TuningScenario s;
    if (Status st = PlanOne(config, space, objective, at, overlay, s);
        !st.ok()) {
      return st;
    }
    std::error_code ec;
    std::string path = fs::weakly_canonical(overlay, ec).string();
    if (ec) path = fs::path(overlay).lexically_normal().string();
    if (const auto seen = paths.find(path); seen != paths.end()) {
      return Status::Error(fmt::format(
          "{}: \"{}\" is {} already{}", at, overlay, seen->second,
          transfer && seen->second.rfind("tuning.scenarios", 0) == 0
              ? "; a transfer scenario is held out from the search, so it "
                "cannot also be a training scenario"
              : ""));
    }
    if (const auto seen = names.find(s.name); seen != names.end()) {
      return Status::Error(fmt::format(
          "{}: the scenario name \"{}\" (the file's stem, which names its "
          "validation directory) is taken by {}; rename one file",
          at, s.name, seen->second));
    }
    paths[path] = at;
    names[s.name] = at;
    s.transfer = transfer;
    if (!transfer && !t.scenario_weights.empty()) {
      s.weight = t.scenario_weights[i];
    }
    scenarios.push_back(std::move(s));
    return Status::Ok();
  };
  for (std::size_t i = 0; i < t.scenarios.size(); ++i) {
    if (Status s = add("tuning.scenarios", i, t.scenarios[i], false); !s.ok()) {
      return s;
    }
  }
  for (std::size_t i = 0; i < t.transfer.size(); ++i) {
    if (Status s = add("tuning.transfer", i, t.transfer[i], true); !s.ok()) {
      return s;
    }
  }
  return Status::Ok();
}

}  // namespace avoidlab
