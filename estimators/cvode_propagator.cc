#include "avoidlab/estimators/cvode_propagator.h"

// SUNDIALS 6.4 stays inside this file and the vector kernels it installs
// (cvode_vector_kernels.cc): docs/design.md, Third-party libraries.
#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include "avoidlab/estimators/cvode_vector_kernels.h"
#include "avoidlab/estimators/relative_coordinates.h"

namespace avoidlab {

void CvodeOptions::DescribeFields(FieldVisitor& v) {
  EnumMember(v, "method", kCvodeMethodNames,
             "Linear multistep family: adams (non-stiff, the default) or "
             "bdf.",
             method);
  EnumMember(v, "nonlinear_solver", kCvodeNonlinearSolverNames,
             "Corrector iteration: fixed_point (no linear solver) or newton "
             "(analytic Jacobian of the joint eq 22-23 system, dense linear "
             "solver).",
             nonlinear_solver);
  v.Real({"rtol", Open(0.0, 1.0), "",
          "Relative tolerance; the error scale of P_ij is "
          "sqrt(|P_ii P_jj|), of the range |r|, of the angles 1 rad."},
         rtol);
  v.Real({"atol", NonNegative(), "",
          "Absolute tolerance added to rtol times each component's scale "
          "(in the component's units)."},
         atol);
  v.Real({"initial_step", NonNegative(), "s",
          "First step of each interval (capped at the interval); 0 lets "
          "CVODE estimate it at every restart."},
         initial_step);
  v.Boolean({"reuse_step",
             "Start each interval after the first with the order-1 step "
             "CVODE proposed after the first step of the previous interval, "
             "instead of initial_step."},
            reuse_step);
  IntegerMember(v,
                {"first_step_reuse", 0, 1000,
                 "Restarts between two first-step estimates of CVODE (with "
                 "initial_step = 0 and reuse_step off); the restarts in "
                 "between start with first_step_factor times the latest "
                 "estimate. 0 = estimate at every restart."},
                first_step_reuse);
  v.Real({"first_step_factor", OpenClosed(0.0, 1.0), "",
          "Factor on the latest first-step estimate for the restarts that "
          "reuse it (a margin for the dynamics speeding up since)."},
         first_step_factor);
  v.Boolean({"freeze_error_weights",
             "Compute the error weights once per interval from its starting "
             "state, again only if |r| or a diagonal entry of P moves by "
             "more than 2x within it, instead of at every internal step."},
            freeze_error_weights);
  IntegerMember(v,
                {"max_order", 0, 12,
                 "Largest method order; 0 = method default (adams 12, bdf "
                 "5); capped at the method's maximum."},
                max_order);
  IntegerMember(v,
                {"max_steps", 1, 100000,
                 "Internal steps per prediction interval before "
                 "CV_TOO_MUCH_WORK."},
                max_steps);
  EnumMember(v, "covariance", kCvodeCovarianceNames,
             "Integrated entries of P: symmetric (6 unique) or full (9, "
             "symmetrised after each interval).",
             covariance);
  v.Real({"nonlinear_convergence_coef", OpenClosed(0.0, 1.0), "",
          "Safety factor of the corrector's convergence test against the "
          "local error test (CVodeSetNonlinConvCoef; CVODE's own default "
          "is 0.1)."},
         nonlinear_convergence_coef);
  v.Boolean({"continue_unchanged",
             "Keep integrating without CVodeReInit when an interval starts "
             "exactly where the previous one ended (no measurement update "
             "in between, same Q, UAV motion continuing)."},
            continue_unchanged);
  v.Boolean({"fast_vector_kernels",
             "Run CVODE's vector operations through loops unrolled for the "
             "9- and 12-vectors instead of SUNDIALS' serial N_Vector "
             "kernels (a quarter fewer instructions per EKF step; equal up "
             "to rounding, not bit for bit: the golden runs use them)."},
            fast_vector_kernels);
}

namespace {

// ---------------------------------------------------------------------------
// Layout of y = (r, theta, phi, P) and the joint system of eq 22-23.

constexpr std::array<std::array<int, 2>, 6> kSymmetricEntries = {
    {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}};

int CovarianceSize(CvodeCovariance kind) {
  return kind == CvodeCovariance::kSymmetric ? 6 : 9;
}

// Row and column of storage entry s.
std::array<int, 2> Entry(CvodeCovariance kind, int s) {
  if (kind == CvodeCovariance::kSymmetric) return kSymmetricEntries[s];
  return {s / 3, s % 3};
}

void PackCovariance(CvodeCovariance kind, const Eigen::Matrix3d& P, double* p) {
  const int n = CovarianceSize(kind);
  for (int s = 0; s < n; ++s) {
    const auto [i, j] = Entry(kind, s);
    p[s] = P(i, j);
  }
}

Eigen::Matrix3d UnpackCovariance(CvodeCovariance kind, const double* p) {
  Eigen::Matrix3d P;
  if (kind == CvodeCovariance::kSymmetric) {
    P << p[0], p[1], p[2],  //
        p[1], p[3], p[4],   //
        p[2], p[4], p[5];
  } else {
    P << p[0], p[1], p[2],  //
        p[3], p[4], p[5],   //
        p[6], p[7], p[8];
  }
  return P;
}

// x' = f(x, v_rel) (eq 22) and P' = A P + P A^T + Q_c (eq 23).
// Returns false when the state is outside the model's domain.
bool JointRhs(CvodeCovariance kind, RelativeCoordinates coordinates,
              const double* y, const Eigen::Vector3d& v_rel,
              const Eigen::Matrix3d& Q_c, double* y_dot) {
  const Eigen::Vector3d x(y[0], y[1], y[2]);
  if (!InModelDomain(coordinates, x)) return false;
  const Eigen::Matrix3d P = UnpackCovariance(kind, y + 3);
  const Eigen::Matrix3d A = RelativeDynamicsJacobian(coordinates, x, v_rel);
  // Spherical: eq 8-10 from the entries of A (docs/NOTES.md §5: A21 = -f2/r,
  // A31 = -f3/r and A33 = -f1/r), which saves the model's second set of sines
  // and cosines; inverse depth: theta' and phi' are A13 and A23, and
  // rho' = rho A33 / 2. The tests check both against the models.
  const Eigen::Vector3d x_dot =
      coordinates == RelativeCoordinates::kSpherical
          ? Eigen::Vector3d(-x(0) * A(2, 2), -x(0) * A(1, 0), -x(0) * A(2, 0))
          : Eigen::Vector3d(x(2) * A(0, 2), x(2) * A(1, 2),
                            0.5 * x(2) * A(2, 2));
  Eigen::Matrix3d P_dot;
  P_dot.noalias() = A * P;
  P_dot += P_dot.transpose().eval() + Q_c;
  y_dot[0] = x_dot(0);
  y_dot[1] = x_dot(1);
  y_dot[2] = x_dot(2);
  PackCovariance(kind, P_dot, y_dot + 3);
  return x_dot.allFinite() && P_dot.allFinite();
}

// ---------------------------------------------------------------------------
// Second derivatives of eq 11 for the Newton Jacobian: forward-mode dual
// numbers over the three state components, nested once, pushed through the
// templated model (written once, spherical_model.h).

template <class T>
struct Dual {
  T v{};
  std::array<T, 3> d{};
};

template <class T>
Dual<T> operator+(const Dual<T>& a, const Dual<T>& b) {
  Dual<T> r;
  r.v = a.v + b.v;
  for (int k = 0; k < 3; ++k) r.d[k] = a.d[k] + b.d[k];
  return r;
}
template <class T>
Dual<T> operator-(const Dual<T>& a, const Dual<T>& b) {
  Dual<T> r;
  r.v = a.v - b.v;
  for (int k = 0; k < 3; ++k) r.d[k] = a.d[k] - b.d[k];
  return r;
}
template <class T>
Dual<T> operator-(const Dual<T>& a) {
  Dual<T> r;
  r.v = -a.v;
  for (int k = 0; k < 3; ++k) r.d[k] = -a.d[k];
  return r;
}
template <class T>
Dual<T> operator*(const Dual<T>& a, const Dual<T>& b) {
  Dual<T> r;
  r.v = a.v * b.v;
  for (int k = 0; k < 3; ++k) r.d[k] = a.d[k] * b.v + a.v * b.d[k];
  return r;
}
template <class T>
Dual<T> operator/(const Dual<T>& a, const Dual<T>& b) {
  Dual<T> r;
  r.v = a.v / b.v;
  for (int k = 0; k < 3; ++k) r.d[k] = (a.d[k] - r.v * b.d[k]) / b.v;
  return r;
}
template <class T>
Dual<T> sin(const Dual<T>& a) {
  using std::cos;
  using std::sin;
  Dual<T> r;
  r.v = sin(a.v);
  const T c = cos(a.v);
  for (int k = 0; k < 3; ++k) r.d[k] = c * a.d[k];
  return r;
}
template <class T>
Dual<T> cos(const Dual<T>& a) {
  using std::cos;
  using std::sin;
  Dual<T> r;
  r.v = cos(a.v);
  const T s = sin(a.v);
  for (int k = 0; k < 3; ++k) r.d[k] = -(s * a.d[k]);
  return r;
}

}  // namespace
}  // namespace avoidlab

