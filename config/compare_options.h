#pragma once

// The [compare] section of a config: the variants `avoidlab compare` runs on
// common random numbers, its baseline, mode and sequential stopping rule.
// Plain data, part of every Config so that one file feeds `compare` and the
// other commands alike (they ignore it); resolving the variants into
// configs, and the checks between the section and the rest of the config,
// live in comparison/compare_plan.h.
//
//   [compare]
//   baseline = "spherical_dgg"
//   mode = "closed_loop"
//   tune_each = false  # tune every variant first (comparison/tune_variants.h)
//   [compare.sequential]
//   enabled = true
//   [[compare.variant]]
//   name = "spherical_dgg"
//   overlays = ["tuned.toml"]
//   set = { "guidance.law" = "dgg" }

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/status.h"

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

  void DescribeFields(FieldVisitor& v);
  bool operator==(const SequentialOptions&) const = default;
};

// One [[compare.variant]]: the base config with its overlays, then its
// settings.
struct CompareVariantOptions {
  std::string name;  // required, unique, [A-Za-z0-9_.-]+
  std::string description;
  // Overlay files as written, relative to the comparison config's directory.
  std::vector<std::string> overlays;
  Settings set;  // applied after the overlays, in the order written

  void DescribeFields(FieldVisitor& v);
  bool operator==(const CompareVariantOptions&) const = default;
};

// The name of the perfect-information reference variant.
inline constexpr std::string_view kPerfectInformationVariant =
    "perfect_information";

struct CompareOptions {
  std::string baseline;  // the name of one variant (required by compare)
  CompareMode mode = CompareMode::kClosedLoop;
  // Closed loop: fly the reference variant kPerfectInformationVariant (the
  // baseline on sim.belief = truth) beside the others.
  bool perfect_information = true;
  // Tune, then compare: each variant tuned with [tuning] on (tune_seed,
  // 0..tune_runs-1) before the comparison's runs.
  bool tune_each = false;
  long long tune_seed = 2026;
  long long tune_runs = 200;
  SequentialOptions sequential;
  std::vector<CompareVariantOptions> variants;  // [[compare.variant]]

  void DescribeFields(FieldVisitor& v);
  // The constraints between fields (compare.sequential.max_runs >= batch);
  // the ranges are checked by the declarations.
  Status Validate() const;
  bool operator==(const CompareOptions&) const = default;
};

}  // namespace avoidlab
