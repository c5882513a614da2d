#include "avoidlab/estimators/batch_smoother.h"

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <vector>

#include "avoidlab/estimators/bearing_jacobian.h"
#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/pseudo_linear.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

void BatchSmootherOptions::DescribeFields(FieldVisitor& v) {
  IntegerMember(v,
                {"cadence", 1, 1000000,
                 "Solve after every cadence-th bearing update (1 = every "
                 "update); between solves the last estimate is reported."},
                cadence);
  v.Real({"max_solve_time", NonNegative(), "s",
          "Wall-clock cap of one Ceres solve, 0 = none. A capped solve is "
          "non-converged (counted, estimate kept) and results depend on the "
          "machine: keep 0 for reproducible studies."},
         max_solve_time);
  IntegerMember(v,
                {"window", 0, 100000,
                 "Sliding window: residuals of the last window bearings only "
                 "(0 = all bearings; the buffer then grows with the flight). "
                 "The window is allocated when the track starts: at most "
                 "0.5 kB per bearing (with a robust loss; less without)."},
                window);
  EnumMember(v, "history", kSmootherHistoryNames,
             "What becomes of a bearing that leaves the window: binned (it "
             "joins a bin of bin_size consecutive old bearings kept as one "
             "nonlinear residual, re-linearised at every solve), marginal "
             "(folded into a Gaussian prior linearised once, at the estimate "
             "of that moment) or dropped.",
             history);
  IntegerMember(v,
                {"bin_size",
                 1,
                 100000,
                 "Consecutive old bearings per bin (history = binned): the "
                 "bin's residual is their mean line of sight from their mean "
                 "UAV position, with noise sigma / sqrt(bin_size).",
                 std::nullopt,
                 {"estimator.smoother.history = binned",
                  [this] { return history == SmootherHistory::kBinned; }}},
                bin_size);
  v.Boolean({"use_range_prior",
             "Gaussian prior from the first bearing and the range guess: mean "
             "uav + r_hat u, covariance eq 19 mapped into F_I (re-centred by "
             "re-initialisation)."},
            use_range_prior);
  EnumMember(v, "robust_loss", kRobustLossNames,
             "Robust loss on each whitened bearing residual: none | huber | "
             "cauchy.",
             robust_loss);
  v.Real({"loss_scale",
          Positive(),
          "sigma",
          "Scale of the robust loss on the norm of the whitened 2-vector "
          "residual, in sigmas.",
          SearchLog(0.5, 10.0),
          {"estimator.smoother.robust_loss is not none",
           [this] { return robust_loss != RobustLoss::kNone; }}},
         loss_scale);
  IntegerMember(v,
                {"basin_check", 0, 1000000,
                 "Every basin_check-th solve (0 = never) also solves from the "
                 "solution's point at half and at twice its range along the "
                 "newest line of sight and keeps the solution of least "
                 "negative log-likelihood (a guard against wrong local "
                 "minima; basin switches are counted)."},
                basin_check);
  IntegerMember(v,
                {"max_iterations", 0, 10000,
                 "Ceres iterations per solve; a solve that hits the limit is "
                 "non-converged (counted, estimate kept)."},
                max_iterations);
  IntegerMember(v,
                {"weight_refresh", 1, 100,
                 "Passes per solve call (at least 1): freeze sigma(r) of eq "
                 "16-17 at the estimate, solve, refresh sigma from the new "
                 "estimate, solve again (docs/NOTES.md §5; sigma never varies "
                 "inside a solve). Further passes are skipped once no sigma "
                 "changes by more than 0.1 %."},
                weight_refresh);
  v.Real({"function_tolerance", Positive(), "",
          "Ceres function tolerance: relative cost decrease that ends a "
          "solve."},
         function_tolerance);
  v.Real({"min_rank_condition", Open(0.0, 1.0), "",
          "Rank check: lambda_min / lambda_max of the bearings' information "
          "below this flags an unobservable geometry (roughly the squared "
          "angular spread of the lines of sight; 1e-6 ~ 0.2 deg)."},
         min_rank_condition);
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMinInverseRange = 1e-8;  // 1 / m
// Relative sigma change below which another weight-refresh pass is skipped.
constexpr double kWeightRefreshTolerance = 1e-3;

// Ceres logs through glog (Debian's libceres links libgoogle-glog), and
// part of it ignores Solver::Options::logging_type = SILENT: WARNING for a
// non-finite residual or Jacobian (residual_block.cc, "Error in evaluating
// the ResidualBlock", some 30 lines each; e.g. estimator.m0 = 1e-300), and
// ERROR for every solve that fails (trust_region_minimizer.cc,
// "Terminating: ...") and inside a failing line search (polynomial.cc; e.g.
// at speeds of 1e150 m/s). The smoother reads the outcome from
// Solver::Summary and handles it itself (a retry, a counted non-converged
// solve, or a Status with Ceres' message), so these lines add nothing, come
// once per solve and break --quiet. Only FATAL (which aborts) still prints,
// unless GLOG_minloglevel is set in the environment (GLOG_minloglevel=0
// shows everything again). Once per process, before the first solve of any
// thread: each thread constructs its smoother, and so passes this
// call_once, before it calls Ceres.
void QuietCeresLogging() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("GLOG_minloglevel") == nullptr) {
      FLAGS_minloglevel = google::GLOG_FATAL;
    }
  });
}

