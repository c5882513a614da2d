// (a) Propagators x settings: ns per 0.02 s prediction interval on recorded
// EKF inputs, with the covariance error against the tight CVODE reference
// as counters (P_rel_err: the worst interval of the pre-run and the close
// approach together; also per scenario).

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <memory>
#include <string>

#include "avoidlab/estimators/cvode_propagator.h"
#include "avoidlab/estimators/discrete_propagator.h"
#include "avoidlab/estimators/rk4_propagator.h"
#include "benchmarks/benchmark_budget.h"
#include "benchmarks/benchmark_scenarios.h"

namespace avoidlab::bench {
namespace {

using Factory = std::function<std::unique_ptr<RelativePropagator>()>;

void RunPropagator(benchmark::State& state, const Factory& make,
                   const std::vector<Interval>* timed) {
  const std::vector<Interval>& intervals = *timed;
  const Eigen::Matrix3d Q = DefaultQ();
  std::unique_ptr<RelativePropagator> propagator = make();
  std::size_t i = 0;
  for (auto _ : state) {
    const Interval& in = intervals[i];
    Eigen::Vector3d x = in.x;
    Eigen::Matrix3d P = in.P;
    const Status s = propagator->Propagate(in.motion, Q, x, P);
    if (!s.ok()) {
      state.SkipWithError(s.reason().c_str());
      break;
    }
    benchmark::DoNotOptimize(P);
    if (++i == intervals.size()) i = 0;
  }
  // Accuracy and work on fresh objects, outside the timing.
  {
    auto p = make();
    const double prerun = MaxCovarianceError(*p, PrerunIntervals());
    const double close = MaxCovarianceError(*p, CloseIntervals());
    state.counters["P_rel_err"] = std::max(prerun, close);
    state.counters["P_rel_err_prerun"] = prerun;
    state.counters["P_rel_err_close"] = close;
  }
  if (auto* cvode = dynamic_cast<CvodePropagator*>(propagator.get())) {
    const CvodePropagator::Stats st = cvode->stats();
    if (st.intervals > 0) {
      const double n = static_cast<double>(st.intervals);
      state.counters["steps"] = static_cast<double>(st.steps) / n;
      state.counters["rhs"] = static_cast<double>(st.rhs_evaluations) / n;
    }
  }
}

std::string FormatRtol(double rtol) { return fmt::format("{:.0e}", rtol); }

void Register(const std::string& name, const Factory& make) {
  for (const auto& [label, intervals] :
       {std::pair{"prerun", &PrerunIntervals()},
        std::pair{"close", &CloseIntervals()}}) {
    benchmark::RegisterBenchmark(
        ("BM_Propagator/" + name + "/" + label).c_str(),
        [make, intervals = intervals](benchmark::State& state) {
          RunPropagator(state, make, intervals);
        })
        ->Apply(Budget200ms);
  }
}

Factory Cvode(const CvodeOptions& options) {
  return [options] { return std::make_unique<CvodePropagator>(options); };
}

int RegisterAll() {
  Register("rk4/substeps:1", [] { return std::make_unique<Rk4Propagator>(1); });
  Register("rk4/transition/substeps:1", [] {
    return std::make_unique<Rk4Propagator>(1, RelativeCoordinates::kSpherical,
                                           Rk4Covariance::kTransition);
  });
  Register("discrete/van_loan", [] {
    return std::make_unique<DiscretePropagator>(DiscreteScheme::kVanLoan);
  });
  Register("discrete/first_order", [] {
    return std::make_unique<DiscretePropagator>(DiscreteScheme::kFirstOrder);
  });
  // The default options first, then the grid of the issue.
  Register("cvode/default", Cvode(CvodeOptions()));
  for (CvodeMethod method : {CvodeMethod::kAdams, CvodeMethod::kBdf}) {
    for (CvodeNonlinearSolver nls :
         {CvodeNonlinearSolver::kFixedPoint, CvodeNonlinearSolver::kNewton}) {
      for (double rtol : {1e-4, 1e-6, 1e-8}) {
        for (CvodeCovariance cov :
             {CvodeCovariance::kSymmetric, CvodeCovariance::kFull}) {
          CvodeOptions o;
          o.method = method;
          o.nonlinear_solver = nls;
          o.rtol = rtol;
          o.covariance = cov;
          Register(
              fmt::format("cvode/{}/{}/rtol:{}/{}",
                          kCvodeMethodNames[static_cast<int>(method)],
                          kCvodeNonlinearSolverNames[static_cast<int>(nls)],
                          FormatRtol(rtol),
                          kCvodeCovarianceNames[static_cast<int>(cov)]),
              Cvode(o));
        }
      }
    }
  }
  // How the default is driven: each change from the default alone.
  const CvodeOptions d;
  auto variant = [&](const std::string& name, auto&& change) {
    CvodeOptions o = d;
    change(o);
    Register("cvode/default/" + name, Cvode(o));
  };
  variant("rtol:1e-10", [](CvodeOptions& o) { o.rtol = 1e-10; });
  variant("reuse_step", [](CvodeOptions& o) { o.reuse_step = !o.reuse_step; });
  variant("initial_step:0.02", [](CvodeOptions& o) { o.initial_step = 0.02; });
  variant("convergence_coef:0.1",
          [](CvodeOptions& o) { o.nonlinear_convergence_coef = 0.1; });
  variant("first_step_reuse:0",
          [](CvodeOptions& o) { o.first_step_reuse = 0; });
  variant("per_step_error_weights",
          [](CvodeOptions& o) { o.freeze_error_weights = false; });
  variant("classic", [](CvodeOptions& o) {
    o.first_step_reuse = 0;
    o.freeze_error_weights = false;
  });
  variant("serial_vector_kernels",
          [](CvodeOptions& o) { o.fast_vector_kernels = false; });
  return 0;
}

const int registered = RegisterAll();

}  // namespace
}  // namespace avoidlab::bench