namespace Eigen {
template <class T>
struct NumTraits<avoidlab::Dual<T>> {
  using Real = avoidlab::Dual<T>;
  using NonInteger = avoidlab::Dual<T>;
  using Nested = avoidlab::Dual<T>;
  using Literal = avoidlab::Dual<T>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};
}  // namespace Eigen

namespace avoidlab {
namespace {

// A = df/dx and dA/dx_k of eq 11 (or its inverse-depth form) at (x, v_rel).
void ModelDerivatives(RelativeCoordinates coordinates, const Eigen::Vector3d& x,
                      const Eigen::Vector3d& v_rel, Eigen::Matrix3d& A,
                      std::array<Eigen::Matrix3d, 3>& dA) {
  using D1 = Dual<double>;
  using D2 = Dual<D1>;
  Vector3<D2> xd, vd;
  for (int j = 0; j < 3; ++j) {
    xd(j).v.v = x(j);
    xd(j).v.d[j] = 1.0;    // inner seed: d/dx_j
    xd(j).d[j].v = 1.0;    // outer seed: d/dx_j
    vd(j).v.v = v_rel(j);  // constants
  }
  const Vector3<D2> f = RelativeDynamics<D2>(coordinates, xd, vd);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      A(i, j) = f(i).v.d[j];
      for (int k = 0; k < 3; ++k) dA[k](i, j) = f(i).d[k].d[j];
    }
  }
}

