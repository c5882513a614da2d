// The search driver on synthetic objectives with known optima, with a local
// and a global NLopt algorithm, through the same parameter space, log
// mapping and evaluation log as a tuning study.

#include "avoidlab/tuning/search.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/tuning/test_support.h"

namespace avoidlab {
namespace {

using testing::MakeParameter;

Evaluator Synthetic(double (*f)(const std::vector<double>&)) {
  return [f](const std::vector<double>& x) {
    Evaluation e;
    e.objective = f(x);
    return e;
  };
}

// Minimum at q = 1e-3, k = 5, quadratic in the decades.
double ShiftedLogQuadratic(const std::vector<double>& x) {
  const double a = std::log10(x[0]) + 3.0;
  const double b = std::log10(x[1]) - std::log10(5.0);
  return a * a + 2.0 * b * b;
}

double Rosenbrock(const std::vector<double>& x) {
  return (1.0 - x[0]) * (1.0 - x[0]) +
         100.0 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
}

SearchResult Minimise(const ParameterSpace& space, const std::string& algorithm,
                      const std::string& local, long long budget,
                      const Evaluator& f) {
  SearchOptions options;
  options.nlopt.algorithm = algorithm;
  options.nlopt.local_algorithm = local;
  options.nlopt.max_evaluations = budget;
  options.nlopt.xtol_rel = 0.0;
  options.nlopt.initial_step = 0.1;
  const Status s = CheckSearchOptions(options, space.size());
  EXPECT_TRUE(s.ok()) << s.reason();
  EvaluationLog log(nullptr, {}, SteadyClock());
  return RunSearch(space, options, f, log, {});
}

ParameterSpace LogSpace() {
  return ParameterSpace::FromParameters(
      {MakeParameter("q", 1e-8, 1.0, SearchScale::kLog, 0.1),
       MakeParameter("k", 1e-2, 1e3, SearchScale::kLog, 100.0)});
}

ParameterSpace RosenbrockSpace() {
  return ParameterSpace::FromParameters(
      {MakeParameter("x", -2.0, 2.0, SearchScale::kLinear, -1.2),
       MakeParameter("y", -1.0, 3.0, SearchScale::kLinear, 1.0)});
}

const std::vector<double>& Best(const SearchResult& r) {
  return r.evaluations[static_cast<std::size_t>(r.best)].physical;
}

TEST(Search, LocalFindsTheShiftedQuadraticInLogScale) {
  const SearchResult r = Minimise(LogSpace(), "LN_BOBYQA", "", 200,
                                  Synthetic(ShiftedLogQuadratic));
  EXPECT_NEAR(std::log10(Best(r)[0]), -3.0, 1e-4);
  EXPECT_NEAR(Best(r)[1], 5.0, 5.0 * 1e-4);
  EXPECT_EQ(r.evaluations.front().physical, (std::vector<double>{0.1, 100.0}))
      << "the search starts at the config's values";
}

TEST(Search, GlobalFindsTheShiftedQuadraticInLogScale) {
  const SearchResult r = Minimise(LogSpace(), "GN_DIRECT_L", "", 600,
                                  Synthetic(ShiftedLogQuadratic));
  EXPECT_NEAR(std::log10(Best(r)[0]), -3.0, 0.01);
  EXPECT_NEAR(std::log10(Best(r)[1]), std::log10(5.0), 0.01);
}

TEST(Search, LocalFindsTheRosenbrockMinimum) {
  const SearchResult r =
      Minimise(RosenbrockSpace(), "LN_BOBYQA", "", 600, Synthetic(Rosenbrock));
  EXPECT_NEAR(Best(r)[0], 1.0, 1e-3);
  EXPECT_NEAR(Best(r)[1], 1.0, 2e-3);
}

TEST(Search, SubplexFindsTheRosenbrockMinimum) {
  const SearchResult r =
      Minimise(RosenbrockSpace(), "LN_SBPLX", "", 1500, Synthetic(Rosenbrock));
  EXPECT_NEAR(Best(r)[0], 1.0, 1e-2);
  EXPECT_NEAR(Best(r)[1], 1.0, 2e-2);
}

TEST(Search, GlobalFindsTheRosenbrockMinimum) {
  const SearchResult r = Minimise(RosenbrockSpace(), "GN_CRS2_LM", "", 3000,
                                  Synthetic(Rosenbrock));
  EXPECT_NEAR(Best(r)[0], 1.0, 1e-2);
  EXPECT_NEAR(Best(r)[1], 1.0, 2e-2);
}

TEST(Search, MultiLevelWithALocalOptimiserFindsTheRosenbrockMinimum) {
  const SearchResult r = Minimise(RosenbrockSpace(), "G_MLSL_LDS", "LN_BOBYQA",
                                  1500, Synthetic(Rosenbrock));
  EXPECT_NEAR(Best(r)[0], 1.0, 1e-2);
  EXPECT_NEAR(Best(r)[1], 1.0, 2e-2);
}

TEST(Search, NeverExceedsTheBudget) {
  // DIRECT finishes its sweep past NLopt's maxeval; CRS2 fills its
  // population: the driver stops both at the budget.
  for (const char* algorithm : {"GN_DIRECT", "GN_DIRECT_L", "GN_CRS2_LM"}) {
    const SearchResult r =
        Minimise(RosenbrockSpace(), algorithm, "", 13, Synthetic(Rosenbrock));
    EXPECT_EQ(r.evaluations.size(), 13u) << algorithm;
  }
}

TEST(Search, StochasticAlgorithmsRepeatExactly) {
  for (const char* algorithm : {"GN_CRS2_LM", "TPE"}) {
    const SearchResult a =
        Minimise(RosenbrockSpace(), algorithm, "", 200, Synthetic(Rosenbrock));
    const SearchResult b =
        Minimise(RosenbrockSpace(), algorithm, "", 200, Synthetic(Rosenbrock));
    ASSERT_EQ(a.evaluations.size(), b.evaluations.size()) << algorithm;
    for (std::size_t i = 0; i < a.evaluations.size(); ++i) {
      EXPECT_EQ(a.evaluations[i].unit, b.evaluations[i].unit)
          << algorithm << " " << i;
    }
  }
}

// Checked options for a 2-parameter search.
SearchOptions CheckedOptions(const std::string& algorithm, long long budget) {
  SearchOptions options;
  options.nlopt.algorithm = algorithm;
  options.nlopt.max_evaluations = budget;
  EXPECT_TRUE(CheckSearchOptions(options, 2).ok());
  return options;
}

TEST(Search, StopsOnTheBudgetAndSharesItBetweenStarts) {
  SearchOptions options = CheckedOptions("LN_NELDERMEAD", 30);
  options.starts = 3;
  EvaluationLog log(nullptr, {}, SteadyClock());
  const SearchResult r =
      RunSearch(RosenbrockSpace(), options, Synthetic(Rosenbrock), log, {});
  EXPECT_EQ(r.evaluations.size(), 30u);
  EXPECT_EQ(r.stop_reason, "max_evaluations");
  ASSERT_EQ(r.per_start.size(), 3u);
  EXPECT_EQ(r.evaluations[0].start, 0);
  EXPECT_EQ(r.evaluations[10].start, 1);
  EXPECT_EQ(r.evaluations[20].start, 2);
  // Later starts begin at Halton points, not at the config's values.
  EXPECT_NE(r.evaluations[10].unit, r.evaluations[0].unit);
}

TEST(Search, StopsWhenAskedAndOnTheTimeBudget) {
  SearchOptions options = CheckedOptions("LN_SBPLX", 100);
  int calls = 0;
  SearchCallbacks cb;
  cb.stop_requested = [&calls] { return ++calls > 5; };
  EvaluationLog log(nullptr, {}, SteadyClock());
  const SearchResult r =
      RunSearch(RosenbrockSpace(), options, Synthetic(Rosenbrock), log, cb);
  EXPECT_EQ(r.evaluations.size(), 5u);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.stop_reason, "interrupted");

