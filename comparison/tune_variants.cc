#include "avoidlab/comparison/tune_variants.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <memory>

#include "avoidlab/config/config_io.h"
#include "avoidlab/record/markdown_table.h"
#include "avoidlab/stats/mcnemar.h"
#include "avoidlab/stats/paired_statistics.h"
#include "avoidlab/study/progress_line.h"
#include "avoidlab/tuning/tuning_study.h"

namespace avoidlab {
namespace {

// A variant may choose what is searched, not how.
bool VariantMayChange(const std::string& key) {
  return key.rfind("tuning.parameters", 0) == 0 ||
         key.rfind("tuning.bounds", 0) == 0;
}

// The first tuning.* key the variant changed that it may not; empty if none.
std::string ChangedTuningKey(const Config& base, const Config& variant,
                             std::string& was, std::string& is) {
  std::map<std::string, std::string> before;
  for (const ConfigKey& k : ListConfigKeys(base)) {
    before[k.key] = k.default_value;
  }
  for (const ConfigKey& k : ListConfigKeys(variant)) {
    if (k.key.rfind("tuning.", 0) != 0 || VariantMayChange(k.key)) continue;
    if (before[k.key] != k.default_value) {
      was = before[k.key];
      is = k.default_value;
      return k.key;
    }
  }
  return "";
}

}  // namespace

Status PlanVariantTunings(const ComparePlan& plan,
                          std::vector<VariantTuning>& tunings) {
  const CompareOptions& options = plan.base.compare;
  tunings.clear();
  if (!options.tune_each) return Status::Ok();
  const long long seed = plan.base.monte_carlo.seed;
  if (options.tune_seed == seed) {
    return Status::Error(fmt::format(
        "compare.tune_seed = {} equals monte_carlo.seed: the searches would "
        "see the comparison's own runs; choose another compare.tune_seed",
        options.tune_seed));
  }
  for (std::size_t i = 0; i < plan.variants.size(); ++i) {
    // The reference (last) flies on the truth: nothing to tune.
    if (static_cast<int>(i) == plan.reference_index) continue;
    const CompareVariant& v = plan.variants[i];
    const std::string at =
        fmt::format("compare.tune_each: {} (\"{}\")",
                    ListElementName("compare.variant", i), v.name);
    std::string was, is;
    if (const std::string key = ChangedTuningKey(plan.base, v.config, was, is);
        !key.empty()) {
      return Status::Error(fmt::format(
          "{}: changes {} (from {} to {}); every variant is tuned with the "
          "same [tuning] settings, only tuning.parameters and tuning.bounds "
          "may differ",
          at, key, was, is));
    }
    Config c = v.config;
    c.compare = CompareOptions{};
    c.monte_carlo.seed = options.tune_seed;
    c.monte_carlo.runs = options.tune_runs;
    c.tuning.validation_seed = seed;
    c.tuning.validation_runs = plan.base.monte_carlo.runs;
    VariantTuning t;
    t.name = v.name;
    if (Status s = PlanTuning(c, t.plan); !s.ok()) {
      std::string why = s.reason();
      if (why.rfind("tuning.parameters", 0) == 0) {
        why +=
            "; give this variant tunable parameters (tuning.parameters in "
            "its set or overlays) or compare it without compare.tune_each";
      }
      return Status::Error(fmt::format("{}: {}", at, why));
    }
    tunings.push_back(std::move(t));
  }
  return Status::Ok();
}

Status TuneVariants(const std::filesystem::path& dir,
                    std::vector<VariantTuning>& tunings, ComparePlan& plan,
                    const TuneVariantsOptions& options, bool& interrupted) {
  interrupted = false;
  for (std::size_t i = 0; i < tunings.size(); ++i) {
    VariantTuning& t = tunings[i];
    TuneRequest request;
    request.plan = t.plan;
    request.out_dir = dir / t.name;
    request.memory = options.memory;
    request.resume = !options.memory &&
                     std::filesystem::exists(request.out_dir / "journal.jsonl");
    request.invocation = {{"by", "avoidlab compare (compare.tune_each)"},
                          {"variant", t.name}};
    const std::string label =
        fmt::format("tuning {} ({}/{})", t.name, i + 1, tunings.size());
    // A line per tenth of the budget, and the runs of the validation.
    TuneCallbacks& cb = request.callbacks;
    cb.on_evaluation = [&](const EvaluationRecord&, const SearchProgress& p) {
      const long long step = std::max<long long>(1, p.budget / 10);
      if (options.quiet || p.replayed ||
          (p.evaluation % step != 0 && p.evaluation != p.budget)) {
        return;
      }
      std::cerr << fmt::format(
          "compare: {}: evaluation {}/{}, best objective {:.4g}, ETA {:.1f} "
          "min\n",
          label, p.evaluation, p.budget, p.best->objective,
          p.eta_seconds / 60.0);
    };
    std::unique_ptr<ProgressLine> runs_line;
    std::string runs_label;
    cb.on_runs = [&](const std::string& what, long long done, long long total) {
      if (!runs_line || what != runs_label) {
        runs_label = what;
        runs_line = std::make_unique<ProgressLine>(
            fmt::format("{}: {}", label, what), options.quiet);
      }
      runs_line->Update(done, total);
    };
    cb.stop_requested = options.stop_requested;
    if (!options.quiet) {
      std::cerr << fmt::format(
          "compare: {}: {} evaluations of {} runs{}\n", label,
          t.plan.config.tuning.max_evaluations, t.plan.config.monte_carlo.runs,
          request.resume ? fmt::format(" (resuming the journal in {})",
                                       request.out_dir.string())
                         : std::string());
    }
    TuningStudy study(std::move(request));
    bool bad_input = false;
    if (Status s = study.Prepare(bad_input); !s.ok()) {
      return Status::Error(fmt::format("tuning {}: {}", t.name, s.reason()));
    }
    TuneOutcome outcome;
    if (Status s = study.Run(outcome); !s.ok()) {
      return Status::Error(fmt::format("tuning {}: {}", t.name, s.reason()));
    }
    if (outcome.interrupted) {
      interrupted = true;
      return Status::Ok();
    }
    t.dir = dir / t.name;
    t.summary = std::move(outcome.summary);
    t.tuned = std::move(outcome.tuned);
  }
  for (const VariantTuning& t : tunings) {
    const auto v =
        std::find_if(plan.variants.begin(), plan.variants.end(),
                     [&](const CompareVariant& c) { return c.name == t.name; });
    if (Status s = t.plan.space.Apply(t.tuned, v->config); !s.ok()) {
      return Status::Error(
          fmt::format("{}: the tuned point: {}", v->name, s.reason()));
    }
  }
  // The reference flies the tuned baseline's guidance on the truth.
  if (plan.reference_index >= 0) {
    Config& reference =
        plan.variants[static_cast<std::size_t>(plan.reference_index)].config;
    reference =
        plan.variants[static_cast<std::size_t>(plan.baseline_index)].config;
    reference.sim.belief = BeliefSource::kTruth;
  }
  return Status::Ok();
}

namespace {

// "51.3 [48.2, 54.4]" of band `band` in a tuning summary's validation side.
std::string BandCell(const nlohmann::json& side, int band) {
  const nlohmann::json& b =
      side.at("bands_all_obstacles").at(fmt::format("S-{}", band));
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", b.at("percent").get<double>(),
                     b.at("wilson95_lo").get<double>(),
                     b.at("wilson95_hi").get<double>());
}

std::string Short(double x) { return fmt::format("{:.4g}", x); }

// Every pair of tuned variants on S-1 (all obstacles), row minus column;
// the perfect-information reference (`reference`, -1: none) is no tuned
// variant.
std::string PairsMarkdown(const CompareOutcome& outcome, int reference) {
  struct Pair {
    std::size_t a, b;
    PairedCounts counts;
    double p;
  };
  std::vector<Pair> pairs;
  const std::vector<VariantOutcome>& v = outcome.variants;
  for (std::size_t a = 0; a < v.size(); ++a) {
    for (std::size_t b = a + 1; b < v.size(); ++b) {
      if (static_cast<int>(a) == reference ||
          static_cast<int>(b) == reference) {
        continue;
      }
      const PairedCounts c = CountPairs(BandIndicators(v[b].results, 1, -1),
                                        BandIndicators(v[a].results, 1, -1));
      pairs.push_back(
          {a, b, c, ExactMcNemarPValue(c.only_baseline, c.only_variant)});
    }
  }
  if (pairs.empty()) return "";
  std::vector<double> p;
  for (const Pair& x : pairs) p.push_back(x.p);
  const std::vector<double> holm = HolmAdjust(p);
  MarkdownTable table({"first", "second", "difference [95 % CI] (points)",
                       "only first / only second", "p", "p (Holm)"});
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Pair& x = pairs[i];
    const PairedDifference d = NewcombePairedDifference(x.counts);
    table.Row(
        {fmt::format("`{}`", v[x.a].name), fmt::format("`{}`", v[x.b].name),
         fmt::format("{:+.1f} [{:+.1f}, {:+.1f}]", 100.0 * d.difference,
                     100.0 * d.lo, 100.0 * d.hi),
         fmt::format("{} / {}", x.counts.only_variant, x.counts.only_baseline),
         fmt::format("{:.2g}", x.p), fmt::format("{:.2g}", holm[i])});
  }
  return fmt::format(
             "\nEvery pair of tuned variants on S-1 (all obstacles), on the "
             "same runs: the difference first minus second with Newcombe's "
             "interval, the runs in the band only for the first / only for "
             "the second, the exact McNemar p and Holm's adjustment over the "
             "{} pairs.\n\n",
             pairs.size()) +
         table.Text();
}

}  // namespace