// d(y')/dy of the joint system, column major into J (n x n).
void JointJacobian(CvodeCovariance kind, RelativeCoordinates coordinates,
                   const double* y, const Eigen::Vector3d& v_rel, double* J,
                   int n) {
  const Eigen::Vector3d x(y[0], y[1], y[2]);
  const Eigen::Matrix3d P = UnpackCovariance(kind, y + 3);
  Eigen::Matrix3d A;
  std::array<Eigen::Matrix3d, 3> dA;
  ModelDerivatives(coordinates, x, v_rel, A, dA);
  std::fill(J, J + n * n, 0.0);
  auto column = [&](int c) { return J + static_cast<std::ptrdiff_t>(c) * n; };
  // dx'/dx = A; dx'/dP = 0.
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) column(c)[r] = A(r, c);
  }
  // dP'/dx_k = dA_k P + P dA_k^T.
  for (int k = 0; k < 3; ++k) {
    Eigen::Matrix3d M = dA[k] * P;
    M += M.transpose().eval();
    PackCovariance(kind, M, column(k) + 3);
  }
  // dP'/dP_s = A E_s + (A E_s)^T, E_s the storage entry's basis matrix.
  const int m = CovarianceSize(kind);
  for (int s = 0; s < m; ++s) {
    const auto [i, j] = Entry(kind, s);
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    E(i, j) = 1.0;
    if (kind == CvodeCovariance::kSymmetric) E(j, i) = 1.0;
    // As JointRhs evaluates eq 23: A P + (A P)^T.
    Eigen::Matrix3d M = A * E;
    M += M.transpose().eval();
    PackCovariance(kind, M, column(3 + s) + 3);
  }
}

// ---------------------------------------------------------------------------
// RAII owners of the SUNDIALS objects.

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};

using ContextPtr =
    std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr =
    std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;
using NonlinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>,
                    NonlinearSolverDeleter>;
using MatrixPtr =
    std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>,
                                        LinearSolverDeleter>;

// CVODE's symbolic name of a return flag (the returned string is malloc'ed).
std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string result = name ? name : "CV_UNKNOWN";
  std::free(name);
  return result;
}

}  // namespace

// ---------------------------------------------------------------------------