// One stored bearing, or a bin of `count` old bearings: the UAV position
// it was taken from (a bin's mean), the measured angles (of a bin's mean
// line of sight) and sqrt(count) / sigma_k, frozen for the duration of a
// solve.
struct Slot {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double azimuth = 0.0;
  double elevation = 0.0;
  double inv_sigma = 1.0;
  double count = 1.0;
};

double ScalarPart(double x) { return x; }
template <class T, int N>
double ScalarPart(const ceres::Jet<T, N>& x) {
  return ScalarPart(x.a);
}

// Whitened bearing residual (eq 6b-6c through BearingOf, noise eq 16-17)
// of slot s for any vector d along the line of sight (a positive multiple of
// p - X_k).
template <class T>
void WhitenedResidual(const Slot& s, const Vector3<T>& d, T* r) {
  const Eigen::Matrix<T, 2, 1> h = BearingOf<T>(d);
  T d_azimuth = h(0) - s.azimuth;  // wrapped to (-pi, pi]
  d_azimuth -= kTwoPi * std::round(ScalarPart(d_azimuth) / kTwoPi);
  r[0] = d_azimuth * s.inv_sigma;
  r[1] = (h(1) - s.elevation) * s.inv_sigma;
}

// Unit line of sight u(theta, phi) of eq 7.
template <class T>
Vector3<T> UnitVector(const T& theta, const T& phi) {
  using std::cos;
  using std::sin;
  return Vector3<T>(cos(theta) * cos(phi), sin(theta) * cos(phi), sin(phi));
}

// The solver's parameters: anchored inverse depth q = (theta, phi, rho) of p
// seen from an anchor A (the newest UAV position), p = A + u(theta, phi) /
// rho (docs/NOTES.md §5 lists it for angle-only problems). The line of sight
// from X_k is parallel to u + rho (A - X_k): smooth in q, nearly linear in rho
// for a short baseline, and the far end of the flat range valley (rho -> 0, the
// point at infinity) is a finite, bounded parameter value. In Cartesian p an
// early solve could run off to 1e6 m and the next warm start take hundreds
// of iterations to come back. The estimate, its priors and its covariance
// stay in p.
struct BearingResidual {
  const std::vector<Slot>* slots;
  std::size_t index;
  const Eigen::Vector3d* anchor;

  template <class T>
  bool operator()(const T* q, T* r) const {
    const Slot& s = (*slots)[index];
    const Vector3<T> u = UnitVector(q[0], q[1]);
    const Vector3<T> d(u(0) + q[2] * ((*anchor)(0) - s.origin(0)),
                       u(1) + q[2] * ((*anchor)(1) - s.origin(1)),
                       u(2) + q[2] * ((*anchor)(2) - s.origin(2)));
    WhitenedResidual(s, d, r);
    return true;
  }
};

// Gaussian prior ||A p - b||^2 = (p - mu)^T Lambda (p - mu) + const, with
// p = A + u / rho from the inverse-depth parameters.
struct PriorResidual {
  const Eigen::Matrix3d* A;
  const Eigen::Vector3d* b;
  const Eigen::Vector3d* anchor;

  template <class T>
  bool operator()(const T* q, T* r) const {
    const Vector3<T> u = UnitVector(q[0], q[1]);
    const T inverse_rho = 1.0 / q[2];
    T p[3];
    for (int i = 0; i < 3; ++i) p[i] = (*anchor)(i) + u(i) * inverse_rho;
    for (int i = 0; i < 3; ++i) {
      r[i] =
          (*A)(i, 0) * p[0] + (*A)(i, 1) * p[1] + (*A)(i, 2) * p[2] - (*b)(i);
    }
    return true;
  }
};

using BearingCost = ceres::AutoDiffCostFunction<BearingResidual, 2, 3>;
using PriorCost = ceres::AutoDiffCostFunction<PriorResidual, 3, 3>;

// lambda_min / lambda_max of a symmetric positive semi-definite matrix.
double Condition(const Eigen::Matrix3d& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(
      M, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return 0.0;
  const Eigen::Vector3d lambda = eig.eigenvalues();
  if (!lambda.allFinite() || !(lambda(2) > 0.0)) return 0.0;
  return std::max(lambda(0), 0.0) / lambda(2);
}

}  // namespace

struct BatchSmoother::Impl {
  Impl(const EstimatorBeliefs& o, const BatchSmootherOptions& s);

  const BatchSmootherOptions& so() const { return smoother; }
  std::size_t capacity() const { return slots.size(); }
  // Buffer index of the k-th stored bearing, oldest first.
  std::size_t SlotIndex(int k) const {
    return window > 0 ? (head + static_cast<std::size_t>(k)) % capacity()
                      : static_cast<std::size_t>(k);
  }

