// The propagators of eq 22-23: CVODE (options, joint model and Jacobian,
// failures as statuses, re-use of the integrator), the discrete Van Loan /
// first-order step, and their agreement with RK4 over the paper's pre-run.
//
// Covariance errors are measured as max_ij |P_ij - R_ij| / sqrt(R_ii R_jj):
// in units of the reference's standard deviations, so range and angle
// entries count alike. Tolerances:
// - docs/NOTES.md §6: every propagator's discretisation error of P per 0.02 s
// step
//    is below 1e-4 relative (first order, Van Loan and RK4 alike), so two
//    propagators started from the same (x, P) agree within 1e-4 per step.
//  - With a measurement update every step the filter forgets old errors
//    (the update contracts P), so over a whole pre-run with noise-free
//    updates the propagators still agree within the per-step bound.
//  - Without updates the per-step errors add up: 500 steps x 1e-4 would
//    allow 5e-2; the test uses 1e-3, still 20x above what Van Loan (the
//    least accurate of the three at this range) accumulates.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "avoidlab/estimators/cvode_propagator.h"
#include "avoidlab/estimators/discrete_propagator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/propagator_factory.h"
#include "avoidlab/estimators/relative_ekf.h"
#include "avoidlab/estimators/rk4_propagator.h"
#include "avoidlab/estimators/spherical_model.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"
#include "avoidlab/testing/central_differences.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using testing_support::CloseManoeuvre;
using testing_support::Contains;
using testing_support::CovarianceError;
using testing_support::SomeCovariance;

constexpr double kDt = 0.02;  // s

Eigen::Matrix3d DefaultQ() {
  const EstimatorOptions o;
  return Eigen::Vector3d(o.q_range, o.q_azimuth, o.q_elevation).asDiagonal();
}

CvodeOptions Tight(double rtol) {
  CvodeOptions o;
  o.rtol = rtol;
  o.atol = 0.0;
  o.nonlinear_convergence_coef = 0.1;
  o.first_step_reuse = 0;
  o.freeze_error_weights = false;
  return o;
}

// One prediction interval's input as the EKF hands it to the propagator.
struct Interval {
  UavMotion motion;
  Eigen::Vector3d x;
  Eigen::Matrix3d P;
};

// Runs the default spherical EKF (RK4) on bearings of a static object
// (noise scaled by `noise`, seeded) and records every interval whose
// estimated range lies in [min_range, max_range].
std::vector<Interval> RecordRun(
    const Eigen::Vector3d& object, double range_guess_factor, double noise,
    int steps, const std::function<Eigen::Vector3d(double)>& acceleration,
    double min_range = 0.0, double max_range = 1e9) {
  EstimatorOptions options;
  options.propagator = PropagatorKind::kRk4;
  SphericalEkf ekf(options);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  UavState uav;
  uav.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  auto measure = [&](const UavState& u) {
    const Eigen::Vector3d rel = object - u.position;
    const double sigma =
        noise * BearingNoiseSigma(rel.norm(), options.m0, options.delta,
                                  options.width_of_view_rad());
    const Eigen::Vector2d b = BearingOf<double>(rel);
    return Bearing{b(0) + sigma * normal(rng), b(1) + sigma * normal(rng)};
  };
  std::vector<Interval> out;
  EXPECT_TRUE(
      ekf.Initialize(uav, measure(uav),
                     range_guess_factor * (object - uav.position).norm())
          .ok());
  for (int k = 0; k < steps; ++k) {
    const UavMotion motion{uav, acceleration((object - uav.position).norm()),
                           kDt};
    const NativeEstimate native = ekf.Native();
    if (native.x(0) >= min_range && native.x(0) <= max_range) {
      out.push_back({motion, native.x, native.P});
    }
    if (!ekf.Predict(motion).ok()) break;
    uav = PropagateUav(uav, motion.acceleration, kDt);
    if (!ekf.Update(uav, measure(uav)).ok()) break;
  }
  return out;
}

Eigen::Vector3d NoAcceleration(double) { return Eigen::Vector3d::Zero(); }

// The paper's pre-run: straight at 15 m/s for 10 s, object ~400 m ahead
// with an offset, a +30 % range guess, noisy bearings.
const std::vector<Interval>& Prerun() {
  static const std::vector<Interval> intervals = RecordRun(
      Eigen::Vector3d(400.0, 30.0, -20.0), 1.3, 1.0, 500, NoAcceleration);
  return intervals;
}

// The close end of the flight envelope: the straight path passes the
// object at 15.5 m; inside 40 m the UAV turns away at 14 m/s^2. Noise-free
// bearings keep the filter's range near the true one.
const std::vector<Interval>& ClosePass() {
  static const std::vector<Interval> intervals = RecordRun(
      Eigen::Vector3d(200.0, 15.0, -4.0), 1.0, 0.0, 2000,
      [](double range) {
        return range < 40.0 ? Eigen::Vector3d(0.0, -12.0, 7.0)
                            : Eigen::Vector3d::Zero().eval();
      },
      10.0, 90.0);
  return intervals;
}

