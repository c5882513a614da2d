#include "avoidlab/config/tuning_options.h"

namespace avoidlab {

void TuningOptions::DescribeFields(FieldVisitor& v) {
  v.Text({"algorithm",
          "Search algorithm: TPE (avoidlab's tree-structured Parzen "
          "estimator, docs/tuning.md) or an NLopt algorithm by name: "
          "LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD, LN_COBYLA, GN_DIRECT_L, "
          "GN_CRS2_LM, GN_ISRES, G_MLSL_LDS, GN_MLSL_LDS, ... "
          "(derivative-free only; `avoidlab tune --list` shows the space)."},
         algorithm);
  v.Text({"local_algorithm",
          "Local optimiser of a multi-level algorithm (G_MLSL, GN_MLSL and "
          "their _LDS forms), e.g. LN_BOBYQA; empty for the others."},
         local_algorithm);
  v.TextList({"parameters",
              "Key paths to search, or \"default\" for the default space of "
              "the configured estimators; combinable, e.g. [\"default\", "
              "\"track.update_every\"]."},
             parameters);
  v.BoundsTable({"bounds",
                 "Per-parameter search bounds and scale overriding the "
                 "declared ones: [tuning.bounds] estimator.a1 = { lo = 0.01, "
                 "hi = 10, scale = \"log\" }."},
                bounds);
  v.Text({"objective",
          "Weighted sum of named loss terms in [0, 1], minimised: s1..s5 "
          "(1 - success in band S-k of every obstacle), s1_ob1..s5_ob2 (one "
          "obstacle), failure_rate, timeout_rate, miss, surrogate. Example: "
          "\"3 s1 + 2 failure_rate + surrogate\"."},
         objective);
  v.Integer({"max_evaluations", 1, 1000000,
             "Budget: objective evaluations of the search (each one Monte "
             "Carlo batch of monte_carlo.runs runs)."},
            max_evaluations);
  v.Real({"max_time", NonNegative(), "s",
          "Budget: wall time of the search, 0 = no limit. Makes the number "
          "of evaluations depend on the machine."},
         max_time);
  v.Real({"ftol_rel", Closed(0.0, 1.0), "",
          "NLopt relative objective tolerance that ends a local search "
          "(0 = off)."},
         ftol_rel);
  v.Real({"xtol_rel", Closed(0.0, 1.0), "",
          "NLopt relative parameter tolerance in the unit box that ends a "
          "local search (0 = off)."},
         xtol_rel);
  v.Real({"initial_step", OpenClosed(0.0, 1.0), "",
          "First step of the local algorithms, as a fraction of each "
          "parameter's search range (the unit box)."},
         initial_step);
  IntegerMember(v,
                {"starts", 1, 1000,
                 "Local algorithms: the number of local searches; the first "
                 "starts at the config's values, the others at points of a "
                 "Halton sequence; the budget is shared equally."},
                starts);
  v.Integer({"random_seed", 0, 4294967295LL,
             "Seed of the random numbers of TPE and of NLopt (GN_CRS2_LM, "
             "GN_ISRES, MLSL), so stochastic searches repeat exactly."},
            random_seed);
  IntegerMember(v,
                {"tpe_startup", 1, 1000000,
                 "TPE: evaluations before the model proposes; the first "
                 "at the config's values, the others uniform in the "
                 "search box."},
                tpe_startup);
  IntegerMember(v,
                {"tpe_candidates", 1, 100000,
                 "TPE: points drawn from the good evaluations' density per "
                 "proposal; the one with the largest ratio to the others' "
                 "density is evaluated."},
                tpe_candidates);
  v.Boolean({"tpe_multivariate",
             "TPE: one joint density of all the parameters (product kernels "
             "of Scott's-rule width, as BOHB) instead of one density per "
             "parameter."},
            tpe_multivariate);
  v.TextList({"search_settings",
              "key=value settings applied while searching only, e.g. "
              "[\"estimator.propagator=rk4\"] for speed; the baseline, the "
              "validation and the reported bands use the config without "
              "them."},
             search_settings);
  v.IntegerList({"stages", 2, 100000000,
                 "Racing: the training-run counts at which a candidate is "
                 "compared, paired, with the incumbent on the same runs, e.g. "
                 "[100, 300, 1000]; increasing, the last = monte_carlo.runs. "
                 "Empty: no racing, every candidate flies every run."},
                stages);
  v.Real({"race_alpha", Open(0.0, 0.5), "",
          "Racing: a candidate stops at a stage when a one-sided paired "
          "t-test says it is worse than the incumbent at level race_alpha / "
          "(stages - 1) (Bonferroni over the looks)."},
         race_alpha);
  v.TextList({"scenarios",
              "Scenario family: overlay files (paths relative to the working "
              "directory), each applied to this config to make one training "
              "scenario; a candidate flies every scenario's training runs "
              "and the objective is the weighted sum of theirs. Empty: the "
              "config is the one scenario."},
             scenarios);
  v.RealList({"scenario_weights", Positive(),
              "Weights of tuning.scenarios, in order (empty: all 1)."},
             scenario_weights);
  v.TextList({"transfer",
              "Held-out scenarios (overlay files like tuning.scenarios) the "
              "search never sees: the untuned and tuned parameters are "
              "validated on them too."},
             transfer);
  v.Integer({"validation_runs", 1, 100000000,
             "Held-out runs on which the best point and the untuned "
             "baseline are re-evaluated."},
            validation_runs);
  v.Integer({"validation_seed", 0, 9007199254740991LL,
             "Seed of the held-out runs; must differ from monte_carlo.seed "
             "(the training runs)."},
            validation_seed);
}

}  // namespace avoidlab
