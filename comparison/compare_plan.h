#pragma once

// The comparison config of `avoidlab compare --config FILE`: an ordinary
// config file (the base) plus a [compare] section naming the variants, each
// the base with its own overlays and --set style overrides. Every variant
// runs the same run indices (common random numbers).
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

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "config/config.h"

namespace avoidlab {

// closed_loop: each variant flies its own estimates. open_loop: every
// variant flies on the truth while its tracks run on the same bearings
// (sim.belief = truth_with_tracks, sim.on_track_failure = freeze_track), so
// the trajectories are identical.
enum class CompareMode { kClosedLoop = 0, kOpenLoop = 1 };
inline constexpr std::array<std::string_view, 2> kCompareModeNames = {
    "closed_loop", "open_loop"};

// Adds runs in batches until every interval of interest is narrow enough or
// the budget is spent.
struct SequentialOptions {
  bool enabled = false;
  long long batch = 250;      // runs added per batch, >= 1
  long long max_runs = 2000;  // run budget per variant, >= batch
  double width = 10.0;        // percentage points, in (0, 100]
};

struct CompareVariant {
  std::string name;
  std::string description;
  std::vector<std::string> overlays;  // resolved paths, in order applied
  std::vector<std::string> sets;      // "key=value" as applied
  Config config;  // base + overlays + sets (+ open loop belief), validated
};

struct ComparePlan {
  // The file without [compare], then `customize_base` applied; its
  // sim.belief is left as written (the variants get the open loop belief).
  Config base;
  CompareMode mode = CompareMode::kClosedLoop;
  std::string baseline;
  int baseline_index = 0;                // into variants
  std::vector<CompareVariant> variants;  // in the order written
  SequentialOptions sequential;
  std::string source;  // the config path
};

// True for a usable variant name: [A-Za-z0-9_.-]+, not "." or "..".
bool IsValidVariantName(std::string_view name);

// Reads FILE into `plan` (left unchanged on error). `customize_base` (may be
// empty) is applied to the base config after the file and before the
// variants, so command line overrides reach every variant. Every problem is
// an error naming the key ("compare.variant[2].name: ..."; variant indices
// 0-based as written); nothing is run.
Status LoadComparePlan(const std::string& path,
                       const std::function<Status(Config&)>& customize_base,
                       ComparePlan& plan);

}  // namespace avoidlab