  double Sigma(const Eigen::Vector3d& point, const Slot& s) const {
    return BearingNoiseSigma((point - s.origin).norm(), options.m0,
                             options.delta, options.width_of_view_rad());
  }
  // 1 / the noise of the slot's (mean) bearing: sqrt(count) / sigma_k.
  double InvSigma(const Eigen::Vector3d& point, const Slot& s) const {
    return std::sqrt(s.count) / Sigma(point, s);
  }
  // Calls f(Slot&) for every residual slot: the window's bearings, oldest
  // first, then the bins of old bearings.
  template <class F>
  void ForEachSlot(F&& f) {
    for (int k = 0; k < stored; ++k) f(slots[SlotIndex(k)]);
    for (Slot& b : bins) f(b);
  }
  template <class F>
  void ForEachSlot(F&& f) const {
    for (int k = 0; k < stored; ++k) f(slots[SlotIndex(k)]);
    for (const Slot& b : bins) f(b);
  }
  Eigen::Matrix3d InitialCovarianceAt(const Eigen::Vector3d& relative) const;
  void ResetProblem();
  void SetRangePrior(const Eigen::Vector3d& mean,
                     const Eigen::Matrix3d& covariance);
  void UpdatePriorSquareRoot();
  void Append(const Eigen::Vector3d& origin, const Bearing& bearing);
  // Whitened residual, its Jacobian G and the robust weight of slot s at p.
  double LinearizeSlot(Slot& s, const Eigen::Vector3d& point,
                       Eigen::Vector2d* r,
                       Eigen::Matrix<double, 2, 3, Eigen::RowMajor>* G);
  // Window slot i leaves the window: into the history, then removed.
  void Retire(std::size_t i);
  void AddToBin(const Slot& s);
  Status Solve();
  // The weight-refresh passes from *x; the solution in *x.
  Status RunPasses(Eigen::Vector3d* x, std::string* reason);
  Status Fail(std::string reason);
  void UpdateCovariance();
  std::optional<Eigen::Vector3d> PseudoLinearGuess(
      const Eigen::Vector3d& weights_at) const;
  double NegativeLogLikelihood(const Eigen::Vector3d& c) const;
  Eigen::Vector3d InitialGuess() const;

  EstimatorBeliefs options;
  BatchSmootherOptions smoother;
  int window = 0;  // the window option, clamped to >= 0
  ceres::Solver::Options solver_options;

  // Bearing buffer: a ring of `window` slots, or growing when window = 0.
  std::vector<Slot> slots;
  // With a robust loss only: one cost and one residual block per slot.
  std::vector<std::unique_ptr<BearingCost>> costs;
  std::vector<ceres::ResidualBlockId> ids;
  std::size_t head = 0;  // oldest stored slot (ring)
  int stored = 0;
  // history = binned: the bins of old bearings, the newest one filling
  // (its sums of UAV positions and of innovations, AddToBin).
  std::vector<Slot> bins;
  std::vector<std::unique_ptr<BearingCost>> bin_costs;
  Eigen::Vector3d bin_origin_sum = Eigen::Vector3d::Zero();
  Eigen::Vector2d bin_innovation_sum = Eigen::Vector2d::Zero();
  long long total = 0;
  int updates_since_solve = 0;
  Eigen::Vector3d last_origin = Eigen::Vector3d::Zero();

  // Priors in information form: Lambda and eta = Lambda mu.
  Eigen::Matrix3d range_info = Eigen::Matrix3d::Zero();
  Eigen::Vector3d range_eta = Eigen::Vector3d::Zero();
  Eigen::Matrix3d marginal_info = Eigen::Matrix3d::Zero();
  Eigen::Vector3d marginal_eta = Eigen::Vector3d::Zero();
  // Square-root form read by the prior residual.
  Eigen::Matrix3d prior_A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d prior_b = Eigen::Vector3d::Zero();

  std::unique_ptr<ceres::LossFunction> loss;
  std::unique_ptr<PriorCost> prior_cost;
  // robust_loss = none: every bearing residual in one block (BearingsCost),
  // re-added with its new size before each solve. Otherwise one block per
  // slot (costs, bin_costs), each under the robust loss.
  class BearingsCost;
  std::unique_ptr<BearingsCost> bearings_cost;
  ceres::ResidualBlockId bearings_id = nullptr;
  bool per_slot_blocks() const { return loss != nullptr; }
  void SyncBearingsBlock();
  // Declared after the cost and loss functions it points to (not owned), so
  // it is destroyed first.
  std::unique_ptr<ceres::Problem> problem;
  // The Ceres parameter block: inverse depth q = (theta, phi, rho) of p at
  // the anchor.
  double parameters[3] = {0.0, 0.0, 1.0};
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();

  // The estimate.
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  double e_r = 0.0;  // e_R of eq 19 [m]
  bool initialized = false;
  bool solved_once = false;
  Innovation innovation;

  // Diagnostics.
  int solves = 0;
  int failed_solves = 0;
  int retries = 0;
  int basin_switches = 0;
  long long iterations = 0;
  std::string last_failure;
  double information_condition = 0.0;
  bool rank_deficient = true;
  bool covariance_from_fallback = false;
};

