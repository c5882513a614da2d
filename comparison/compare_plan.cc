#include "avoidlab/comparison/compare_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <utility>

#include "avoidlab/config/config_io.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

std::string Quoted(std::string_view s) { return fmt::format("\"{}\"", s); }

Status Error(std::string_view key, std::string_view message) {
  return Status::Error(fmt::format("{}: {}", key, message));
}

// ApplySetting names its source "--set key=value" and the key again; both
// are already in the plan's key path.
std::string SettingMessage(const std::string& reason,
                           const std::string& assignment,
                           const std::string& key) {
  std::string_view rest = reason;
  const std::string source = "--set " + assignment;
  if (!rest.starts_with(source)) return reason;
  rest.remove_prefix(source.size());
  if (!rest.starts_with(": ")) return reason;
  rest.remove_prefix(2);
  if (rest.starts_with(key + ": ")) rest.remove_prefix(key.size() + 2);
  return std::string(rest);
}

// A variant is not itself a comparison: what it applies must leave its
// (cleared) compare section alone.
Status KeepsCompareEmpty(const Config& config, std::string_view at) {
  if (config.compare == CompareOptions{}) return Status::Ok();
  return Error(at,
               "changes the compare section; a variant is not itself a "
               "comparison (give [compare] in the comparison config only)");
}

// The overlay files of one variant, in order, read like --overlay (a
// regular file of at most 4 MiB, the TOML limits, the loader's messages).
Status ApplyOverlays(const CompareVariantOptions& options,
                     const std::string& key, const fs::path& dir,
                     CompareVariant& variant) {
  for (std::size_t j = 0; j < options.overlays.size(); ++j) {
    const std::string at = fmt::format("{}.overlays[{}]", key, j);
    if (options.overlays[j].empty()) return Error(at, "empty path");
    fs::path path(options.overlays[j]);
    if (path.is_relative()) path = dir / path;
    const std::string resolved = path.lexically_normal().string();
    if (Status s = ApplyTomlFile(resolved, variant.config); !s.ok()) {
      return Error(at, s.reason());
    }
    if (Status s = KeepsCompareEmpty(variant.config, at); !s.ok()) return s;
    variant.overlays.push_back(resolved);
  }
  return Status::Ok();
}

// The settings of one variant, in the order written, as --set.
Status ApplySets(const CompareVariantOptions& options, const std::string& key,
                 CompareVariant& variant) {
  for (const Setting& setting : options.set) {
    const std::string at = key + ".set." + setting.key;
    const std::string assignment = setting.key + "=" + setting.value;
    if (Status s = ApplySetting(assignment, variant.config); !s.ok()) {
      return Error(at, SettingMessage(s.reason(), assignment, setting.key));
    }
    if (Status s = KeepsCompareEmpty(variant.config, at); !s.ok()) return s;
    variant.sets.push_back(assignment);
  }
  return Status::Ok();
}

// Every variant runs the same runs of the same world: the noise streams of
// (object, step) must describe the same encounters, or the paired tests
// would pair nothing. Variants change the filter, the track and guidance,
// and the sensing imperfections that draw from streams of their own (the
// camera's detections, false alarms, pixels and latency, the navigation
// error; the association is the tracker's own): those
// leave the encounters and every bearing they do not touch as they were,
// so a variant can be paired against the ideal camera.
Status CheckSameRunsAndWorld(const Config& base, const Config& config,
                             const std::string& key) {
  auto changed = [&](std::string_view field, const std::string& from,
                     const std::string& to) {
    return Error(key, fmt::format("changes {} (from {} to {}); all variants "
                                  "run the same runs of the same world "
                                  "(common random numbers), so set it "
                                  "outside [compare] instead",
                                  field, from, to));
  };
  if (config.monte_carlo.runs != base.monte_carlo.runs) {
    return changed("monte_carlo.runs", std::to_string(base.monte_carlo.runs),
                   std::to_string(config.monte_carlo.runs));
  }
  if (config.monte_carlo.seed != base.monte_carlo.seed) {
    return changed("monte_carlo.seed", std::to_string(base.monte_carlo.seed),
                   std::to_string(config.monte_carlo.seed));
  }
  const nlohmann::json from = ConfigToJson(base);
  const nlohmann::json to = ConfigToJson(config);
  const std::set<std::string_view> sensing(
      CameraOptions::kImperfectionKeys.begin(),
      CameraOptions::kImperfectionKeys.end());
  for (const char* section : {"scenario", "camera", "process_noise", "uav"}) {
    for (const auto& [field, value] : from[section].items()) {
      if (std::string_view(section) == "camera" && sensing.contains(field)) {
        continue;
      }
      if (to[section][field] != value) {
        return changed(fmt::format("{}.{}", section, field), value.dump(),
                       to[section][field].dump());
      }
    }
  }
  for (const char* field : {"dt", "time_limit", "arrival_radius"}) {
    if (to["sim"][field] != from["sim"][field]) {
      return changed(fmt::format("sim.{}", field), from["sim"][field].dump(),
                     to["sim"][field].dump());
    }
  }
  if (config.sim.belief != base.sim.belief) {
    auto belief = [](BeliefSource b) {
      return Quoted(kBeliefSourceNames[static_cast<std::size_t>(b)]);
    };
    return Error(
        key, fmt::format("changes sim.belief (from {} to {}); every "
                         "variant flies the same belief, chosen by "
                         "compare.mode",
                         belief(base.sim.belief), belief(config.sim.belief)));
  }
  return Status::Ok();
}