// Largest covariance error of `p` against `reference` over the intervals,
// each started from its recorded input.
double MaxError(RelativePropagator& p, RelativePropagator& reference,
                const std::vector<Interval>& intervals) {
  double worst = 0.0;
  for (const Interval& in : intervals) {
    Eigen::Vector3d x = in.x, x_ref = in.x;
    Eigen::Matrix3d P = in.P, P_ref = in.P;
    const Status s = p.Propagate(in.motion, DefaultQ(), x, P);
    EXPECT_TRUE(s.ok()) << s.reason();
    EXPECT_TRUE(reference.Propagate(in.motion, DefaultQ(), x_ref, P_ref).ok());
    worst = std::max(worst, CovarianceError(P, P_ref));
  }
  return worst;
}

// ---------------------------------------------------------------------------
// CvodeOptions

TEST(CvodeOptionsTest, DefaultsAreValid) {
  EXPECT_TRUE(CvodeOptions().Validate().ok());
  EXPECT_TRUE(EstimatorOptions().Validate().ok());
}

TEST(CvodeOptionsTest, OutOfRangeValuesNameTheKey) {
  struct Case {
    void (*set)(CvodeOptions&);
    const char* key;
  };
  const Case cases[] = {
      {[](CvodeOptions& o) { o.rtol = 0.0; }, "estimator.cvode.rtol"},
      {[](CvodeOptions& o) { o.rtol = std::nan(""); }, "estimator.cvode.rtol"},
      {[](CvodeOptions& o) { o.atol = -1e-9; }, "estimator.cvode.atol"},
      {[](CvodeOptions& o) { o.initial_step = -0.1; },
       "estimator.cvode.initial_step"},
      {[](CvodeOptions& o) { o.max_order = 13; }, "estimator.cvode.max_order"},
      {[](CvodeOptions& o) { o.max_steps = 0; }, "estimator.cvode.max_steps"},
      {[](CvodeOptions& o) { o.nonlinear_convergence_coef = 0.0; },
       "estimator.cvode.nonlinear_convergence_coef"},
      {[](CvodeOptions& o) { o.method = static_cast<CvodeMethod>(5); },
       "estimator.cvode.method"},
  };
  for (const Case& c : cases) {
    CvodeOptions options;
    c.set(options);
    const Status direct = CheckFieldRanges(
        "estimator.cvode", [&](FieldVisitor& v) { options.DescribeFields(v); });
    ASSERT_FALSE(direct.ok()) << c.key;
    EXPECT_TRUE(Contains(direct.reason(), c.key));
    EXPECT_TRUE(Contains(options.Validate().reason(), c.key));
    // And through the [estimator] section.
    EstimatorOptions estimator;
    estimator.cvode = options;
    EXPECT_TRUE(Contains(estimator.Validate().reason(), c.key));
  }
}

class NameCollector final : public FieldVisitor {
 public:
  void Section(std::string_view, std::string_view,
               const std::function<void(FieldVisitor&)>&,
               const AppliesWhen&) override {}
  void Real(const RealField& f, double&) override { Add(f.name); }
  void Integer(const IntegerField& f, long long&) override { Add(f.name); }
  void Boolean(const BooleanField& f, bool&) override { Add(f.name); }
  void Choice(const ChoiceField& f, int&) override { Add(f.name); }
  void Text(const TextField&, std::string&) override {}
  void TextList(const TextListField&, std::vector<std::string>&) override {}
  void IntegerList(const IntegerListField&, std::vector<long long>&) override {}
  void RealList(const RealListField&, std::vector<double>&) override {}
  void BoundsTable(const BoundsTableField&, BoundsOverrides&) override {}
  void SettingsTable(const SettingsTableField&, Settings&) override {}
  void TableList(const TableListField&, TableListAccess&) override {}
  std::set<std::string> names;

 private:
  void Add(std::string_view name) { names.insert(std::string(name)); }
};

TEST(CvodeOptionsTest, DescribesEveryField) {
  CvodeOptions options;
  NameCollector c;
  options.DescribeFields(c);
  EXPECT_EQ(c.names,
            (std::set<std::string>{
                "method", "nonlinear_solver", "rtol", "atol", "initial_step",
                "reuse_step", "first_step_reuse", "first_step_factor",
                "freeze_error_weights", "max_order", "max_steps", "covariance",
                "nonlinear_convergence_coef", "continue_unchanged",
                "fast_vector_kernels"}));
}

TEST(CvodeOptionsTest, InvalidOptionsComeBackFromPropagate) {
  CvodeOptions options;
  options.rtol = -1.0;
  CvodePropagator p(options);
  EXPECT_FALSE(p.construction_status().ok());
  Eigen::Vector3d x(100.0, 0.1, 0.0);
  Eigen::Matrix3d P = SomeCovariance();
  const Status s = p.Propagate(CloseManoeuvre(kDt), DefaultQ(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s.reason(), "estimator.cvode.rtol"));
}

// ---------------------------------------------------------------------------
// The joint system CVODE integrates.

Eigen::VectorXd Pack(const Eigen::Vector3d& x, const Eigen::Matrix3d& P,
                     CvodeCovariance kind) {
  Eigen::VectorXd y(kind == CvodeCovariance::kSymmetric ? 9 : 12);
  y.head<3>() = x;
  if (kind == CvodeCovariance::kSymmetric) {
    y.tail<6>() << P(0, 0), P(0, 1), P(0, 2), P(1, 1), P(1, 2), P(2, 2);
  } else {
    for (int i = 0; i < 9; ++i) y(3 + i) = P(i / 3, i % 3);
  }
  return y;
}