// Every bearing residual of the problem as one Ceres block, in the order of
// ForEachSlot, with its Jacobian by hand: u(theta, phi) of eq 7 and its
// derivatives once per evaluation, then per slot the bearing Jacobian of
// eq 6b-6c (bearing_jacobian.h) by the chain rule through
// d = u + rho (A - X_k). The residuals are BearingResidual's to the bit;
// one block instead of one per bearing saves Ceres' per-block work, and the
// hand-written Jacobian the dual numbers' sines, cosines and arc tangents.
class BatchSmoother::Impl::BearingsCost final : public ceres::CostFunction {
 public:
  explicit BearingsCost(const Impl& m) : m_(m) {
    mutable_parameter_block_sizes()->push_back(3);
  }
  void Resize(int slot_count) { set_num_residuals(2 * slot_count); }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* q = parameters[0];
    const double ct = std::cos(q[0]), st = std::sin(q[0]);
    const double cp = std::cos(q[1]), sp = std::sin(q[1]);
    const Eigen::Vector3d u(ct * cp, st * cp, sp);
    Eigen::Matrix3d dd_dq;  // columns d u / d theta, d u / d phi, A - X_k
    dd_dq.col(0) << -st * cp, ct * cp, 0.0;
    dd_dq.col(1) << -ct * sp, -st * sp, cp;
    double* J = jacobians != nullptr ? jacobians[0] : nullptr;
    // SyncBearingsBlock sized the block for these slots; refuse otherwise
    // rather than write past Ceres' arrays (the solve then fails, counted).
    if (2 * (m_.stored + static_cast<int>(m_.bins.size())) != num_residuals()) {
      return false;
    }
    int k = 0;
    m_.ForEachSlot([&](const Slot& s) {
      const Eigen::Vector3d b = m_.anchor - s.origin;
      const Eigen::Vector3d d(u(0) + q[2] * b(0), u(1) + q[2] * b(1),
                              u(2) + q[2] * b(2));
      WhitenedResidual(s, d, residuals + 2 * k);
      if (J != nullptr) {
        dd_dq.col(2) = b;
        Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>(J + 6 * k) =
            s.inv_sigma * BearingJacobian<double>(d) * dd_dq;
      }
      ++k;
    });
    return true;
  }

 private:
  const Impl& m_;
};

void BatchSmoother::Impl::SyncBearingsBlock() {
  if (per_slot_blocks()) return;
  const int count = stored + static_cast<int>(bins.size());
  if (bearings_id != nullptr) {
    if (bearings_cost->num_residuals() == 2 * count) return;
    problem->RemoveResidualBlock(bearings_id);
  }
  bearings_cost->Resize(count);
  bearings_id =
      problem->AddResidualBlock(bearings_cost.get(), nullptr, parameters);
}

BatchSmoother::Impl::Impl(const EstimatorBeliefs& o,
                          const BatchSmootherOptions& smoother_options)
    : options(o),
      smoother(smoother_options),
      window(std::max(0, smoother_options.window)) {
  QuietCeresLogging();
  BatchSmootherOptions& s = smoother;
  s.cadence = std::max(1, s.cadence);
  s.weight_refresh = std::max(1, s.weight_refresh);
  s.max_iterations = std::max(0, s.max_iterations);

  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = s.max_iterations;
  solver_options.function_tolerance = s.function_tolerance;
  solver_options.parameter_tolerance = 1e-10;
  solver_options.max_solver_time_in_seconds =
      s.max_solve_time > 0.0 ? s.max_solve_time : 1e9;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;

  switch (s.robust_loss) {
    case RobustLoss::kHuber:
      loss = std::make_unique<ceres::HuberLoss>(s.loss_scale);
      break;
    case RobustLoss::kCauchy:
      loss = std::make_unique<ceres::CauchyLoss>(s.loss_scale);
      break;
    case RobustLoss::kNone:
      break;
  }
  // Ceres' AutoDiffCostFunction takes its functor by pointer and owns it.
  prior_cost = std::make_unique<PriorCost>(
      new PriorResidual{&prior_A, &prior_b, &anchor});
  if (!per_slot_blocks()) bearings_cost = std::make_unique<BearingsCost>(*this);
  if (window > 0) {
    // The whole window is allocated once.
    const auto n = static_cast<std::size_t>(window);
    slots.resize(n);
    if (per_slot_blocks()) {
      ids.resize(n, nullptr);
      costs.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        costs.push_back(std::make_unique<BearingCost>(
            new BearingResidual{&slots, i, &anchor}));
      }
    }
    // Bins for 120 s at 50 Hz; a longer flight grows the buffer.
    if (s.history == SmootherHistory::kBinned) {
      const auto bins_reserved =
          static_cast<std::size_t>(6000 / std::max(1, s.bin_size) + 1);
      bins.reserve(bins_reserved);
      if (per_slot_blocks()) bin_costs.reserve(bins_reserved);
    }
  } else {
    // window = 0 keeps every bearing: reserve 60 s at 50 Hz, grow beyond.
    slots.reserve(3000);
    if (per_slot_blocks()) {
      ids.reserve(3000);
      costs.reserve(3000);
    }
  }
}

Eigen::Matrix3d BatchSmoother::Impl::InitialCovarianceAt(
    const Eigen::Vector3d& relative) const {
  // eq 19 mapped through the Jacobian of eq 7.
  return options.CartesianPrior(relative, e_r);
}

void BatchSmoother::Impl::ResetProblem() {
  problem.reset();  // before the cost functions it points to change
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.enable_fast_removal = true;  // the sliding window removes blocks
  problem = std::make_unique<ceres::Problem>(po);
  problem->AddParameterBlock(parameters, 3);
  // rho in [1e-8 m^-1 (1e5 km: at infinity), 1 / min_range].
  problem->SetParameterLowerBound(parameters, 2, kMinInverseRange);
  problem->SetParameterUpperBound(parameters, 2, 1.0 / options.min_range);
  problem->AddResidualBlock(prior_cost.get(), nullptr, parameters);
  bearings_id = nullptr;
  if (window == 0) {
    slots.clear();
    ids.clear();
    costs.clear();
  }
  std::fill(ids.begin(), ids.end(), nullptr);
  bins.clear();
  bin_costs.clear();
  bin_origin_sum.setZero();
  bin_innovation_sum.setZero();
  head = 0;
  stored = 0;
  total = 0;
  updates_since_solve = 0;
  range_info.setZero();
  range_eta.setZero();
  marginal_info.setZero();
  marginal_eta.setZero();
  prior_A.setZero();
  prior_b.setZero();
}

