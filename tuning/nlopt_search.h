#pragma once

// The one adapter to NLopt (used only here): checks an algorithm choice and
// minimises a function over the unit box [0, 1]^n. The function may stop
// the search (budget, interrupt); an exception it throws is kept and
// rethrown after NLopt returns, so its reason is never lost (NLopt itself
// would turn it into "nlopt failure").

#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/tuning/unit_box_function.h"

namespace avoidlab {

struct NloptSettings {
  std::string algorithm = "LN_SBPLX";
  std::string local_algorithm;  // multi-level algorithms only
  long long max_evaluations = 100;
  double ftol_rel = 0.0;
  double xtol_rel = 0.0;
  double initial_step = 0.1;  // local algorithms, unit box
  unsigned long random_seed = 1;
};

enum class AlgorithmKind { kLocal, kGlobal, kMultiLevel };

// Checks the names and their combination for an n-dimensional search, then
// asks NLopt to set it up (a dry run that evaluates nothing): unknown
// algorithm, one that needs derivatives or constraints, a multi-level one
// without a local optimiser (or a local optimiser for another algorithm),
// or one NLopt rejects for n. Messages name the tuning.* key.
Status CheckNloptSettings(const NloptSettings& settings, int n,
                          AlgorithmKind& kind);

struct NloptOutcome {
  // NLopt's result name, e.g. "MAXEVAL_REACHED"; for a failure also
  // NLopt's message. A failure ends the search, not the study: the best
  // point so far is still validated, and the report gives the reason.
  std::string result;
  bool stopped_by_function = false;
};

// Minimises f from x (in [0, 1]^n) with settings.max_evaluations. Seeds
// NLopt's random numbers with settings.random_seed first, so stochastic
// algorithms repeat exactly.
NloptOutcome MinimiseInUnitBox(const NloptSettings& settings,
                               std::vector<double> x, const UnitBoxFunction& f);

}  // namespace avoidlab