// [[compare.variant]] number `index` resolved on top of `base`; `names`
// holds the names taken so far.
Status ResolveVariant(const CompareVariantOptions& options, std::size_t index,
                      const Config& base, CompareMode mode, const fs::path& dir,
                      std::set<std::string>& names, CompareVariant& out) {
  const std::string key = "compare." + ListElementName("variant", index);
  if (options.name.empty()) {
    return Error(key + ".name", "required: the variant's name");
  }
  if (!IsValidVariantName(options.name)) {
    return Error(key + ".name",
                 fmt::format("{} is not a valid name: use letters, digits and "
                             "_ . - (it names a directory), not . or ..",
                             Quoted(options.name)));
  }
  if (names.contains(options.name)) {
    return Error(key + ".name", fmt::format("duplicate variant name {}",
                                            Quoted(options.name)));
  }
  CompareVariant variant;
  variant.name = options.name;
  variant.description = options.description;
  variant.config = base;
  variant.config.compare = CompareOptions{};
  if (Status s = ApplyOverlays(options, key, dir, variant); !s.ok()) return s;
  if (Status s = ApplySets(options, key, variant); !s.ok()) return s;
  Config& config = variant.config;
  if (Status s = CheckSameRunsAndWorld(base, config, key); !s.ok()) return s;
  if (mode == CompareMode::kOpenLoop) {
    // Identical trajectories: a failing track freezes (and counts as
    // diverged) instead of ending the flight.
    config.sim.belief = BeliefSource::kTruthWithTracks;
    config.sim.on_track_failure = TrackFailurePolicy::kFreezeTrack;
  }
  if (Status s = config.Validate(); !s.ok()) {
    return Error(
        key, fmt::format("variant {}: {}", Quoted(variant.name), s.reason()));
  }
  names.insert(variant.name);
  out = std::move(variant);
  return Status::Ok();
}

// The mode decides the belief of every variant; the base must not say
// otherwise.
Status CheckBaseBelief(CompareMode mode, BeliefSource belief) {
  const std::string name =
      Quoted(kBeliefSourceNames[static_cast<std::size_t>(belief)]);
  if (mode == CompareMode::kClosedLoop && belief != BeliefSource::kEstimated) {
    return Error(
        "compare.mode",
        fmt::format("closed_loop flies every variant on its own estimates, "
                    "but the base config has sim.belief = {}; use mode = "
                    "\"open_loop\" or leave sim.belief at \"estimated\"",
                    name));
  }
  if (mode == CompareMode::kOpenLoop && belief == BeliefSource::kTruth) {
    return Error("compare.mode",
                 fmt::format("open_loop runs every variant with sim.belief = "
                             "\"truth_with_tracks\", but the base config has "
                             "sim.belief = {} (no tracks)",
                             name));
  }
  return Status::Ok();
}

