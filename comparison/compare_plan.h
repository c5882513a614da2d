#pragma once

// The comparison plan of `avoidlab compare --config FILE`: an ordinary
// config file (the base) whose [compare] section (config/compare_options.h)
// names the variants, each the base with its own overlays and --set style
// settings. Every variant runs the same run indices (common random numbers).
//
//   [compare]
//   baseline = "spherical_dgg"  # required: the name of one variant
//   mode = "closed_loop"        # closed_loop | open_loop
//   [compare.sequential]        # optional
//   enabled = false
//   batch = 250                 # runs added per batch, >= 1
//   max_runs = 2000             # run budget per variant, >= batch
//   width = 10.0                # stop when every interval is narrower
//                               # (percentage points), in (0, 100]
//   [[compare.variant]]
//   name = "spherical_dgg"      # required, unique, [A-Za-z0-9_.-]+
//   description = "..."         # optional
//   overlays = ["tuned.toml"]   # relative to FILE's directory, in order
//   set = { "guidance.law" = "dgg" }  # applied after the overlays

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/config/compare_options.h"
#include "avoidlab/config/config.h"

namespace avoidlab {

struct CompareVariant {
  std::string name;
  std::string description;
  std::vector<std::string> overlays;  // resolved paths, in order applied
  std::vector<std::string> sets;      // "key=value" as applied
  // base + overlays + sets (+ open loop belief), validated; its own
  // compare section is empty (a variant is not itself a comparison).
  Config config;
};

struct ComparePlan {
  // The file, [compare] included, then `customize_base` applied; its
  // sim.belief is left as written (the variants get the open loop belief).
  Config base;
  CompareMode mode = CompareMode::kClosedLoop;
  std::string baseline;
  int baseline_index = 0;  // into variants
  // In the order written, then (compare.perfect_information, closed loop)
  // the reference: the baseline with sim.belief = truth, never tuned.
  std::vector<CompareVariant> variants;
  int reference_index = -1;  // into variants; -1: no reference
  SequentialOptions sequential;
  std::string source;  // the config path
};

// True for a usable variant name: [A-Za-z0-9_.-]+, not "." or "..".
bool IsValidVariantName(std::string_view name);

// Reads FILE into `plan` (left unchanged on error) with the config loader
// (ApplyTomlFile), so [compare] obeys the same limits and messages as every
// key. `customize_base` (may be empty) is applied to the base config after
// the file and before the variants, so command line overrides reach every
// variant (--set compare.baseline=... included). Each variant's overlays
// are read like --overlay. Every problem is an error naming FILE and the
// key ("FILE: compare.variant[2].name: ..."; variant indices 0-based as
// written); nothing is run.
Status LoadComparePlan(const std::string& path,
                       const std::function<Status(Config&)>& customize_base,
                       ComparePlan& plan);

// The same from a config already read (`source` names it in messages; the
// variants' overlay paths are relative to its directory, the working
// directory when it has none).
Status MakeComparePlan(const Config& config, const std::string& source,
                       ComparePlan& plan);

}  // namespace avoidlab