void BatchSmoother::Impl::SetRangePrior(const Eigen::Vector3d& mean,
                                        const Eigen::Matrix3d& covariance) {
  if (!so().use_range_prior) return;
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
  if (llt.info() != Eigen::Success) {
    range_info.setZero();
    range_eta.setZero();
    return;
  }
  range_info = llt.solve(Eigen::Matrix3d::Identity());
  range_info = 0.5 * (range_info + range_info.transpose()).eval();
  range_eta = range_info * mean;
}

void BatchSmoother::Impl::UpdatePriorSquareRoot() {
  // Lambda = V D V^T: A = D^1/2 V^T, b = D^-1/2 V^T eta, so that
  // ||A p - b||^2 = p^T Lambda p - 2 eta^T p + const. eta lies in the range
  // of Lambda; directions with no information get zero rows.
  Eigen::Matrix3d info = range_info;
  Eigen::Vector3d eta = range_eta;
  if (so().history == SmootherHistory::kMarginal) {
    info += marginal_info;
    eta += marginal_eta;
  }
  prior_A.setZero();
  prior_b.setZero();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(info);
  if (eig.info() != Eigen::Success) return;
  const double lambda_max = eig.eigenvalues()(2);
  if (!(lambda_max > 0.0)) return;
  for (int i = 0; i < 3; ++i) {
    const double lambda = eig.eigenvalues()(i);
    if (!(lambda > 1e-14 * lambda_max)) continue;
    const Eigen::Vector3d v = eig.eigenvectors().col(i);
    prior_A.row(i) = std::sqrt(lambda) * v.transpose();
    prior_b(i) = v.dot(eta) / std::sqrt(lambda);
  }
}

double BatchSmoother::Impl::LinearizeSlot(
    Slot& s, const Eigen::Vector3d& point, Eigen::Vector2d* r,
    Eigen::Matrix<double, 2, 3, Eigen::RowMajor>* G) {
  // d r / d p: the bearing Jacobian of the line of sight p - X_k, whitened.
  s.inv_sigma = InvSigma(point, s);
  const Eigen::Vector3d d = point - s.origin;
  WhitenedResidual(s, d, r->data());
  *G = s.inv_sigma * BearingJacobian<double>(d);
  if (!r->allFinite() || !G->allFinite()) return 0.0;  // no information
  if (!loss) return 1.0;
  // Robust weight rho'(s) of the iteratively reweighted normal equations.
  double rho[3];
  loss->Evaluate(r->squaredNorm(), rho);
  return rho[1];
}

void BatchSmoother::Impl::Retire(std::size_t i) {
  switch (so().history) {
    case SmootherHistory::kMarginal: {
      // r(p) ~ r_hat + G (p - p_hat): adds G^T G to Lambda and
      // G^T (G p_hat - r_hat) to eta.
      Eigen::Vector2d r;
      Eigen::Matrix<double, 2, 3, Eigen::RowMajor> G;
      const double w = LinearizeSlot(slots[i], p, &r, &G);
      marginal_info.noalias() += w * G.transpose() * G;
      marginal_eta.noalias() += w * G.transpose() * (G * p - r);
      break;
    }
    case SmootherHistory::kBinned:
      AddToBin(slots[i]);
      break;
    case SmootherHistory::kDropped:
      break;
  }
  if (per_slot_blocks()) {
    problem->RemoveResidualBlock(ids[i]);
    ids[i] = nullptr;
  }
}

void BatchSmoother::Impl::AddToBin(const Slot& s) {
  // A bin of n consecutive bearings becomes one bearing from their mean UAV
  // position X_bar: each bearing's innovation z_k - h(p_hat; X_k) against
  // the estimate p_hat of the moment it joins, averaged, added to
  // h(p_hat; X_bar) (the bearing eq 6b-6c of p_hat - X_bar), with noise
  // sigma / sqrt(n). Exact when p_hat is the truth and the bearings are
  // noise-free; otherwise its error is of second order (the estimate's
  // error times the UAV's displacement within the bin), while averaging
  // the angles themselves would leave the curvature of h across the bin.
  if (bins.empty() || bins.back().count >= so().bin_size) {
    const std::size_t index = bins.size();
    bins.emplace_back();
    bins.back().count = 0.0;
    bin_origin_sum.setZero();
    bin_innovation_sum.setZero();
    if (per_slot_blocks()) {
      bin_costs.push_back(std::make_unique<BearingCost>(
          new BearingResidual{&bins, index, &anchor}));
      problem->AddResidualBlock(bin_costs.back().get(), loss.get(), parameters);
    }
  }
  Slot& bin = bins.back();
  const Eigen::Vector2d h = BearingOf<double>(p - s.origin);
  bin_origin_sum += s.origin;
  bin_innovation_sum +=
      Eigen::Vector2d(WrapAngle(s.azimuth - h(0)), s.elevation - h(1));
  bin.count += 1.0;
  bin.origin = bin_origin_sum / bin.count;
  const Eigen::Vector2d h_bar = BearingOf<double>(p - bin.origin);
  bin.azimuth = WrapAngle(h_bar(0) + bin_innovation_sum(0) / bin.count);
  bin.elevation = h_bar(1) + bin_innovation_sum(1) / bin.count;
  bin.inv_sigma = InvSigma(p, bin);
}