// compare.perfect_information in closed loop: the baseline flown on the
// truth, last in the plan.
Status AddPerfectInformation(const CompareOptions& options,
                             const std::set<std::string>& names,
                             ComparePlan& plan) {
  if (!options.perfect_information || plan.mode != CompareMode::kClosedLoop) {
    return Status::Ok();
  }
  const std::string name(kPerfectInformationVariant);
  if (names.contains(name)) {
    return Error("compare.perfect_information",
                 fmt::format("the reference variant is named {} and a "
                             "[[compare.variant]] already has that name; "
                             "rename that variant, or set "
                             "compare.perfect_information = false",
                             Quoted(name)));
  }
  const CompareVariant& baseline =
      plan.variants[static_cast<std::size_t>(plan.baseline_index)];
  CompareVariant reference;
  reference.name = name;
  reference.description = fmt::format(
      "the reference: `{}` flown on the true positions and velocities "
      "(no estimator)",
      baseline.name);
  reference.overlays = baseline.overlays;
  reference.sets = baseline.sets;
  reference.sets.push_back("sim.belief=truth");
  reference.config = baseline.config;
  reference.config.sim.belief = BeliefSource::kTruth;
  if (Status s = reference.config.Validate(); !s.ok()) {
    return Error("compare.perfect_information",
                 fmt::format("the reference variant: {}", s.reason()));
  }
  plan.reference_index = static_cast<int>(plan.variants.size());
  plan.variants.push_back(std::move(reference));
  return Status::Ok();
}

// The variants of the loaded base's compare section, and the checks
// between the section and the base.
Status ResolvePlan(ComparePlan& plan) {
  const CompareOptions& options = plan.base.compare;
  if (options == CompareOptions{}) {
    return Error("compare",
                 "the [compare] section is missing or empty; a comparison "
                 "config is a config plus [compare] with a baseline and its "
                 "[[compare.variant]] tables");
  }
  if (Status s = options.Validate(); !s.ok()) return s;
  plan.mode = options.mode;
  plan.baseline = options.baseline;
  plan.sequential = options.sequential;
  if (Status s = CheckBaseBelief(plan.mode, plan.base.sim.belief); !s.ok()) {
    return s;
  }
  if (options.baseline.empty()) {
    return Error("compare.baseline", "required: the name of one variant");
  }
  if (options.variants.empty()) {
    return Error("compare.variant",
                 "none given; a comparison needs [[compare.variant]] tables");
  }
  const fs::path dir = fs::path(plan.source).parent_path();
  std::set<std::string> names;
  for (std::size_t i = 0; i < options.variants.size(); ++i) {
    CompareVariant variant;
    if (Status s = ResolveVariant(options.variants[i], i, plan.base, plan.mode,
                                  dir, names, variant);
        !s.ok()) {
      return s;
    }
    plan.variants.push_back(std::move(variant));
  }
  const auto found = std::find_if(
      plan.variants.begin(), plan.variants.end(),
      [&](const CompareVariant& v) { return v.name == plan.baseline; });
  if (found == plan.variants.end()) {
    std::string list;
    for (const CompareVariant& v : plan.variants) {
      list += (list.empty() ? "" : ", ") + v.name;
    }
    return Error("compare.baseline",
                 fmt::format("no variant named {} (variants: {})",
                             Quoted(plan.baseline), list));
  }
  plan.baseline_index = static_cast<int>(found - plan.variants.begin());
  return AddPerfectInformation(options, names, plan);
}

}  // namespace

bool IsValidVariantName(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
           c == '.' || c == '-';
  });
}

Status MakeComparePlan(const Config& config, const std::string& source,
                       ComparePlan& plan) {
  ComparePlan result;
  result.source = source;
  result.base = config;
  if (Status s = result.base.Validate(); !s.ok()) {
    return Status::Error(
        fmt::format("{}: the base config: {}", source, s.reason()));
  }
  if (Status s = ResolvePlan(result); !s.ok()) {
    return Status::Error(fmt::format("{}: {}", source, s.reason()));
  }
  plan = std::move(result);
  return Status::Ok();
}

Status LoadComparePlan(const std::string& path,
                       const std::function<Status(Config&)>& customize_base,
                       ComparePlan& plan) {
  Config base;
  if (Status s = ApplyTomlFile(path, base); !s.ok()) return s;
  if (customize_base) {
    if (Status s = customize_base(base); !s.ok()) return s;
  }
  return MakeComparePlan(base, path, plan);
}

}  // namespace avoidlab