TEST(CvodeJointModelTest, RightHandSideIsEq22And23) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> range(5.0, 500.0), angle(-1.2, 1.2),
      speed(-20.0, 20.0);
  const Eigen::Matrix3d Q = DefaultQ();
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d x(range(rng), 2.0 * angle(rng), angle(rng));
    const Eigen::Vector3d v(speed(rng), speed(rng), speed(rng));
    const Eigen::Matrix3d P = SomeCovariance();
    const Eigen::Vector3d f = SphericalDynamics<double>(x, v);
    const Eigen::Matrix3d A = SphericalDynamicsJacobian(x, v);
    const Eigen::Matrix3d P_dot = A * P + P * A.transpose() + Q;
    for (CvodeCovariance kind :
         {CvodeCovariance::kSymmetric, CvodeCovariance::kFull}) {
      const Eigen::VectorXd y_dot = CvodeJointRhs(Pack(x, P, kind), v, Q, kind);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(y_dot(i), f(i), 1e-13 * (1.0 + f.cwiseAbs().maxCoeff()))
            << "x' row " << i << " trial " << trial;
      }
      const Eigen::VectorXd expected = Pack(x, P_dot, kind);
      EXPECT_LT(
          (y_dot.tail(y_dot.size() - 3) - expected.tail(expected.size() - 3))
              .cwiseAbs()
              .maxCoeff(),
          1e-12 * (1.0 + P_dot.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(CvodeJointModelTest, NewtonJacobianMatchesCentralDifferences) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> range(5.0, 500.0), angle(-1.2, 1.2),
      speed(-20.0, 20.0);
  const Eigen::Matrix3d Q = DefaultQ();
  for (CvodeCovariance kind :
       {CvodeCovariance::kSymmetric, CvodeCovariance::kFull}) {
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::Vector3d x(range(rng), 2.0 * angle(rng), angle(rng));
      const Eigen::Vector3d v(speed(rng), speed(rng), speed(rng));
      const Eigen::VectorXd y = Pack(x, SomeCovariance(), kind);
      const Eigen::MatrixXd J = CvodeJointJacobian(y, v, kind);
      Eigen::VectorXd steps = Eigen::VectorXd::Constant(y.size(), 1e-6);
      steps(0) = 1e-5 * x(0);
      const Eigen::MatrixXd numeric =
          testing_support::CentralDifferenceJacobian(
              [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
                return CvodeJointRhs(z, v, Q, kind);
              },
              y, steps);
      const double scale = 1.0 + numeric.cwiseAbs().maxCoeff();
      EXPECT_LT((J - numeric).cwiseAbs().maxCoeff(), 1e-6 * scale)
          << "trial " << trial << "\nJ\n"
          << J << "\nnumeric\n"
          << numeric;
    }
  }
}

// ---------------------------------------------------------------------------
// Agreement over the straight 10 s pre-run (issue 3, section 4).

TEST(PropagatorAgreementTest, RecordedPrerunIsThePapersGeometry) {
  ASSERT_EQ(Prerun().size(), 500u);
  EXPECT_NEAR(Prerun().front().x(0),
              1.3 * std::sqrt(400.0 * 400.0 + 30.0 * 30.0 + 20.0 * 20.0), 1e-9);
  ASSERT_GT(ClosePass().size(), 100u);
}

TEST(PropagatorAgreementTest, EveryIntervalOfThePrerunAgreesWithinNotes6) {
  CvodePropagator cvode(Tight(1e-10));
  Rk4Propagator rk4(1);
  DiscretePropagator van_loan(DiscreteScheme::kVanLoan);
  DiscretePropagator first_order(DiscreteScheme::kFirstOrder);
  EXPECT_LT(MaxError(rk4, cvode, Prerun()), 1e-4);
  EXPECT_LT(MaxError(van_loan, cvode, Prerun()), 1e-4);
  EXPECT_LT(MaxError(van_loan, rk4, Prerun()), 1e-4);
  // The first-order step sits at the bound (docs/NOTES.md §6 counts it as
  // small): its Q dt misses (A Q + Q A^T) dt^2 / 2.
  EXPECT_LT(MaxError(first_order, rk4, Prerun()), 2e-4);
}

// Three EKFs, one per propagator, fed the same bearings.
std::vector<Eigen::Matrix3d> RunPrerun(PropagatorKind kind,
                                       const CvodeOptions& cvode,
                                       bool measurements) {
  EstimatorOptions options;
  options.propagator = kind;
  options.cvode = cvode;
  SphericalEkf ekf(options);
  const Eigen::Vector3d object(400.0, 30.0, -20.0);
  UavState uav;
  uav.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  auto bearing = [&](const UavState& u) {
    const Eigen::Vector2d b = BearingOf<double>(object - u.position);
    return Bearing{b(0), b(1)};
  };
  EXPECT_TRUE(ekf.Initialize(uav, bearing(uav), 1.3 * object.norm()).ok());
  // P from eq 19 with the default options.
  EXPECT_EQ(ekf.Native().P, ekf.InitialCovariance());
  std::vector<Eigen::Matrix3d> P;
  for (int k = 0; k < 500; ++k) {
    const UavMotion motion{uav, Eigen::Vector3d::Zero(), kDt};
    const Status s = ekf.Predict(motion);
    EXPECT_TRUE(s.ok()) << s.reason();
    uav = PropagateUav(uav, motion.acceleration, kDt);
    if (measurements) {
      EXPECT_TRUE(ekf.Update(uav, bearing(uav)).ok());
    }
    P.push_back(ekf.Native().P);
  }
  return P;
}