void BatchSmoother::Impl::Append(const Eigen::Vector3d& origin,
                                 const Bearing& bearing) {
  std::size_t i;
  if (window > 0) {
    if (stored == window) {
      Retire(head);
      head = (head + 1) % capacity();
      --stored;
    }
    i = SlotIndex(stored);
  } else {
    i = slots.size();
    slots.emplace_back();
    if (per_slot_blocks()) {
      ids.push_back(nullptr);
      costs.push_back(std::make_unique<BearingCost>(
          new BearingResidual{&slots, i, &anchor}));
    }
  }
  Slot& s = slots[i];
  s.origin = origin;
  s.azimuth = WrapAngle(bearing.azimuth);
  s.elevation = bearing.elevation;
  s.count = 1.0;
  s.inv_sigma = InvSigma(p, s);
  if (per_slot_blocks()) {
    ids[i] = problem->AddResidualBlock(costs[i].get(), loss.get(), parameters);
  }
  ++stored;
  ++total;
  last_origin = origin;
}

std::optional<Eigen::Vector3d> BatchSmoother::Impl::PseudoLinearGuess(
    const Eigen::Vector3d& weights_at) const {
  // docs/NOTES.md §5, weighted ~ 1/(r sigma(r))^2 at the ranges of weights_at
  // (the distance off the line that a bearing error makes, pseudo_linear.h) so
  // that the priors' information adds in the same units.
  PseudoLinearAccumulator acc;
  ForEachSlot([&](const Slot& s) {
    const double r =
        std::max((weights_at - s.origin).norm(), options.min_range);
    const double rs = r * Sigma(weights_at, s);
    const double w_el = s.count / (rs * rs);
    const double c = std::max(std::cos(s.elevation), 1e-3);
    acc.Add(s.origin, {s.azimuth, s.elevation}, w_el / (c * c), w_el);
  });
  acc.AddInformation(range_info, range_eta);
  if (so().history == SmootherHistory::kMarginal) {
    acc.AddInformation(marginal_info, marginal_eta);
  }
  const PseudoLinearSolution pl = acc.Solve(so().min_rank_condition);
  if (pl.rank_deficient || !pl.position.allFinite()) return std::nullopt;
  return pl.position;
}

double BatchSmoother::Impl::NegativeLogLikelihood(
    const Eigen::Vector3d& c) const {
  // -log p(bearings | c) - log prior(c) + const, with sigma(|c - X_k|) and
  // its log-determinant term: a fair comparison of starting points (the
  // solver itself keeps sigma frozen, docs/NOTES.md §5).
  double nll = 0.5 * (prior_A * c - prior_b).squaredNorm();
  ForEachSlot([&](const Slot& stored_slot) {
    Slot s = stored_slot;
    const double sigma = Sigma(c, s);
    s.inv_sigma = std::sqrt(s.count) / sigma;
    double r[2];
    WhitenedResidual<double>(s, c - s.origin, r);
    const double sq = r[0] * r[0] + r[1] * r[1];
    double rho[3] = {sq, 1.0, 0.0};
    if (loss) loss->Evaluate(sq, rho);
    // A bin of n bearings: n log-determinant terms.
    nll += 0.5 * rho[0] + 2.0 * s.count * std::log(sigma);
  });
  return std::isfinite(nll) ? nll : std::numeric_limits<double>::infinity();
}

Eigen::Vector3d BatchSmoother::Impl::InitialGuess() const {
  // Candidates: the current estimate, the pseudo-linear point (with the
  // priors) and points along the newest bearing at ranges 1 m .. 16 km; the
  // one of least negative log-likelihood starts the solve. The pseudo-linear
  // point alone is not enough: with a short baseline and large noise it is
  // biased towards the UAV track (the measured lines fan out from there).
  Eigen::Vector3d best = p;
  double best_nll = NegativeLogLikelihood(p);
  auto consider = [&](const Eigen::Vector3d& c) {
    if (!c.allFinite() || !((c - last_origin).norm() >= options.min_range)) {
      return;
    }
    const double nll = NegativeLogLikelihood(c);
    if (nll < best_nll) {
      best = c;
      best_nll = nll;
    }
  };
  if (const auto pl = PseudoLinearGuess(p)) consider(*pl);
  const Slot& newest = slots[SlotIndex(stored - 1)];
  const Eigen::Vector3d u =
      SphericalToCartesian<double>({1.0, newest.azimuth, newest.elevation});
  for (double r = 1.0; r <= 16384.0; r *= 2.0) {
    consider(newest.origin + std::max(r, 2.0 * options.min_range) * u);
  }
  return best;
}

Status BatchSmoother::Impl::Fail(std::string reason) {
  ++failed_solves;
  last_failure = std::move(reason);
  return Status::Error(FailureCode::kSolver, last_failure);
}