struct CvodePropagator::Impl {
  CvodeOptions options;
  CvodeCovariance kind = CvodeCovariance::kSymmetric;
  RelativeCoordinates coordinates = RelativeCoordinates::kSpherical;
  int n = 9;  // length of y
  Status construction;

  // Declaration order = reverse destruction order: the integrator goes
  // first, the context last.
  ContextPtr context;
  VectorPtr y;
  NonlinearSolverPtr fixed_point;
  MatrixPtr jacobian;
  LinearSolverPtr linear_solver;
  CvodePtr cvode;

  // The interval being integrated, read by the callbacks:
  // v_rel(t) = -(V0 + a (t - t0)) (eq 2).
  Eigen::Vector3d V0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double t0 = 0.0;
  Eigen::Matrix3d Q_c = Eigen::Matrix3d::Zero();

  // Where the previous interval ended, for continue_unchanged and
  // reuse_step.
  bool have_last = false;
  bool have_step = false;
  double next_step = 0.0;
  double t_now = 0.0;
  Eigen::Vector3d last_x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d last_P = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d last_Q = Eigen::Matrix3d::Zero();
  Eigen::Vector3d last_V_end = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_a = Eigen::Vector3d::Zero();
  long long steps_before = 0;  // CVODE's step counter at interval start

  // first_step_reuse: CVODE's latest first-step estimate, and the
  // restarts since it.
  bool estimating_first_step = false;
  bool have_first_step = false;
  double first_step = 0.0;
  int restarts_since_estimate = 0;

  // freeze_error_weights: the weights in use (n <= 12) and the scales
  // they were computed from (|depth|, |P_00|, |P_11|, |P_22|).
  std::array<double, 12> frozen_weights{};
  std::array<double, 4> frozen_scales{};
  bool frozen_weights_valid = false;

  std::string error_message;  // last CVODE error text (allocates on error)
  Stats stats;

  Eigen::Vector3d RelativeVelocity(double t) const {
    return -(V0 + a * (t - t0));
  }

  static int Rhs(sunrealtype t, N_Vector y, N_Vector y_dot, void* data) {
    Impl& self = *static_cast<Impl*>(data);
    ++self.stats.rhs_evaluations;
    // A recoverable failure (1) lets CVODE retry with a smaller step.
    return JointRhs(self.kind, self.coordinates, N_VGetArrayPointer(y),
                    self.RelativeVelocity(t), self.Q_c,
                    N_VGetArrayPointer(y_dot))
               ? 0
               : 1;
  }

  static int Jacobian(sunrealtype t, N_Vector y, N_Vector /*f*/, SUNMatrix J,
                      void* data, N_Vector, N_Vector, N_Vector) {
    Impl& self = *static_cast<Impl*>(data);
    const double* yp = N_VGetArrayPointer(y);
    if (!InModelDomain(self.coordinates, Eigen::Vector3d(yp[0], yp[1], yp[2])))
      return 1;
    JointJacobian(self.kind, self.coordinates, yp, self.RelativeVelocity(t),
                  SUNDenseMatrix_Data(J), self.n);
    return 0;
  }

  // |depth| and the diagonal of P: what the error scales are made of.
  std::array<double, 4> Scales(const double* yp) const {
    const double* p = yp + 3;
    const bool symmetric = kind == CvodeCovariance::kSymmetric;
    return {std::abs(yp[LayoutOf(coordinates).depth]), std::abs(p[0]),
            std::abs(symmetric ? p[3] : p[4]),
            std::abs(symmetric ? p[5] : p[8])};
  }

  // With freeze_error_weights: whether the weights computed at the
  // interval's start still hold, i.e. no scale has moved by more than a
  // factor of 2 since (it moves by well under 1 % in a 0.02 s interval,
  // by orders of magnitude when the trajectory grazes the estimate).
  bool FrozenWeightsHold(const double* yp) const {
    if (!frozen_weights_valid) return false;
    const std::array<double, 4> now = Scales(yp);
    for (int i = 0; i < 4; ++i) {
      if (!(now[i] <= 2.0 * frozen_scales[i] &&
            frozen_scales[i] <= 2.0 * now[i])) {
        return false;
      }
    }
    return true;
  }