TEST(PropagatorAgreementTest, WholePrerunWithNoiseFreeUpdates) {
  const auto rk4 = RunPrerun(PropagatorKind::kRk4, {}, true);
  const auto cvode = RunPrerun(PropagatorKind::kCvode, Tight(1e-10), true);
  const auto discrete = RunPrerun(PropagatorKind::kDiscrete, {}, true);
  double e_rk4 = 0.0, e_discrete = 0.0;
  for (std::size_t k = 0; k < rk4.size(); ++k) {
    e_rk4 = std::max(e_rk4, CovarianceError(rk4[k], cvode[k]));
    e_discrete = std::max(e_discrete, CovarianceError(discrete[k], cvode[k]));
  }
  EXPECT_LT(e_rk4, 1e-4);
  EXPECT_LT(e_discrete, 1e-4);
}

TEST(PropagatorAgreementTest, WholePrerunWithoutMeasurements) {
  const auto rk4 = RunPrerun(PropagatorKind::kRk4, {}, false);
  const auto cvode = RunPrerun(PropagatorKind::kCvode, Tight(1e-10), false);
  const auto discrete = RunPrerun(PropagatorKind::kDiscrete, {}, false);
  EXPECT_LT(CovarianceError(rk4.back(), cvode.back()), 1e-3);
  EXPECT_LT(CovarianceError(discrete.back(), cvode.back()), 1e-3);
  // P grows by Q dt every step; no update shrinks it.
  EXPECT_GT(cvode.back()(1, 1), cvode.front()(1, 1));
}

TEST(PropagatorAgreementTest, HalvingTheStepBarelyChangesRk4At10m) {
  // docs/NOTES.md §6: the error grows like dt^2 / r^2; 10 m under a 14 m/s^2
  // manoeuvre is the worst case of the flight.
  const Eigen::Vector3d x0(10.0, 0.3, -0.1);
  Eigen::Matrix3d P_by[2];
  for (int i = 0; i < 2; ++i) {
    Rk4Propagator rk4(i + 1);
    Eigen::Vector3d x = x0;
    P_by[i] = SomeCovariance();
    ASSERT_TRUE(
        rk4.Propagate(CloseManoeuvre(kDt), DefaultQ(), x, P_by[i]).ok());
  }
  EXPECT_LT(CovarianceError(P_by[0], P_by[1]), 1e-3);
  EXPECT_LT((P_by[0] - P_by[1]).norm() / P_by[1].norm(), 1e-3);
}

TEST(PropagatorAgreementTest, TightCvodeReferenceIsConverged) {
  // The reference of the next test against RK4 with 256 sub-steps.
  CvodePropagator reference(Tight(1e-12));
  Rk4Propagator fine(256);
  EXPECT_LT(MaxError(reference, fine, Prerun()), 1e-10);
  EXPECT_LT(MaxError(reference, fine, ClosePass()), 1e-10);
}

TEST(PropagatorAgreementTest, DefaultCvodeIsNoWorseThanRk4) {
  // Worst interval over the flight envelope: the pre-run at ~400 m and the
  // manoeuvring pass at 10-90 m. RK4's error grows like (v dt / r)^4 and
  // peaks at the pass; CVODE's is held near rtol everywhere. (At 400 m RK4
  // is far more accurate, ~1e-12, than CVODE at its default rtol.)
  CvodePropagator reference(Tight(1e-12));
  CvodePropagator cvode{CvodeOptions()};
  Rk4Propagator rk4(1);
  const double e_cvode = std::max(MaxError(cvode, reference, Prerun()),
                                  MaxError(cvode, reference, ClosePass()));
  const double e_rk4 = std::max(MaxError(rk4, reference, Prerun()),
                                MaxError(rk4, reference, ClosePass()));
  EXPECT_LE(e_cvode, e_rk4) << "cvode " << e_cvode << " rk4 " << e_rk4;
  // Both far inside the docs/NOTES.md §6 budget.
  EXPECT_LT(e_rk4, 1e-6);
}

// The transition form carries P as Phi P Phi^T + Q_d (a congruence plus a
// positively weighted sum): as accurate as the joint form's budget over
// the flight envelope, converging with sub-steps, and positive definite
// from a nearly singular P where a step of the joint form is not.
TEST(PropagatorAgreementTest, Rk4TransitionFormIsAccurate) {
  CvodePropagator reference(Tight(1e-12));
  Rk4Propagator transition(1, RelativeCoordinates::kSpherical,
                           Rk4Covariance::kTransition);
  Rk4Propagator transition4(4, RelativeCoordinates::kSpherical,
                            Rk4Covariance::kTransition);
  const double e1 = std::max(MaxError(transition, reference, Prerun()),
                             MaxError(transition, reference, ClosePass()));
  const double e4 = std::max(MaxError(transition4, reference, Prerun()),
                             MaxError(transition4, reference, ClosePass()));
  ::testing::Test::RecordProperty("error_1_substep", std::to_string(e1));
  EXPECT_LT(e1, 1e-6);
  EXPECT_LT(e4, e1);
}

