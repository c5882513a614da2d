#include "avoidlab/config/compare_options.h"

#include <fmt/format.h>

namespace avoidlab {

// A batch and the budget are run counts of every variant, so they have the
// range of monte_carlo.runs.
constexpr long long kMaxCompareRuns = 100000000;

void SequentialOptions::DescribeFields(FieldVisitor& v) {
  v.Boolean({"enabled",
             "Add runs in batches until every interval of interest is "
             "narrower than width, or max_runs are spent (instead of "
             "monte_carlo.runs at once)."},
            enabled);
  v.Integer({"batch", 1, kMaxCompareRuns,
             "Runs added to every variant per batch; run indices continue "
             "from batch to batch."},
            batch);
  v.Integer({"max_runs", 1, kMaxCompareRuns,
             "Run budget per variant; at least batch."},
            max_runs);
  v.Real({"width", OpenClosed(0.0, 100.0), "%",
          "Stop when every interval of interest (the Wilson intervals of "
          "S-1..S-5, the paired differences against the baseline) is "
          "narrower than this, in percentage points."},
         width);
}

void CompareVariantOptions::DescribeFields(FieldVisitor& v) {
  v.Text({"name",
          "The variant's name, unique, of letters, digits and _ . - (it "
          "names the directory variants/NAME); required."},
         name);
  v.Text({"description", "What the variant is, for the report."}, description);
  v.TextList({"overlays",
              "TOML overlay files applied to the base in order, relative to "
              "the comparison config's directory."},
             overlays);
  v.SettingsTable({"set",
                   "Settings applied after the overlays, in the order "
                   "written, with the meaning of --set: { \"guidance.law\" = "
                   "\"ngg\" }."},
                  set);
}

void CompareOptions::DescribeFields(FieldVisitor& v) {
  v.Text({"baseline",
          "The name of the variant every other one is tested against; "
          "required."},
         baseline);
  EnumMember(v, "mode", kCompareModeNames,
             "closed_loop: each variant flies on its own estimates; "
             "open_loop: every variant flies on the truth (sim.belief = "
             "truth_with_tracks) while its tracks run on the same bearings.",
             mode);
  v.Boolean({"perfect_information",
             "closed_loop: also fly the reference variant "
             "perfect_information, the baseline's config with sim.belief = "
             "truth (guidance on the true positions and velocities, no "
             "estimator) on the same runs, never tuned; every band table "
             "shows each variant's gap to it with the paired test "
             "(docs/compare.md, The gap to perfect information). Ignored in "
             "open_loop, where every variant already flies on the truth."},
            perfect_information);
  v.Boolean({"tune_each",
             "Tune, then compare (docs/compare.md, Tuned comparisons): "
             "every variant is first tuned with the [tuning] section (the "
             "same algorithm, budget and objective) on tune_runs training "
             "runs of seed tune_seed, then the tuned variants are compared "
             "on the comparison's own runs, which no search saw."},
            tune_each);
  v.Integer({"tune_seed", 0, 4294967295LL,
             "tune_each: the seed of the training runs; it must differ from "
             "monte_carlo.seed."},
            tune_seed);
  v.Integer({"tune_runs", 1, kMaxCompareRuns,
             "tune_each: training runs per candidate of every variant's "
             "search."},
            tune_runs);
  v.Section("sequential",
            "Optional sequential stopping: batches of runs until the "
            "intervals are narrow enough.",
            [this](FieldVisitor& s) { sequential.DescribeFields(s); });
  TableListMember(v,
                  {"variant",
                   "The variants, each the base config with its overlays "
                   "and settings; on the same runs (common random numbers)."},
                  variants);
}

Status CompareOptions::Validate() const {
  if (sequential.max_runs < sequential.batch) {
    return Status::Error(
        fmt::format("compare.sequential.max_runs: must be >= "
                    "compare.sequential.batch ({}), got {}",
                    sequential.batch, sequential.max_runs));
  }
  return Status::Ok();
}

}  // namespace avoidlab