  // Every evaluation takes 1 s on this clock; 3.5 s of budget: 4 of them.
  EvaluationLog timed(nullptr, {}, testing::FakeClock(1.0));
  options.max_time = 3.5;
  const SearchResult t =
      RunSearch(RosenbrockSpace(), options, Synthetic(Rosenbrock), timed, {});
  EXPECT_EQ(t.evaluations.size(), 4u);
  EXPECT_EQ(t.stop_reason, "max_time");
}

TEST(Search, AnExceptionInTheObjectiveKeepsItsReason) {
  const SearchOptions options = CheckedOptions("LN_BOBYQA", 50);
  int n = 0;
  const Evaluator failing = [&n](const std::vector<double>&) -> Evaluation {
    if (++n == 3) throw std::runtime_error("disk full while writing");
    return {};
  };
  EvaluationLog log(nullptr, {}, SteadyClock());
  try {
    RunSearch(RosenbrockSpace(), options, failing, log, {});
    FAIL() << "expected the objective's exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full while writing");
  }
}

struct BadAlgorithm {
  const char* name;
  std::string algorithm;
  std::string local;
  int n;
  const char* needle;
};

class NloptSettingsErrors : public ::testing::TestWithParam<BadAlgorithm> {};

TEST_P(NloptSettingsErrors, AreRejectedBeforeAnyEvaluation) {
  SearchOptions options;
  options.nlopt.algorithm = GetParam().algorithm;
  options.nlopt.local_algorithm = GetParam().local;
  const Status st = CheckSearchOptions(options, GetParam().n);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.reason().find(GetParam().needle), std::string::npos)
      << st.reason();
}