TEST(PropagatorAgreementTest, Rk4TransitionFormKeepsANearlySingularPDefinite) {
  // Range and azimuth almost perfectly correlated (smallest eigenvalue
  // ~1e-12 of the largest) at 10 m under the close manoeuvre, no Q.
  int joint_indefinite = 0, transition_indefinite = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double c = 1.0 - std::pow(10.0, -6.0 - 0.03 * trial);
    Eigen::Matrix3d P0;
    P0 << 100.0, 10.0 * c * 0.1, 0.0,  //
        10.0 * c * 0.1, 0.01, 0.0,     //
        0.0, 0.0, 0.01;
    for (const Rk4Covariance form :
         {Rk4Covariance::kJoint, Rk4Covariance::kTransition}) {
      Rk4Propagator rk4(1, RelativeCoordinates::kSpherical, form);
      Eigen::Vector3d x(10.0, 0.3, -0.1);
      Eigen::Matrix3d P = P0;
      ASSERT_TRUE(
          rk4.Propagate(CloseManoeuvre(kDt), Eigen::Matrix3d::Zero(), x, P)
              .ok());
      const bool definite =
          Eigen::LLT<Eigen::Matrix3d>(P).info() == Eigen::Success &&
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P)
                  .eigenvalues()
                  .minCoeff() > 0.0;
      (form == Rk4Covariance::kJoint ? joint_indefinite
                                     : transition_indefinite) += !definite;
    }
  }
  EXPECT_EQ(transition_indefinite, 0);
  ::testing::Test::RecordProperty("joint_indefinite",
                                  std::to_string(joint_indefinite));
}

TEST(PropagatorAgreementTest, CvodeSettingsAgreeWithEachOther) {
  CvodePropagator reference(Tight(1e-12));
  for (CvodeMethod method : {CvodeMethod::kAdams, CvodeMethod::kBdf}) {
    for (CvodeNonlinearSolver nls :
         {CvodeNonlinearSolver::kFixedPoint, CvodeNonlinearSolver::kNewton}) {
      for (CvodeCovariance cov :
           {CvodeCovariance::kSymmetric, CvodeCovariance::kFull}) {
        CvodeOptions o;
        o.method = method;
        o.nonlinear_solver = nls;
        o.covariance = cov;
        o.rtol = 1e-8;
        CvodePropagator p(o);
        // 1e-8 relative tolerance; BDF's error estimate is the loosest.
        EXPECT_LT(MaxError(p, reference, ClosePass()), 1e-6)
            << static_cast<int>(method) << static_cast<int>(nls)
            << static_cast<int>(cov);
      }
    }
  }
}

// ---------------------------------------------------------------------------
// CVODE failures, re-use and continuation.

TEST(CvodePropagatorTest, TooMuchWorkIsAStatusWithTheFlagName) {
  CvodeOptions options;
  options.max_steps = 1;
  CvodePropagator p(options);
  UavMotion motion = CloseManoeuvre(10.0);  // a long interval
  Eigen::Vector3d x(400.0, 0.1, 0.0);
  Eigen::Matrix3d P = SomeCovariance();
  const Eigen::Vector3d x0 = x;
  const Status s = p.Propagate(motion, DefaultQ(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s.reason(), "cvode: CV_TOO_MUCH_WORK at t="));
  EXPECT_EQ(x, x0);  // left alone on failure
}

TEST(CvodePropagatorTest, NonFiniteStateIsAStatusWithTheFlagName) {
  CvodePropagator p;
  Eigen::Vector3d x(100.0, 0.2, std::nan(""));
  Eigen::Matrix3d P = SomeCovariance();
  const Status s = p.Propagate(CloseManoeuvre(kDt), DefaultQ(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s.reason(), "cvode: CV_")) << s.reason();
}

TEST(CvodePropagatorTest, NonPositiveRangeIsAStatusWithTheFlagName) {
  CvodePropagator p;
  Eigen::Vector3d x(-5.0, 0.2, 0.1);
  Eigen::Matrix3d P = SomeCovariance();
  const Status s = p.Propagate(CloseManoeuvre(kDt), DefaultQ(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s.reason(), "CV_FIRST_RHSFUNC_ERR")) << s.reason();
}

TEST(CvodePropagatorTest, RecoversAfterAFailure) {
  CvodePropagator p;
  Eigen::Vector3d bad(100.0, 0.2, std::nan(""));
  Eigen::Matrix3d P = SomeCovariance();
  ASSERT_FALSE(p.Propagate(CloseManoeuvre(kDt), DefaultQ(), bad, P).ok());
  Eigen::Vector3d x(100.0, 0.2, 0.1), x_fresh = x;
  P = SomeCovariance();
  Eigen::Matrix3d P_fresh = P;
  ASSERT_TRUE(p.Propagate(CloseManoeuvre(kDt), DefaultQ(), x, P).ok());
  CvodePropagator fresh;
  ASSERT_TRUE(
      fresh.Propagate(CloseManoeuvre(kDt), DefaultQ(), x_fresh, P_fresh).ok());
  EXPECT_EQ(x, x_fresh);
  EXPECT_EQ(P, P_fresh);
}

