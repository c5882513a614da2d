#include "avoidlab/tuning/nlopt_search.h"

#include <fmt/format.h>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace avoidlab {
namespace {

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using Opt = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

bool IsMultiLevel(std::string_view name) {
  return name == "G_MLSL" || name == "G_MLSL_LDS" || name == "GN_MLSL" ||
         name == "GN_MLSL_LDS";
}

Status CheckName(std::string_view key, const std::string& name) {
  if (nlopt_algorithm_from_string(name.c_str()) < 0) {
    return Status::Error(fmt::format(
        "{}: unknown algorithm \"{}\"; avoidlab's own is TPE, NLopt's "
        "derivative-free ones are "
        "LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD, LN_COBYLA, LN_NEWUOA_BOUND, "
        "LN_PRAXIS, GN_DIRECT, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_ESCH, "
        "G_MLSL_LDS, GN_MLSL_LDS, ...",
        key, name));
  }
  if (StartsWith(name, "GN_ORIG_DIRECT")) {
    return Status::Error(fmt::format(
        "{}: {} is the legacy implementation, which overruns the evaluation "
        "budget; use GN_DIRECT or GN_DIRECT_L (the same method)",
        key, name));
  }
  if (name.find("AUGLAG") != std::string::npos) {
    return Status::Error(fmt::format(
        "{}: {} is for constrained problems; the tuning search has bounds "
        "only",
        key, name));
  }
  if (StartsWith(name, "LD_") || StartsWith(name, "GD_")) {
    return Status::Error(fmt::format(
        "{}: {} needs derivatives, which a Monte Carlo objective does not "
        "have; use a derivative-free (LN_ or GN_) algorithm",
        key, name));
  }
  return Status::Ok();
}

// Trampoline from NLopt's C callback to the std::function.
struct Callback {
  const UnitBoxFunction* f = nullptr;
  nlopt_opt opt = nullptr;
  std::exception_ptr error;
  bool stopped = false;
  std::vector<double> x;
};

double Trampoline(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* cb = static_cast<Callback*>(data);
  // Some algorithms (CRS2's initial population, DIRECT) keep asking after a
  // forced stop; nothing more is evaluated then.
  if (cb->stopped) return HUGE_VAL;
  try {
    cb->x.assign(x, x + n);
    bool stop = false;
    const double value = (*cb->f)(cb->x, stop);
    if (stop) {
      cb->stopped = true;
      nlopt_force_stop(cb->opt);
    }
    return value;
  } catch (...) {
    cb->error = std::current_exception();
    cb->stopped = true;
    nlopt_force_stop(cb->opt);
    return HUGE_VAL;
  }
}

Opt Create(const NloptSettings& s, int n) {
  const nlopt_algorithm algorithm =
      nlopt_algorithm_from_string(s.algorithm.c_str());
  Opt opt(nlopt_create(algorithm, static_cast<unsigned>(n)));
  if (!opt) return opt;
  nlopt_set_lower_bounds1(opt.get(), 0.0);
  nlopt_set_upper_bounds1(opt.get(), 1.0);
  nlopt_set_maxeval(opt.get(), static_cast<int>(std::min<long long>(
                                   s.max_evaluations, 1 << 30)));
  nlopt_set_ftol_rel(opt.get(), s.ftol_rel);
  nlopt_set_xtol_rel(opt.get(), s.xtol_rel);
  nlopt_set_initial_step1(opt.get(), s.initial_step);
  if (!s.local_algorithm.empty()) {
    Opt local(
        nlopt_create(nlopt_algorithm_from_string(s.local_algorithm.c_str()),
                     static_cast<unsigned>(n)));
    if (local) {
      nlopt_set_ftol_rel(local.get(), s.ftol_rel);
      nlopt_set_xtol_rel(local.get(), s.xtol_rel);
      nlopt_set_initial_step1(local.get(), s.initial_step);
      nlopt_set_local_optimizer(opt.get(), local.get());  // copies it
    }
  }
  return opt;
}

}  // namespace

Status CheckNloptSettings(const NloptSettings& s, int n, AlgorithmKind& kind) {
  if (Status st = CheckName("tuning.algorithm", s.algorithm); !st.ok()) {
    return st;
  }
  const bool multi = IsMultiLevel(s.algorithm);
  kind = multi                            ? AlgorithmKind::kMultiLevel
         : StartsWith(s.algorithm, "LN_") ? AlgorithmKind::kLocal
                                          : AlgorithmKind::kGlobal;
  if (multi && s.local_algorithm.empty()) {
    return Status::Error(fmt::format(
        "tuning.local_algorithm: {} is a multi-level algorithm and needs a "
        "local optimiser, e.g. tuning.local_algorithm = \"LN_BOBYQA\"",
        s.algorithm));
  }
  if (!multi && !s.local_algorithm.empty()) {
    return Status::Error(fmt::format(
        "tuning.local_algorithm = \"{}\": only the multi-level algorithms "
        "(G_MLSL, GN_MLSL, and _LDS) use a local optimiser; {} does not",
        s.local_algorithm, s.algorithm));
  }
  if (multi) {
    if (Status st = CheckName("tuning.local_algorithm", s.local_algorithm);
        !st.ok()) {
      return st;
    }
    if (!StartsWith(s.local_algorithm, "LN_")) {
      return Status::Error(fmt::format(
          "tuning.local_algorithm: \"{}\" is not a local derivative-free "
          "(LN_) algorithm",
          s.local_algorithm));
    }
  }
  // Dry run: NLopt validates the setup when it starts; stop at once.
  Opt opt = Create(s, n);
  if (!opt) {
    return Status::Error(fmt::format(
        "tuning.algorithm: NLopt could not create {} for {} parameter(s)",
        s.algorithm, n));
  }
  Callback cb;
  const UnitBoxFunction stop_at_once = [](const std::vector<double>&,
                                          bool& stop) {
    stop = true;
    return 0.0;
  };
  cb.f = &stop_at_once;
  cb.opt = opt.get();
  nlopt_set_min_objective(opt.get(), Trampoline, &cb);
  std::vector<double> x(static_cast<std::size_t>(n), 0.5);
  double value = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &value);
  if (r == NLOPT_INVALID_ARGS || r == NLOPT_FAILURE) {
    return Status::Error(fmt::format(
        "tuning.algorithm: NLopt rejects {}{} for {} parameter(s) ({})",
        s.algorithm,
        s.local_algorithm.empty() ? "" : " with " + s.local_algorithm, n,
        nlopt_result_to_string(r)));
  }
  return Status::Ok();
}

NloptOutcome MinimiseInUnitBox(const NloptSettings& s, std::vector<double> x,
                               const UnitBoxFunction& f) {
  Opt opt = Create(s, static_cast<int>(x.size()));
  if (!opt) throw std::runtime_error("NLopt could not create " + s.algorithm);
  Callback cb;
  cb.f = &f;
  cb.opt = opt.get();
  nlopt_set_min_objective(opt.get(), Trampoline, &cb);
  nlopt_srand(s.random_seed);
  double value = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &value);
  if (cb.error) std::rethrow_exception(cb.error);
  NloptOutcome outcome{nlopt_result_to_string(r), cb.stopped};
  if (r < 0 && r != NLOPT_FORCED_STOP) {
    if (const char* message = nlopt_get_errmsg(opt.get())) {
      outcome.result += std::string(" (") + message + ")";
    }
  }
  return outcome;
}

}  // namespace avoidlab