INSTANTIATE_TEST_SUITE_P(
    All, NloptSettingsErrors,
    ::testing::Values(
        BadAlgorithm{"Unknown", "LN_BOBYQUA", "", 2,
                     "tuning.algorithm: unknown algorithm"},
        BadAlgorithm{"Gradient", "LD_LBFGS", "", 2, "needs derivatives"},
        BadAlgorithm{"Constrained", "LN_AUGLAG", "", 2, "constrained"},
        BadAlgorithm{"MultiLevelWithoutLocal", "GN_MLSL_LDS", "", 2,
                     "tuning.local_algorithm: GN_MLSL_LDS is a multi-level"},
        BadAlgorithm{"LocalForNonMultiLevel", "LN_SBPLX", "LN_BOBYQA", 2,
                     "only the multi-level algorithms"},
        BadAlgorithm{"GradientLocal", "G_MLSL_LDS", "LD_MMA", 2,
                     "tuning.local_algorithm"},
        BadAlgorithm{"Legacy", "GN_ORIG_DIRECT_L", "", 2, "legacy"},
        BadAlgorithm{"TpeWithLocal", "TPE", "LN_BOBYQA", 2,
                     "tuning.local_algorithm = \"LN_BOBYQA\": TPE uses no "
                     "local optimiser"},
        BadAlgorithm{"OneDimensionalNewuoa", "LN_NEWUOA", "", 1,
                     "NLopt rejects LN_NEWUOA"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace avoidlab

namespace avoidlab {
namespace {

// Every algorithm the documentation names runs through the driver and finds
// the basin of the log-scale quadratic from the start (objective 7.4 there)
// within 400 evaluations: within 0.1 of the minimum, about 0.3 decades.
class EveryDocumentedAlgorithm : public ::testing::TestWithParam<const char*> {
};

TEST_P(EveryDocumentedAlgorithm, FindsTheBasin) {
  const std::string spec = GetParam();
  const std::size_t plus = spec.find('+');
  const std::string algorithm = spec.substr(0, plus);
  const std::string local =
      plus == std::string::npos ? "" : spec.substr(plus + 1);
  const SearchResult r = Minimise(LogSpace(), algorithm, local, 400,
                                  Synthetic(ShiftedLogQuadratic));
  ASSERT_GE(r.best, 0);
  EXPECT_LE(r.evaluations.size(), 400u);
  EXPECT_LT(r.evaluations[static_cast<std::size_t>(r.best)].objective, 0.1)
      << spec;
}

INSTANTIATE_TEST_SUITE_P(
    Nlopt, EveryDocumentedAlgorithm,
    ::testing::Values("LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA",
                      "LN_NEWUOA_BOUND", "LN_PRAXIS", "GN_DIRECT",
                      "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH",
                      "G_MLSL_LDS+LN_BOBYQA", "GN_MLSL_LDS+LN_SBPLX", "TPE"),
    [](const auto& info) {
      std::string name = info.param;
      for (char& c : name) {
        if (c == '+') c = '_';
      }
      return name;
    });

}  // namespace
}  // namespace avoidlab