TEST(CvodePropagatorTest, ZeroIntervalChangesNothing) {
  CvodePropagator p;
  Eigen::Vector3d x(50.0, 0.2, 0.1);
  const Eigen::Vector3d x0 = x;
  Eigen::Matrix3d P = SomeCovariance();
  const Eigen::Matrix3d P0 = P;
  ASSERT_TRUE(p.Propagate(CloseManoeuvre(0.0), DefaultQ(), x, P).ok());
  EXPECT_EQ(x, x0);
  EXPECT_EQ(P, P0);
}

TEST(CvodePropagatorTest, ReusedObjectMatchesAFreshObjectPerInterval) {
  // With an update before every interval each one is a restart: the
  // re-used integrator gives what a fresh one gives (when every restart
  // estimates its own first step; first_step_reuse carries one over).
  for (CvodeNonlinearSolver nls :
       {CvodeNonlinearSolver::kFixedPoint, CvodeNonlinearSolver::kNewton}) {
    CvodeOptions options;
    options.nonlinear_solver = nls;
    options.first_step_reuse = 0;
    CvodePropagator reused(options);
    double worst = 0.0;
    for (const Interval& in : Prerun()) {
      Eigen::Vector3d x = in.x, x_fresh = in.x;
      Eigen::Matrix3d P = in.P, P_fresh = in.P;
      ASSERT_TRUE(reused.Propagate(in.motion, DefaultQ(), x, P).ok());
      CvodePropagator fresh(options);
      ASSERT_TRUE(
          fresh.Propagate(in.motion, DefaultQ(), x_fresh, P_fresh).ok());
      worst = std::max(worst, CovarianceError(P, P_fresh));
      EXPECT_LT((x - x_fresh).cwiseAbs().maxCoeff(), 1e-9 * x_fresh(0));
    }
    EXPECT_LT(worst, 1e-12) << static_cast<int>(nls);
    EXPECT_EQ(reused.stats().reinits, reused.stats().intervals);
  }
}

TEST(CvodePropagatorTest, ContinuesWithoutRestartWhenNothingChanged) {
  // No updates: the intervals chain, so the integrator runs on (one
  // CVodeReInit), and agrees with a fresh object per interval to well
  // within the tolerance's effect on P.
  CvodeOptions options;
  options.first_step_reuse = 0;  // restarts independent of each other
  CvodePropagator continuing(options);
  options.continue_unchanged = false;
  CvodePropagator restarting(options);
  UavState uav;
  uav.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  const Eigen::Vector3d accel(0.0, 2.0, -1.0);
  CvodePropagator reference(Tight(1e-12));
  Eigen::Vector3d x(400.0, 0.07, -0.05), x_r = x, x_f = x, x_ref = x;
  Eigen::Matrix3d P = SomeCovariance(), P_r = P, P_f = P, P_ref = P;
  double worst = 0.0, e_continuing = 0.0, e_restarting = 0.0;
  for (int k = 0; k < 200; ++k) {
    const UavMotion motion{uav, accel, kDt};
    ASSERT_TRUE(continuing.Propagate(motion, DefaultQ(), x, P).ok());
    ASSERT_TRUE(restarting.Propagate(motion, DefaultQ(), x_r, P_r).ok());
    CvodePropagator fresh(options);
    ASSERT_TRUE(fresh.Propagate(motion, DefaultQ(), x_f, P_f).ok());
    ASSERT_TRUE(reference.Propagate(motion, DefaultQ(), x_ref, P_ref).ok());
    uav = PropagateUav(uav, accel, kDt);
    worst = std::max(worst, CovarianceError(P, P_r));
    e_continuing = std::max(e_continuing, CovarianceError(P, P_ref));
    e_restarting = std::max(e_restarting, CovarianceError(P_r, P_ref));
  }

  EXPECT_EQ(continuing.stats().reinits, 1);
  EXPECT_EQ(restarting.stats().reinits, 200);
  EXPECT_LT(continuing.stats().steps, restarting.stats().steps);
  EXPECT_EQ(P_r, P_f);  // restarting == a fresh object per interval
  // Without updates nothing contracts the per-interval errors (each a few
  // rtol): over N intervals the restarting run may drift by N * 10 rtol;
  // the continuous run, one integration, stays near rtol.
  const double bound = 200 * 10 * CvodeOptions().rtol;
  EXPECT_LT(e_restarting, bound);
  EXPECT_LT(e_continuing, e_restarting);
  EXPECT_LT(worst, bound);
  EXPECT_LT((x - x_r).cwiseAbs().maxCoeff(), 1e-7 * x_r(0));
  // A change of P between intervals (a measurement update) restarts.
  P(1, 1) *= 0.5;
  const UavMotion motion{uav, accel, kDt};
  ASSERT_TRUE(continuing.Propagate(motion, DefaultQ(), x, P).ok());
  EXPECT_EQ(continuing.stats().reinits, 2);
}