  // Error weights 1 / (rtol s_i + atol), scales s_i of CvodeOptions::rtol;
  // with freeze_error_weights, recomputed only when FrozenWeightsHold fails.
  static int ErrorWeights(N_Vector y, N_Vector ewt, void* data) {
    Impl& self = *static_cast<Impl*>(data);
    double* w = N_VGetArrayPointer(ewt);
    const double* yp = N_VGetArrayPointer(y);
    if (self.FrozenWeightsHold(yp)) {
      std::copy_n(self.frozen_weights.begin(), self.n, w);
      return 0;
    }
    const double rtol = self.options.rtol, atol = self.options.atol;
    const CoordinateLayout layout = LayoutOf(self.coordinates);
    w[layout.depth] = 1.0 / (rtol * std::abs(yp[layout.depth]) + atol);
    w[layout.azimuth] = w[layout.elevation] = 1.0 / (rtol + atol);
    const double* p = yp + 3;
    const std::array<double, 3> diag =
        self.kind == CvodeCovariance::kSymmetric
            ? std::array<double, 3>{std::abs(p[0]), std::abs(p[3]),
                                    std::abs(p[5])}
            : std::array<double, 3>{std::abs(p[0]), std::abs(p[4]),
                                    std::abs(p[8])};
    const int m = CovarianceSize(self.kind);
    for (int s = 0; s < m; ++s) {
      const auto [i, j] = Entry(self.kind, s);
      w[3 + s] = 1.0 / (rtol * std::sqrt(diag[i] * diag[j]) + atol);
    }
    for (int i = 0; i < self.n; ++i) {
      if (!(w[i] > 0.0) || !std::isfinite(w[i])) return -1;
    }
    if (self.options.freeze_error_weights) {
      std::copy_n(w, self.n, self.frozen_weights.begin());
      self.frozen_scales = self.Scales(yp);
      self.frozen_weights_valid = true;
    }
    return 0;
  }

  static void ErrorHandler(int error_code, const char* /*module*/,
                           const char* function, char* message, void* data) {
    if (error_code == CV_WARNING) return;  // e.g. t + h == t, not fatal
    Impl& self = *static_cast<Impl*>(data);
    self.error_message = fmt::format("{}: {}", function, message);
  }

  Status Setup();
  Status Fail(const char* call, int flag, double t_start);
  Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q,
                   Eigen::Vector3d& x, Eigen::Matrix3d& P);
};

Status CvodePropagator::Impl::Fail(const char* call, int flag, double t_start) {
  double t = t_start;
  if (cvode) CVodeGetCurrentTime(cvode.get(), &t);
  have_last = false;  // the next interval restarts
  std::string reason = fmt::format("cvode: {} at t={} s into the interval",
                                   FlagName(flag), FormatReal(t - t_start));
  if (call) reason += fmt::format(" ({})", call);
  if (!error_message.empty()) reason += ": " + error_message;
  error_message.clear();
  return Status::Error(FailureCode::kPropagator, std::move(reason));
}