std::string TunedVariantsMarkdown(const ComparePlan& plan,
                                  const CompareOutcome& outcome) {
  const std::vector<VariantTuningSummary>& t = outcome.tuning;
  if (t.empty()) return "";
  const CompareOptions& c = plan.base.compare;
  const TuningOptions& tuning = plan.base.tuning;
  std::string md = fmt::format(
      "## Tuning (compare.tune_each)\n\n"
      "Every variant was tuned first with the same search: {}, a budget of "
      "{} evaluations of {} training runs (seed {}), objective `{}`{}. The "
      "untuned and tuned columns below are that study's validation, on this "
      "comparison's own runs (seed {}, runs 0..{}), which no search saw; "
      "every other table of this report compares the **tuned** variants. "
      "McNemar: the exact paired test of S-1, untuned against tuned. Each "
      "study's report: `tuning/<variant>/report.md`.\n\n",
      tuning.algorithm, tuning.max_evaluations, c.tune_runs, c.tune_seed,
      tuning.objective,
      tuning.search_settings.empty()
          ? ""
          : fmt::format(", searching with {}",
                        fmt::join(tuning.search_settings, ", ")),
      plan.base.monte_carlo.seed, plan.base.monte_carlo.runs - 1);
  MarkdownTable variants(
      {"variant", "evaluations", "training objective untuned / tuned",
       "objective on these runs untuned / tuned", "S-1 untuned", "S-1 tuned",
       "McNemar p", "S-5 untuned", "S-5 tuned", "failed untuned / tuned"});
  MarkdownTable parameters({"variant", "key", "untuned", "tuned"});
  for (const VariantTuningSummary& v : t) {
    const nlohmann::json& s = v.summary;
    const nlohmann::json& objective = s.at("objective_values");
    const nlohmann::json& validation = s.at("validation");
    const nlohmann::json& before = validation.at("untuned");
    const nlohmann::json& after = validation.at("tuned");
    auto untuned_tuned = [&](const char* runs) {
      return Short(objective.at(runs).at("untuned").get<double>()) + " / " +
             Short(objective.at(runs).at("tuned").get<double>());
    };
    variants.Row(
        {fmt::format("`{}`", v.name),
         fmt::format("{}{}", s.at("evaluations").get<long long>(),
                     s.value("tuned_is_untuned", false)
                         ? " (none beat the untuned)"
                         : ""),
         untuned_tuned("training"), untuned_tuned("validation"),
         BandCell(before, 1), BandCell(after, 1),
         fmt::format(
             "{:.3g}",
             validation.at("mcnemar").at("S-1").at("p_value").get<double>()),
         BandCell(before, 5), BandCell(after, 5),
         fmt::format("{} / {}", before.at("failed").get<long long>(),
                     after.at("failed").get<long long>())});
    for (const nlohmann::json& p : s.at("parameters")) {
      parameters.Row({fmt::format("`{}`", v.name),
                      fmt::format("`{}`", p.at("key").get<std::string>()),
                      Short(p.at("untuned").get<double>()),
                      Short(p.at("tuned").get<double>())});
    }
  }
  return md + variants.Text() + PairsMarkdown(outcome, plan.reference_index) +
         "\nThe tuned parameters:\n\n" + parameters.Text() + "\n";
}

nlohmann::json TunedVariantsJson(const std::vector<VariantTuningSummary>& t) {
  nlohmann::json j = nlohmann::json::object();
  for (const VariantTuningSummary& v : t) {
    const nlohmann::json& s = v.summary;
    j[v.name] = {{"dir", v.dir},
                 {"evaluations", s.at("evaluations")},
                 {"tuned_is_untuned", s.value("tuned_is_untuned", false)},
                 {"parameters", s.at("parameters")},
                 {"objective_values", s.at("objective_values")},
                 {"validation", s.at("validation")},
                 {"training_episodes", s.at("training_episodes")}};
  }
  return j;
}

}  // namespace avoidlab