Status BatchSmoother::Impl::RunPasses(Eigen::Vector3d* x, std::string* reason) {
  anchor = last_origin;
  for (int pass = 0; pass < so().weight_refresh; ++pass) {
    // sigma_k frozen at this pass's starting estimate (docs/NOTES.md §5). After
    // the first pass, a refresh that changes no sigma_k by more than
    // kWeightRefreshTolerance would re-solve the same problem: stop.
    double change = 0.0;
    ForEachSlot([&](Slot& s) {
      const double inv_sigma = InvSigma(*x, s);
      change = std::max(change, std::abs(inv_sigma / s.inv_sigma - 1.0));
      s.inv_sigma = inv_sigma;
    });
    if (pass > 0 && change < kWeightRefreshTolerance) break;
    // Inverse depth of the starting point at the anchor, rho kept feasible.
    const Eigen::Vector3d start = CartesianToSpherical<double>(*x - anchor);
    parameters[0] = start(1);
    parameters[1] = start(2);
    parameters[2] =
        std::clamp(1.0 / start(0), kMinInverseRange, 1.0 / options.min_range);
    SyncBearingsBlock();
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, problem.get(), &summary);
    iterations += static_cast<long long>(summary.iterations.size());
    if (summary.termination_type != ceres::CONVERGENCE) {
      *reason =
          fmt::format("pass {} {}: {}", pass + 1,
                      ceres::TerminationTypeToString(summary.termination_type),
                      summary.message);
      return Status::Error(FailureCode::kSolver, *reason);
    }
    *x = anchor + SphericalToCartesian<double>(
                      {1.0 / parameters[2], parameters[0], parameters[1]});
    if (!x->allFinite()) {
      *reason = "non-finite solution";
      return Status::Error(FailureCode::kSolver, *reason);
    }
  }
  return Status::Ok();
}

Status BatchSmoother::Impl::Solve() {
  if (!initialized) return NotInitialized("batch_smoother");
  ++solves;
  updates_since_solve = 0;
  UpdatePriorSquareRoot();
  // Warm start from the last estimate; the first solve, and a retry when the
  // warm start does not converge (e.g. it sat in a wrong basin found from
  // few early bearings), start from the best of InitialGuess's candidates.
  Eigen::Vector3d x = solved_once ? p : InitialGuess();
  std::string reason;
  bool ok = RunPasses(&x, &reason).ok();
  if (!ok && solved_once) {
    x = InitialGuess();
    if (x != p) {
      ++retries;
      ok = RunPasses(&x, &reason).ok();
    }
  }
  if (!ok) {
    return Fail(fmt::format("batch_smoother: solve {} {}", solves, reason));
  }
  if (so().basin_check > 0 && solves % so().basin_check == 0) {
    // Range hypotheses: the near and the far end of the range valley along
    // the newest line of sight, each solved; the least negative
    // log-likelihood wins.
    double best = NegativeLogLikelihood(x);
    const Eigen::Vector3d found = x;
    for (const double factor : {0.5, 2.0}) {
      Eigen::Vector3d y = last_origin + factor * (found - last_origin);
      std::string ignored;
      if (!RunPasses(&y, &ignored).ok() ||
          !((y - last_origin).norm() >= options.min_range)) {
        continue;
      }
      const double nll = NegativeLogLikelihood(y);
      if (nll < best - 1e-9 * std::abs(best)) {
        best = nll;
        x = y;
      }
    }
    if (x != found) ++basin_switches;
  }
  const double range = (x - last_origin).norm();
  if (!(range >= options.min_range)) {
    return Fail(
        fmt::format("batch_smoother: solve {} range {} m below min_range {} m",
                    solves, FormatReal(range), FormatReal(options.min_range)));
  }
  p = x;
  solved_once = true;
  UpdateCovariance();
  return Status::Ok();
}