TEST(CvodePropagatorTest, FullAndSymmetricCovarianceAgree) {
  CvodeOptions full;
  full.covariance = CvodeCovariance::kFull;
  full.rtol = 1e-11;
  CvodeOptions symmetric = full;
  symmetric.covariance = CvodeCovariance::kSymmetric;
  CvodePropagator a(full), b(symmetric);
  EXPECT_LT(MaxError(a, b, ClosePass()), 1e-9);
  // The full layout still returns an exactly symmetric P.
  Eigen::Vector3d x = ClosePass().front().x;
  Eigen::Matrix3d P = ClosePass().front().P;
  ASSERT_TRUE(a.Propagate(ClosePass().front().motion, DefaultQ(), x, P).ok());
  EXPECT_EQ(P, P.transpose());
}

TEST(CvodePropagatorTest, SerialKernelsGiveTheSameResult) {
  CvodeOptions options;
  CvodePropagator fast(options);
  options.fast_vector_kernels = false;
  CvodePropagator serial(options);
  EXPECT_LT(MaxError(fast, serial, ClosePass()), 1e-12);
}

TEST(CvodePropagatorTest, ReuseStepAndInitialStepStayAccurate) {
  CvodePropagator reference(Tight(1e-12));
  CvodeOptions reuse;
  reuse.reuse_step = true;
  CvodeOptions fixed;
  fixed.initial_step = kDt;
  CvodePropagator a(reuse), b(fixed);
  EXPECT_LT(MaxError(a, reference, ClosePass()), 1e-7);
  EXPECT_LT(MaxError(b, reference, ClosePass()), 1e-7);
}

// The default's two economies (first steps reused between estimates,
// error weights frozen per interval) against CVODE driven the classic way:
// the same error to within the tolerance's own scatter, fewer RHS calls.
TEST(CvodePropagatorTest, ReusedFirstStepsAndFrozenWeightsKeepTheError) {
  CvodeOptions classic;
  classic.first_step_reuse = 0;
  classic.freeze_error_weights = false;
  for (const std::vector<Interval>* intervals : {&Prerun(), &ClosePass()}) {
    CvodePropagator economical(CvodeOptions{}), plain(classic);
    CvodePropagator reference_a(Tight(1e-12)), reference_b(Tight(1e-12));
    const double e_economical = MaxError(economical, reference_a, *intervals);
    const double e_plain = MaxError(plain, reference_b, *intervals);
    EXPECT_LT(e_economical, 1e-8);
    EXPECT_LT(e_plain, 1e-8);
    EXPECT_LT(economical.stats().rhs_evaluations,
              plain.stats().rhs_evaluations);
  }
}

// A pass 2 cm from the estimate within one interval: P_11 grows 240-fold,
// far beyond the frozen weights' scales, which must follow it (frozen for
// the whole interval, CVODE ran out of steps here).
TEST(CvodePropagatorTest, FrozenErrorWeightsFollowAGrazingPass) {
  UavState uav;
  uav.velocity = Eigen::Vector3d(20.0, 2.0, 0.0);  // miss 0.02 m at 10 ms
  const UavMotion motion{uav, Eigen::Vector3d::Zero(), kDt};
  const Eigen::Matrix3d P0 = Eigen::Vector3d(0.01, 1e-4, 1e-4).asDiagonal();
  CvodeOptions live;
  live.freeze_error_weights = false;
  CvodePropagator frozen(CvodeOptions{}), per_step(live);
  Eigen::Vector3d x(0.2, 0.0, 0.0), x_live = x;
  Eigen::Matrix3d P = P0, P_live = P0;
  const Status s = frozen.Propagate(motion, DefaultQ(), x, P);
  ASSERT_TRUE(s.ok()) << s.reason();
  ASSERT_TRUE(per_step.Propagate(motion, DefaultQ(), x_live, P_live).ok());
  EXPECT_GT(P(1, 1), 100.0 * P0(1, 1));
  EXPECT_LT(CovarianceError(P, P_live), 1e-6);
}

TEST(CvodePropagatorTest, EkfWithCvodeTracksTheRk4Ekf) {
  EstimatorOptions rk4_options;
  EstimatorOptions cvode_options;
  cvode_options.propagator = PropagatorKind::kCvode;
  SphericalEkf rk4(rk4_options), cvode(cvode_options);
  for (const Interval& in : Prerun()) {
    // Each step starts from the recorded input; both filters predict.
    ASSERT_TRUE(
        rk4.Initialize(in.motion.start, {in.x(1), in.x(2)}, in.x(0)).ok());
    ASSERT_TRUE(
        cvode.Initialize(in.motion.start, {in.x(1), in.x(2)}, in.x(0)).ok());
    ASSERT_TRUE(rk4.Predict(in.motion).ok());
    ASSERT_TRUE(cvode.Predict(in.motion).ok());
    EXPECT_LT((rk4.Native().x - cvode.Native().x).cwiseAbs().maxCoeff(),
              1e-8 * in.x(0));
    EXPECT_LT(CovarianceError(cvode.Native().P, rk4.Native().P), 1e-7);
  }
}