Status CvodePropagator::Impl::Setup() {
  kind = options.covariance;
  n = 3 + CovarianceSize(kind);
  if (Status s = options.Validate(); !s.ok()) return s;
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0 || ctx == nullptr) {
    return Status::Error(FailureCode::kPropagator,
                         "cvode: SUNContext_Create failed");
  }
  context.reset(ctx);
  y.reset(N_VNew_Serial(n, ctx));
  if (!y)
    return Status::Error(FailureCode::kPropagator,
                         "cvode: N_VNew_Serial failed");
  if (options.fast_vector_kernels) UseFastVectorKernels(y.get());
  N_VConst(1.0, y.get());
  const int lmm = options.method == CvodeMethod::kAdams ? CV_ADAMS : CV_BDF;
  cvode.reset(CVodeCreate(lmm, ctx));
  if (!cvode)
    return Status::Error(FailureCode::kPropagator, "cvode: CVodeCreate failed");
  void* mem = cvode.get();
  int flag = CVodeSetErrHandlerFn(mem, &Impl::ErrorHandler, this);
  if (flag == CV_SUCCESS) flag = CVodeInit(mem, &Impl::Rhs, 0.0, y.get());
  if (flag != CV_SUCCESS) return Fail("CVodeInit", flag, 0.0);
  flag = CVodeSetUserData(mem, this);
  if (flag == CV_SUCCESS) flag = CVodeWFtolerances(mem, &Impl::ErrorWeights);
  if (flag == CV_SUCCESS) flag = CVodeSetMaxNumSteps(mem, options.max_steps);
  if (flag == CV_SUCCESS && options.max_order > 0) {
    const int cap = options.method == CvodeMethod::kAdams ? 12 : 5;
    flag = CVodeSetMaxOrd(mem, std::min(options.max_order, cap));
  }
  if (flag == CV_SUCCESS) {
    flag = CVodeSetNonlinConvCoef(mem, options.nonlinear_convergence_coef);
  }
  if (flag != CV_SUCCESS) return Fail("CVode options", flag, 0.0);
  if (options.nonlinear_solver == CvodeNonlinearSolver::kFixedPoint) {
    fixed_point.reset(SUNNonlinSol_FixedPoint(y.get(), 0, ctx));
    if (!fixed_point) {
      return Status::Error(FailureCode::kPropagator,
                           "cvode: SUNNonlinSol_FixedPoint failed");
    }
    flag = CVodeSetNonlinearSolver(mem, fixed_point.get());
    if (flag != CV_SUCCESS) return Fail("CVodeSetNonlinearSolver", flag, 0.0);
  } else {
    // CVodeInit attached CVODE's own Newton solver; give it a dense linear
    // solver and the analytic Jacobian.
    jacobian.reset(SUNDenseMatrix(n, n, ctx));
    if (!jacobian)
      return Status::Error(FailureCode::kPropagator,
                           "cvode: SUNDenseMatrix failed");
    linear_solver.reset(SUNLinSol_Dense(y.get(), jacobian.get(), ctx));
    if (!linear_solver)
      return Status::Error(FailureCode::kPropagator,
                           "cvode: SUNLinSol_Dense failed");
    flag = CVodeSetLinearSolver(mem, linear_solver.get(), jacobian.get());
    if (flag == CV_SUCCESS) flag = CVodeSetJacFn(mem, &Impl::Jacobian);
    if (flag != CV_SUCCESS) return Fail("CVodeSetLinearSolver", flag, 0.0);
  }
  return Status::Ok();
}