void BatchSmoother::Impl::UpdateCovariance() {
  // (J^T W J)^-1 at the solution, W from sigma(|p - X_k|) (refreshed here,
  // and the frozen sigma of the next solve).
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  if (so().history == SmootherHistory::kMarginal) info = marginal_info;
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 3, Eigen::RowMajor> G;
  ForEachSlot([&](Slot& s) {
    const double w = LinearizeSlot(s, p, &r, &G);
    info.noalias() += w * G.transpose() * G;
  });
  information_condition = Condition(info);
  rank_deficient = !(information_condition >= so().min_rank_condition);
  Eigen::Matrix3d total_info = info + range_info;
  covariance_from_fallback = false;
  if (!(Condition(total_info) >= so().min_rank_condition)) {
    // Unobservable without a prior: the weak direction gets eq 19's
    // uncertainty instead of the inverse of a singular matrix.
    const Eigen::LLT<Eigen::Matrix3d> p0(InitialCovarianceAt(p - last_origin));
    if (p0.info() == Eigen::Success) {
      total_info += p0.solve(Eigen::Matrix3d::Identity());
      covariance_from_fallback = true;
    }
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(total_info);
  if (llt.info() != Eigen::Success) return;  // keep the last covariance
  const Eigen::Matrix3d cov = llt.solve(Eigen::Matrix3d::Identity());
  if (!cov.allFinite()) return;
  P = 0.5 * (cov + cov.transpose());
}

BatchSmoother::BatchSmoother(const EstimatorBeliefs& options,
                             const BatchSmootherOptions& smoother)
    : impl_(std::make_unique<Impl>(options, smoother)) {}

BatchSmoother::~BatchSmoother() = default;

Status BatchSmoother::Initialize(const UavState& uav, const Bearing& first,
                                 double range_guess) {
  Impl& m = *impl_;
  if (!uav.position.allFinite() || !std::isfinite(first.azimuth) ||
      !std::isfinite(first.elevation)) {
    return NonFinite("batch_smoother", "first bearing");
  }
  if (Status s =
          CheckRangeGuess("batch_smoother", range_guess, m.options.min_range);
      !s.ok())
    return s;
  m.ResetProblem();
  // eq 18 in F_I: the range guess along the first line of sight.
  const Eigen::Vector3d relative = SphericalToCartesian<double>(
      {range_guess, WrapAngle(first.azimuth), first.elevation});
  m.e_r = m.options.RangeScale(range_guess);
  m.p = uav.position + relative;
  m.P = m.InitialCovarianceAt(relative);  // eq 19 in F_I
  m.SetRangePrior(m.p, m.P);
  m.initialized = true;
  m.solved_once = false;
  m.innovation = {};
  m.solves = 0;
  m.failed_solves = 0;
  m.retries = 0;
  m.basin_switches = 0;
  m.iterations = 0;
  m.last_failure.clear();
  m.information_condition = 0.0;
  m.rank_deficient = true;
  m.covariance_from_fallback = false;
  m.Append(uav.position, first);
  return Status::Ok();
}

Status BatchSmoother::Predict(const UavMotion& /*motion*/) {
  if (!impl_->initialized) {
    return NotInitialized("batch_smoother");
  }
  return Status::Ok();
}

Status BatchSmoother::Update(const UavState& uav, const Bearing& measurement) {
  Impl& m = *impl_;
  if (!m.initialized) return NotInitialized("batch_smoother");
  if (!uav.position.allFinite() || !std::isfinite(measurement.azimuth) ||
      !std::isfinite(measurement.elevation)) {
    return NonFinite("batch_smoother", "measurement");
  }
  // The bearing against the estimate before it is stored (for NIS).
  const Eigen::Vector3d d = m.p - uav.position;
  const Eigen::Vector2d h = BearingOf<double>(d);
  const Eigen::Matrix<double, 2, 3> H = BearingJacobian<double>(d);
  const double sigma = BearingNoiseSigma(
      d.norm(), m.options.m0, m.options.delta, m.options.width_of_view_rad());
  m.innovation.nu = {WrapAngle(measurement.azimuth - h(0)),
                     measurement.elevation - h(1)};
  m.innovation.S =
      H * m.P * H.transpose() + Eigen::Matrix2d::Identity() * (sigma * sigma);
  m.innovation.valid = d.head<2>().norm() > 0.0;
  m.innovation.applied = false;
  m.Append(uav.position, measurement);
  if (++m.updates_since_solve >= m.so().cadence) {
    // A failed solve is counted and the last good estimate kept; there is
    // always an estimate after Initialize, so the update succeeds.
    m.innovation.applied = m.Solve().ok();
  }
  return Status::Ok();
}

Status BatchSmoother::Reinitialize(const UavState& uav,
                                   const Eigen::Vector3d& inertial_point) {
  Impl& m = *impl_;
  if (!m.initialized) return NotInitialized("batch_smoother");
  if (!inertial_point.allFinite()) {
    return NonFinite("batch_smoother", "re-initialisation point");
  }
  const Eigen::Vector3d relative = inertial_point - uav.position;
  if (Status s = CheckReinitializationRange("batch_smoother", relative.norm(),
                                            m.options.min_range);
      !s.ok()) {
    return s;
  }
  m.p = inertial_point;
  m.P = m.InitialCovarianceAt(relative);  // Step 6: eq 19, e_R of Initialize
  m.SetRangePrior(m.p, m.P);
  m.solved_once = true;  // warm start from the point
  return Status::Ok();
}

Status BatchSmoother::Solve() { return impl_->Solve(); }

Eigen::Vector3d BatchSmoother::InertialPosition(const UavState& /*uav*/) const {
  return impl_->p;
}

Eigen::Matrix3d BatchSmoother::InertialCovariance(
    const UavState& /*uav*/) const {
  return impl_->P;
}

NativeEstimate BatchSmoother::Native() const { return {impl_->p, impl_->P}; }

Eigen::Vector3d BatchSmoother::NativeOf(const UavState& /*uav*/,
                                        const Eigen::Vector3d& object) const {
  return object;
}

const Innovation& BatchSmoother::LastInnovation() const {
  return impl_->innovation;
}

int BatchSmoother::solves() const { return impl_->solves; }
int BatchSmoother::failed_solves() const { return impl_->failed_solves; }
int BatchSmoother::retries() const { return impl_->retries; }
int BatchSmoother::basin_switches() const { return impl_->basin_switches; }
long long BatchSmoother::iterations() const { return impl_->iterations; }
const std::string& BatchSmoother::last_failure() const {
  return impl_->last_failure;
}
int BatchSmoother::stored_bearings() const { return impl_->stored; }
long long BatchSmoother::total_bearings() const { return impl_->total; }
double BatchSmoother::information_condition() const {
  return impl_->information_condition;
}
bool BatchSmoother::rank_deficient() const { return impl_->rank_deficient; }
bool BatchSmoother::covariance_from_fallback() const {
  return impl_->covariance_from_fallback;
}

}  // namespace avoidlab