// ---------------------------------------------------------------------------
// Discrete propagator.

TEST(DiscretePropagatorTest, StateIsTheExactRelativeMotion) {
  const Eigen::Vector3d x0(10.0, 0.3, -0.1);
  const UavMotion motion = CloseManoeuvre(kDt);
  const Eigen::Vector3d exact = CartesianToSpherical<double>(Eigen::Vector3d(
      SphericalToCartesian<double>(x0) - motion.start.velocity * kDt -
      0.5 * motion.acceleration * kDt * kDt));
  for (DiscreteScheme scheme :
       {DiscreteScheme::kVanLoan, DiscreteScheme::kFirstOrder}) {
    DiscretePropagator p(scheme);
    Eigen::Vector3d x = x0;
    Eigen::Matrix3d P = SomeCovariance();
    ASSERT_TRUE(p.Propagate(motion, DefaultQ(), x, P).ok());
    EXPECT_NEAR(x(0), exact(0), 1e-12 * exact(0));
    EXPECT_NEAR(x(1), exact(1), 1e-12);
    EXPECT_NEAR(x(2), exact(2), 1e-12);
    EXPECT_EQ(P, P.transpose());
  }
}

TEST(DiscretePropagatorTest, VanLoanWithoutMotionIsExact) {
  // A = 0 (no relative velocity): P' = Q exactly, P(dt) = P + Q dt.
  UavMotion still;
  still.dt = 0.5;
  DiscretePropagator p;
  Eigen::Vector3d x(100.0, 0.1, 0.05);
  Eigen::Matrix3d P = SomeCovariance();
  const Eigen::Matrix3d expected = P + DefaultQ() * still.dt;
  ASSERT_TRUE(p.Propagate(still, DefaultQ(), x, P).ok());
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(DiscretePropagatorTest, VanLoanIsSecondOrderFirstOrderIsFirst) {
  const Eigen::Vector3d x0(30.0, 0.3, -0.1);
  auto error = [&](DiscreteScheme scheme, double dt) {
    DiscretePropagator p(scheme);
    Rk4Propagator reference(256);
    Eigen::Vector3d x = x0, x_ref = x0;
    Eigen::Matrix3d P = SomeCovariance(), P_ref = P;
    EXPECT_TRUE(p.Propagate(CloseManoeuvre(dt), DefaultQ(), x, P).ok());
    EXPECT_TRUE(
        reference.Propagate(CloseManoeuvre(dt), DefaultQ(), x_ref, P_ref).ok());
    return CovarianceError(P, P_ref);
  };
  // Local errors: O(dt^3) for Van Loan at the midpoint, O(dt^2) first
  // order; halving dt divides them by ~8 and ~4.
  const double v1 = error(DiscreteScheme::kVanLoan, 0.08);
  const double v2 = error(DiscreteScheme::kVanLoan, 0.04);
  const double f1 = error(DiscreteScheme::kFirstOrder, 0.08);
  const double f2 = error(DiscreteScheme::kFirstOrder, 0.04);
  EXPECT_GT(v1 / v2, 6.0) << v1 << " " << v2;
  EXPECT_GT(f1 / f2, 3.0) << f1 << " " << f2;
  EXPECT_LT(f1 / f2, 5.0) << f1 << " " << f2;
  EXPECT_LT(v2, f2);
}

TEST(DiscretePropagatorTest, BadInputIsAnError) {
  DiscretePropagator p;
  Eigen::Vector3d x(100.0, std::nan(""), 0.0);
  Eigen::Matrix3d P = SomeCovariance();
  Status s = p.Propagate(CloseManoeuvre(kDt), DefaultQ(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s.reason(), "discrete"));
  x = Eigen::Vector3d(-1.0, 0.0, 0.0);
  s = p.Propagate(CloseManoeuvre(kDt), DefaultQ(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(Contains(s.reason(), "discrete"));
}

TEST(DiscretePropagatorTest, ZeroIntervalChangesNothing) {
  DiscretePropagator p;
  Eigen::Vector3d x(50.0, 0.2, 0.1);
  const Eigen::Vector3d x0 = x;
  Eigen::Matrix3d P = SomeCovariance();
  const Eigen::Matrix3d P0 = P;
  ASSERT_TRUE(p.Propagate(CloseManoeuvre(0.0), DefaultQ(), x, P).ok());
  EXPECT_EQ(x, x0);
  EXPECT_EQ(P, P0);
}

// ---------------------------------------------------------------------------

TEST(PropagatorFactoryTest, BuildsEveryKind) {
  EstimatorOptions options;
  options.propagator = PropagatorKind::kRk4;
  EXPECT_NE(dynamic_cast<Rk4Propagator*>(MakeRelativePropagator(options).get()),
            nullptr);
  options.propagator = PropagatorKind::kCvode;
  EXPECT_NE(
      dynamic_cast<CvodePropagator*>(MakeRelativePropagator(options).get()),
      nullptr);
  options.propagator = PropagatorKind::kDiscrete;
  EXPECT_NE(
      dynamic_cast<DiscretePropagator*>(MakeRelativePropagator(options).get()),
      nullptr);
}

}  // namespace
}  // namespace avoidlab