Status CvodePropagator::Impl::Propagate(const UavMotion& motion,
                                        const Eigen::Matrix3d& Q,
                                        Eigen::Vector3d& x,
                                        Eigen::Matrix3d& P) {
  if (!construction.ok()) return construction;
  const double dt = motion.dt;
  if (!(dt >= 0.0) || !std::isfinite(dt)) {
    return Status::Error(
        FailureCode::kPropagator,
        fmt::format("cvode: invalid interval dt={}", FormatReal(dt)));
  }
  if (dt == 0.0) {
    P = 0.5 * (P + P.transpose()).eval();
    return Status::Ok();
  }
  ++stats.intervals;
  // Continue without restart only if nothing changed since the last
  // interval ended: no measurement update, same Q, the UAV's velocity
  // model V0 + a tau carrying on.
  const bool carry_on =
      options.continue_unchanged && have_last && x == last_x && P == last_P &&
      Q == last_Q && motion.acceleration == last_a &&
      (motion.start.velocity - last_V_end).cwiseAbs().maxCoeff() <=
          1e-12 * (1.0 + last_V_end.cwiseAbs().maxCoeff());
  frozen_weights_valid = false;
  void* mem = cvode.get();
  double t_start = 0.0;
  int flag = CV_SUCCESS;
  if (carry_on) {
    t_start = t_now;
  } else {
    double* yp = N_VGetArrayPointer(y.get());
    yp[0] = x(0);
    yp[1] = x(1);
    yp[2] = x(2);
    PackCovariance(kind, P, yp + 3);
    flag = CVodeReInit(mem, 0.0, y.get());
    if (flag != CV_SUCCESS) return Fail("CVodeReInit", flag, 0.0);
    // Every restart is at order 1; h = 0 lets CVODE estimate the first
    // step.
    double h = options.initial_step;
    estimating_first_step = false;
    if (options.reuse_step) {
      if (have_step) h = next_step;
    } else if (h == 0.0 && options.first_step_reuse > 0) {
      if (have_first_step &&
          restarts_since_estimate < options.first_step_reuse) {
        h = options.first_step_factor * first_step;
        ++restarts_since_estimate;
      } else {
        estimating_first_step = true;
      }
    }
    flag = CVodeSetInitStep(mem, std::min(h, dt));
    if (flag != CV_SUCCESS) return Fail("CVodeSetInitStep", flag, 0.0);
    steps_before = 0;
    ++stats.reinits;
  }
  V0 = motion.start.velocity;
  a = motion.acceleration;
  t0 = t_start;
  Q_c = Q;
  const double t_end = t_start + dt;
  flag = CVodeSetStopTime(mem, t_end);
  if (flag != CV_SUCCESS) return Fail("CVodeSetStopTime", flag, t_start);
  double t_reached = t_start;
  if (options.reuse_step && !carry_on) {
    // One step alone first: CVODE's proposal after it is the order-1 step
    // that suits the start of an interval, the next interval's first step.
    flag = CVode(mem, t_end, y.get(), &t_reached, CV_ONE_STEP);
    double h = 0.0;
    if (flag >= 0 && CVodeGetCurrentStep(mem, &h) == CV_SUCCESS && h > 0.0) {
      next_step = h;
      have_step = true;
    }
    if (flag == CV_SUCCESS) {
      flag = CVode(mem, t_end, y.get(), &t_reached, CV_NORMAL);
    }
  } else {
    flag = CVode(mem, t_end, y.get(), &t_reached, CV_NORMAL);
  }
  if (estimating_first_step && flag >= 0) {
    double h0 = 0.0;
    if (CVodeGetActualInitStep(mem, &h0) == CV_SUCCESS && h0 > 0.0) {
      first_step = h0;
      have_first_step = true;
      restarts_since_estimate = 0;
    }
  }
  long int steps = 0;
  CVodeGetNumSteps(mem, &steps);
  stats.steps += steps - steps_before;
  steps_before = steps;
  if (flag < 0) return Fail(nullptr, flag, t_start);

  const double* yp = N_VGetArrayPointer(y.get());
  Eigen::Vector3d x_end(yp[0], yp[1], yp[2]);
  Eigen::Matrix3d P_end = UnpackCovariance(kind, yp + 3);
  if (kind == CvodeCovariance::kFull) {
    P_end = 0.5 * (P_end + P_end.transpose()).eval();
  }
  if (!x_end.allFinite() || !P_end.allFinite()) {
    have_last = false;
    return Status::Error(FailureCode::kPropagator, "cvode: non-finite result");
  }
  x = x_end;
  P = P_end;
  have_last = true;
  t_now = t_end;
  last_x = x;
  last_P = P;
  last_Q = Q;
  last_a = motion.acceleration;
  last_V_end = motion.start.velocity + motion.acceleration * dt;
  return Status::Ok();
}

CvodePropagator::CvodePropagator(const CvodeOptions& options,
                                 RelativeCoordinates coordinates)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->coordinates = coordinates;
  impl_->construction = impl_->Setup();
}

CvodePropagator::~CvodePropagator() = default;

Status CvodePropagator::Propagate(const UavMotion& motion,
                                  const Eigen::Matrix3d& Q_c,
                                  Eigen::Vector3d& x, Eigen::Matrix3d& P) {
  return impl_->Propagate(motion, Q_c, x, P);
}

const Status& CvodePropagator::construction_status() const {
  return impl_->construction;
}

CvodePropagator::Stats CvodePropagator::stats() const { return impl_->stats; }

Eigen::VectorXd CvodeJointRhs(const Eigen::VectorXd& y,
                              const Eigen::Vector3d& v_rel,
                              const Eigen::Matrix3d& Q_c, CvodeCovariance kind,
                              RelativeCoordinates coordinates) {
  Eigen::VectorXd y_dot(3 + CovarianceSize(kind));
  if (y.size() != y_dot.size() ||
      !JointRhs(kind, coordinates, y.data(), v_rel, Q_c, y_dot.data())) {
    y_dot.setConstant(std::nan(""));
  }
  return y_dot;
}

Eigen::MatrixXd CvodeJointJacobian(const Eigen::VectorXd& y,
                                   const Eigen::Vector3d& v_rel,
                                   CvodeCovariance kind,
                                   RelativeCoordinates coordinates) {
  const int n = 3 + CovarianceSize(kind);
  Eigen::MatrixXd J(n, n);
  if (y.size() != n) {
    J.setConstant(std::nan(""));
    return J;
  }
  JointJacobian(kind, coordinates, y.data(), v_rel, J.data(), n);
  return J;
}

}  // namespace avoidlab
