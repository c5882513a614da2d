// The batch smoother and its pseudo-linear start (docs/NOTES.md §5): exactness
// of the pseudo-linear point, rank-deficiency flags, noise-free convergence,
// re-initialisation, failure handling, the sliding window, options
// validation, and consistency (NEES) on a seeded Monte Carlo.

#include "avoidlab/estimators/batch_smoother.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "avoidlab/estimators/bearing_jacobian.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/pseudo_linear.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using namespace testing_support;

double Nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  return e.dot(Eigen::LLT<Eigen::Matrix3d>(P).solve(e));
}

// A straight flight with a lateral component: the velocity is 60 deg off the
// initial line of sight, so parallax makes the point observable (the object
// is 158 m away at the start, 136 m after 6 s; the line-of-sight range
// standard deviation after 300 bearings is ~5 m).
struct ObliqueFlight {
  Eigen::Vector3d object{150.0, 40.0, -20.0};
  UavState start{Eigen::Vector3d::Zero(), Eigen::Vector3d(10.0, -10.0, 0.0)};

  UavState At(int k) const {
    return PropagateUav(start, Eigen::Vector3d::Zero(), k * kDt);
  }
};

EstimatorOptions FilterOptions() {
  EstimatorOptions o;  // filter's m0, delta, w_v equal the camera's here
  return o;
}

// Runs Initialize (bearing 0) and `count - 1` updates, then a final Solve
// so that the estimate uses every bearing.
void RunNoiseFree(const ObliqueFlight& f, BatchSmoother& s, int count,
                  double range_guess_factor) {
  const UavState uav0 = f.At(0);
  ASSERT_TRUE(
      s.Initialize(uav0, TrueBearing(f.object, uav0.position),
                   range_guess_factor * (f.object - uav0.position).norm())
          .ok());
  for (int k = 1; k < count; ++k) {
    const UavState uav = f.At(k);
    ASSERT_TRUE(s.Predict({f.At(k - 1), Eigen::Vector3d::Zero(), kDt}).ok());
    ASSERT_TRUE(s.Update(uav, TrueBearing(f.object, uav.position)).ok());
  }
  ASSERT_TRUE(s.Solve().ok()) << s.last_failure();
}

// ---------------------------------------------------------------------------
// Pseudo-linear solution.

TEST(PseudoLinearTest, ExactForNoiseFreeBearingsWithParallax) {
  const ObliqueFlight f;
  std::vector<Eigen::Vector3d> origins;
  std::vector<Bearing> bearings;
  for (int k = 0; k < 300; k += 10) {
    origins.push_back(f.At(k).position);
    bearings.push_back(TrueBearing(f.object, origins.back()));
  }
  PseudoLinearSolution s;
  ASSERT_TRUE(PseudoLinearPosition(origins, bearings, 1e-9, &s).ok());
  EXPECT_FALSE(s.rank_deficient);
  EXPECT_GT(s.condition, 1e-4);
  // Noise-free, every equation holds exactly at the truth: only rounding.
  EXPECT_LT((s.position - f.object).norm(), 1e-6);

  // Weighted accumulation gives the same exact point.
  PseudoLinearAccumulator acc;
  for (std::size_t k = 0; k < origins.size(); ++k) {
    acc.Add(origins[k], bearings[k], 0.1 + k, 3.0);
  }
  EXPECT_EQ(acc.count(), static_cast<int>(origins.size()));
  const PseudoLinearSolution w = acc.Solve(1e-9);
  EXPECT_FALSE(w.rank_deficient);
  EXPECT_LT((w.position - f.object).norm(), 1e-6);
}

TEST(PseudoLinearTest, CollinearBearingsAreRankDeficient) {
  // Flying straight at the object: every line of sight is the same line.
  const Eigen::Vector3d object(300.0, 20.0, -10.0);
  const Eigen::Vector3d along = object.normalized();
  std::vector<Eigen::Vector3d> origins;
  std::vector<Bearing> bearings;
  for (int k = 0; k < 100; ++k) {
    origins.push_back(along * (1.5 * k));
    bearings.push_back(TrueBearing(object, origins.back()));
  }
  PseudoLinearSolution s;
  const Status status = PseudoLinearPosition(origins, bearings, 1e-9, &s);
  ASSERT_FALSE(status.ok());
  EXPECT_TRUE(Contains(status.reason(), "rank-deficient"));
  EXPECT_TRUE(s.rank_deficient);
  EXPECT_LT(s.condition, 1e-12);
  EXPECT_TRUE(s.position.allFinite());

  // One bearing alone never fixes a point; nor does nothing.
  PseudoLinearAccumulator one;
  one.Add(Eigen::Vector3d::Zero(), {0.3, 0.1});
  EXPECT_TRUE(one.Solve(1e-9).rank_deficient);
  EXPECT_TRUE(PseudoLinearAccumulator().Solve(1e-9).rank_deficient);
}

TEST(PseudoLinearTest, BadInputIsAnError) {
  const std::vector<Eigen::Vector3d> origins(2, Eigen::Vector3d::Zero());
  const std::vector<Bearing> one(1);
  PseudoLinearSolution s;
  EXPECT_FALSE(PseudoLinearPosition(origins, one, 1e-9, &s).ok());
  const std::vector<Bearing> nan(2, Bearing{std::nan(""), 0.0});
  EXPECT_FALSE(PseudoLinearPosition(origins, nan, 1e-9, &s).ok());
}

// ---------------------------------------------------------------------------
// Options.

TEST(BatchSmootherOptionsTest, DefaultsAreValid) {
  EXPECT_TRUE(BatchSmootherOptions().Validate().ok());
  EXPECT_TRUE(EstimatorOptions().Validate().ok());
}

TEST(BatchSmootherOptionsTest, OutOfRangeValuesNameTheKey) {
  struct Case {
    void (*set)(BatchSmootherOptions&);
    const char* key;
  };
  const Case cases[] = {
      {[](BatchSmootherOptions& o) { o.cadence = 0; }, "cadence"},
      {[](BatchSmootherOptions& o) { o.max_solve_time = -1.0; },
       "max_solve_time"},
      {[](BatchSmootherOptions& o) { o.window = -1; }, "window"},
      {[](BatchSmootherOptions& o) { o.loss_scale = 0.0; }, "loss_scale"},
      {[](BatchSmootherOptions& o) { o.max_iterations = -1; },
       "max_iterations"},
      {[](BatchSmootherOptions& o) { o.weight_refresh = 0; }, "weight_refresh"},
      {[](BatchSmootherOptions& o) { o.function_tolerance = 0.0; },
       "function_tolerance"},
      {[](BatchSmootherOptions& o) { o.min_rank_condition = 1.0; },
       "min_rank_condition"},
      {[](BatchSmootherOptions& o) { o.function_tolerance = std::nan(""); },
       "function_tolerance"},
      {[](BatchSmootherOptions& o) {
         o.robust_loss = static_cast<RobustLoss>(7);
       },
       "robust_loss"},
  };
  for (const Case& c : cases) {
    EstimatorOptions o;
    c.set(o.Section<BatchSmootherOptions>());
    const Status s = o.Validate();
    ASSERT_FALSE(s.ok()) << c.key;
    EXPECT_TRUE(
        Contains(s.reason(), std::string("estimator.smoother.") + c.key))
        << s.reason();
    const Status direct = o.Section<BatchSmootherOptions>().Validate();
    ASSERT_FALSE(direct.ok()) << c.key;
    EXPECT_TRUE(
        Contains(direct.reason(), std::string("estimator.smoother.") + c.key));
  }
}

// ---------------------------------------------------------------------------
// The smoother.

TEST(BatchSmootherTest, NameAndUninitializedCalls) {
  BatchSmoother s(FilterOptions(), {});
  EXPECT_EQ(s.name(), "batch_smoother");
  EXPECT_FALSE(s.Update(UavState{}, {0.1, 0.0}).ok());
  EXPECT_FALSE(s.Predict({}).ok());
  EXPECT_FALSE(s.Solve().ok());
  EXPECT_FALSE(s.Reinitialize(UavState{}, Eigen::Vector3d(1, 2, 3)).ok());
  EXPECT_FALSE(s.Initialize(UavState{}, {0.1, 0.0}, 0.01).ok());
  EXPECT_FALSE(s.Initialize(UavState{}, {std::nan(""), 0.0}, 100.0).ok());
}

TEST(BatchSmootherTest, InitializeAlongTheFirstBearingWithMappedP0) {
  EstimatorOptions o = FilterOptions();
  BatchSmoother s(o, o.Section<BatchSmootherOptions>());
  UavState uav;
  uav.position = Eigen::Vector3d(10.0, -5.0, 2.0);
  const Bearing first{0.4, -0.1};
  const double r = 200.0;
  ASSERT_TRUE(s.Initialize(uav, first, r).ok());
  const Eigen::Vector3d u =
      SphericalToCartesian<double>({1.0, first.azimuth, first.elevation});
  EXPECT_LT((s.InertialPosition(uav) - (uav.position + r * u)).norm(), 1e-9);
  const Eigen::Matrix3d P = s.InertialCovariance(uav);
  ASSERT_TRUE(IsSpd(P));
  // Along the line of sight: a1 e_R^2 (eq 19).
  const double e_r = o.e_r_fraction * r;
  EXPECT_NEAR(u.dot(P * u), o.a1 * e_r * e_r, 1e-9 * e_r * e_r);
  // Horizontally across it: r^2 cos^2(phi) a2 (m0 w_v / 100)^2.
  const Eigen::Vector3d across(-std::sin(first.azimuth),
                               std::cos(first.azimuth), 0.0);
  const double angle = o.m0 * kWidthOfViewRad / 100.0;
  const double c = std::cos(first.elevation);
  EXPECT_NEAR(across.dot(P * across), r * r * c * c * o.a2 * angle * angle,
              1e-6);
  EXPECT_EQ(s.Native().x, s.InertialPosition(uav));
  EXPECT_EQ(s.Native().P, P);
  EXPECT_EQ(s.stored_bearings(), 1);
}

// Noise-free bearings, no range prior: the least-squares cost is zero at the
// truth and nowhere else (parallax), so the only error left is the solver's
// convergence tolerance (parameter tolerance 1e-10 relative): 1e-6 m.
TEST(BatchSmootherTest, ConvergesToTheTruthWithNoiseFreeBearings) {
  const ObliqueFlight f;
  for (const double guess : {0.5, 1.5}) {
    EstimatorOptions o = FilterOptions();
    o.Section<BatchSmootherOptions>().use_range_prior = false;
    BatchSmoother s(o, o.Section<BatchSmootherOptions>());
    RunNoiseFree(f, s, 300, guess);
    EXPECT_LT((s.InertialPosition(f.At(299)) - f.object).norm(), 1e-6)
        << "guess " << guess;
    EXPECT_EQ(s.failed_solves(), 0) << s.last_failure();
    EXPECT_FALSE(s.rank_deficient());
    EXPECT_TRUE(IsSpd(s.InertialCovariance(f.At(299))));
  }
}

// With the range prior the noise-free estimate is the MAP point: it is
// pulled off the truth by e = P Lambda0 (mu0 - p). Its Mahalanobis norm is
// e^T P^-1 e <= (mu0 - p)^T Lambda0 (mu0 - p) since P <= Lambda0^-1; with a
// range guess 40 % long and e_R = 50 % of the guess that is ~(0.4 / 0.7)^2 =
// 0.33, so NEES < 1 bounds it.
TEST(BatchSmootherTest, NoiseFreeWithRangePriorStaysWithinThePriorsPull) {
  const ObliqueFlight f;
  BatchSmoother s(FilterOptions(), {});
  RunNoiseFree(f, s, 300, 1.4);
  const UavState end = f.At(299);
  const Eigen::Vector3d e = s.InertialPosition(end) - f.object;
  EXPECT_LT(Nees(e, s.InertialCovariance(end)), 1.0);
  EXPECT_LT(e.norm(), 1.0);  // 0.14 m here
  EXPECT_EQ(s.failed_solves(), 0);
}

TEST(BatchSmootherTest, CovarianceStaysSpdUnderNoise) {
  const ObliqueFlight f;
  BatchSmoother s(FilterOptions(), {});
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const UavState uav0 = f.At(0);
  ASSERT_TRUE(
      s.Initialize(uav0, TrueBearing(f.object, uav0.position), 120.0).ok());
  for (int k = 1; k < 600; ++k) {
    const UavState uav = f.At(k);
    const Eigen::Vector3d rel = f.object - uav.position;
    const double sigma =
        BearingNoiseSigma(rel.norm(), 20.0, 0.99, kWidthOfViewRad);
    Bearing b = TrueBearing(f.object, uav.position);
    b.azimuth = WrapAngle(b.azimuth + sigma * normal(rng));
    b.elevation += sigma * normal(rng);
    ASSERT_TRUE(s.Update(uav, b).ok());
    ASSERT_TRUE(IsSpd(s.InertialCovariance(uav))) << "step " << k;
  }
  EXPECT_EQ(s.failed_solves(), 0) << s.last_failure();
}

TEST(BatchSmootherTest, ReinitializeReproducesThePoint) {
  const ObliqueFlight f;
  BatchSmoother s(FilterOptions(), {});
  RunNoiseFree(f, s, 100, 1.2);
  const UavState uav = f.At(99);
  const Eigen::Vector3d point(140.0, 45.0, -15.0);
  ASSERT_TRUE(s.Reinitialize(uav, point).ok());
  EXPECT_LT((s.InertialPosition(uav) - point).norm(), 1e-9);
  const Eigen::Matrix3d P = s.InertialCovariance(uav);
  ASSERT_TRUE(IsSpd(P));
  // P0 of eq 19 at the point, e_R of Initialize: along the line of sight
  // a1 e_R^2.
  const Eigen::Vector3d u = (point - uav.position).normalized();
  const double e_r = 0.5 * 1.2 * (f.object - f.At(0).position).norm();
  EXPECT_NEAR(u.dot(P * u), e_r * e_r, 1e-6 * e_r * e_r);
  // The stored bearings are kept: the next solves pull back to the truth.
  EXPECT_EQ(s.stored_bearings(), 100);
  for (int k = 100; k < 300; ++k) {
    const UavState next = f.At(k);
    ASSERT_TRUE(s.Update(next, TrueBearing(f.object, next.position)).ok());
  }
  EXPECT_LT((s.InertialPosition(f.At(299)) - f.object).norm(), 0.1);
  EXPECT_FALSE(s.Reinitialize(uav, uav.position).ok());  // zero range
  EXPECT_FALSE(
      s.Reinitialize(uav, Eigen::Vector3d(std::nan(""), 0.0, 0.0)).ok());
}

TEST(BatchSmootherTest, NonConvergedSolveIsCountedAndTheEstimateKept) {
  const ObliqueFlight f;
  EstimatorOptions o = FilterOptions();
  o.Section<BatchSmootherOptions>().max_iterations =
      0;  // every solve stops before converging
  BatchSmoother s(o, o.Section<BatchSmootherOptions>());
  const UavState uav0 = f.At(0);
  ASSERT_TRUE(
      s.Initialize(uav0, TrueBearing(f.object, uav0.position), 250.0).ok());
  const Eigen::Vector3d initial = s.InertialPosition(uav0);
  const Eigen::Matrix3d P0 = s.InertialCovariance(uav0);
  for (int k = 1; k <= 3 * o.Section<BatchSmootherOptions>().cadence; ++k) {
    const UavState uav = f.At(k);
    EXPECT_TRUE(s.Update(uav, TrueBearing(f.object, uav.position)).ok());
  }
  EXPECT_EQ(s.solves(), 3);
  EXPECT_EQ(s.failed_solves(), 3);
  EXPECT_TRUE(Contains(s.last_failure(), "NO_CONVERGENCE")) << s.last_failure();
  EXPECT_EQ(s.InertialPosition(uav0), initial);
  EXPECT_EQ(s.InertialCovariance(uav0), P0);
  EXPECT_FALSE(s.Solve().ok());
  EXPECT_EQ(s.failed_solves(), 4);
}

TEST(BatchSmootherTest, NonFiniteBearingIsRejectedAndNothingStored) {
  const ObliqueFlight f;
  BatchSmoother s(FilterOptions(), {});
  RunNoiseFree(f, s, 50, 1.2);
  const Eigen::Vector3d before = s.InertialPosition(f.At(49));
  const int stored = s.stored_bearings();
  const Status st = s.Update(f.At(50), {std::nan(""), 0.0});
  EXPECT_FALSE(st.ok());
  EXPECT_TRUE(Contains(st.reason(), "non-finite"));
  EXPECT_EQ(s.stored_bearings(), stored);
  EXPECT_EQ(s.InertialPosition(f.At(50)), before);
  EXPECT_TRUE(s.Solve().ok());  // the buffer is intact
}

TEST(BatchSmootherTest, SlidingWindowBoundsTheStoredResiduals) {
  const ObliqueFlight f;
  for (const SmootherHistory history :
       {SmootherHistory::kBinned, SmootherHistory::kMarginal,
        SmootherHistory::kDropped}) {
    EstimatorOptions o = FilterOptions();
    o.Section<BatchSmootherOptions>().window = 40;
    o.Section<BatchSmootherOptions>().history = history;
    o.Section<BatchSmootherOptions>().use_range_prior = false;
    BatchSmoother s(o, o.Section<BatchSmootherOptions>());
    const UavState uav0 = f.At(0);
    ASSERT_TRUE(
        s.Initialize(uav0, TrueBearing(f.object, uav0.position), 130.0).ok());
    for (int k = 1; k < 300; ++k) {
      const UavState uav = f.At(k);
      ASSERT_TRUE(s.Update(uav, TrueBearing(f.object, uav.position)).ok());
      ASSERT_LE(s.stored_bearings(), o.Section<BatchSmootherOptions>().window);
    }
    EXPECT_EQ(s.stored_bearings(), 40);
    EXPECT_EQ(s.total_bearings(), 300);
    EXPECT_EQ(s.solves(), 299 / o.Section<BatchSmootherOptions>().cadence);
    EXPECT_EQ(s.failed_solves(), 0) << s.last_failure();
    // Noise-free: the folded bearings were linearised at estimates on the
    // zero-residual point, so the window still converges to the truth.
    ASSERT_TRUE(s.Solve().ok());
    EXPECT_LT((s.InertialPosition(f.At(299)) - f.object).norm(), 1e-4)
        << kSmootherHistoryNames[static_cast<int>(history)];
    EXPECT_TRUE(IsSpd(s.InertialCovariance(f.At(299))));
  }
}

// Without a robust loss every bearing residual is one Ceres block with a
// hand-written Jacobian; with one, each bearing is its own block, its
// Jacobian by dual numbers. A Huber loss whose scale no residual reaches is
// the plain square, so both paths solve the same problem: a wrong Jacobian
// or a slot left out of the one block would move the solution well beyond
// the solver's tolerance. Noisy bearings; a window of 40 with each history,
// and every bearing kept (window 0).
TEST(BatchSmootherTest, OneBlockAndPerBearingBlocksSolveTheSameProblem) {
  const ObliqueFlight f;
  struct Case {
    int window;
    SmootherHistory history;
  };
  for (const Case c : {Case{40, SmootherHistory::kBinned},
                       Case{40, SmootherHistory::kMarginal},
                       Case{40, SmootherHistory::kDropped},
                       Case{0, SmootherHistory::kBinned}}) {
    const SmootherHistory history = c.history;
    EstimatorOptions plain = FilterOptions();
    plain.Section<BatchSmootherOptions>().window = c.window;
    plain.Section<BatchSmootherOptions>().bin_size = 10;
    plain.Section<BatchSmootherOptions>().history = history;
    EstimatorOptions huber = plain;
    huber.Section<BatchSmootherOptions>().robust_loss = RobustLoss::kHuber;
    huber.Section<BatchSmootherOptions>().loss_scale = 1e6;
    BatchSmoother a(plain, plain.Section<BatchSmootherOptions>());
    BatchSmoother b(huber, huber.Section<BatchSmootherOptions>());
    std::mt19937 rng(11);
    std::normal_distribution<double> normal;
    const UavState uav0 = f.At(0);
    const Bearing first = TrueBearing(f.object, uav0.position);
    ASSERT_TRUE(a.Initialize(uav0, first, 120.0).ok());
    ASSERT_TRUE(b.Initialize(uav0, first, 120.0).ok());
    for (int k = 1; k < 400; ++k) {
      const UavState uav = f.At(k);
      const double sigma = BearingNoiseSigma((f.object - uav.position).norm(),
                                             20.0, 0.99, kWidthOfViewRad);
      Bearing z = TrueBearing(f.object, uav.position);
      z.azimuth = WrapAngle(z.azimuth + sigma * normal(rng));
      z.elevation += sigma * normal(rng);
      ASSERT_TRUE(a.Update(uav, z).ok());
      ASSERT_TRUE(b.Update(uav, z).ok());
      const Eigen::Vector3d pa = a.InertialPosition(uav);
      const Eigen::Vector3d pb = b.InertialPosition(uav);
      ASSERT_LT((pa - pb).norm(), 1e-6 * (pa - uav.position).norm())
          << kSmootherHistoryNames[static_cast<int>(history)] << " window "
          << c.window << " step " << k;
      const Eigen::Matrix3d Pa = a.InertialCovariance(uav);
      ASSERT_LT((Pa - b.InertialCovariance(uav)).norm(), 1e-6 * Pa.norm())
          << kSmootherHistoryNames[static_cast<int>(history)] << " window "
          << c.window << " step " << k;
    }
    EXPECT_EQ(a.solves(), b.solves());
    EXPECT_EQ(a.failed_solves(), 0) << a.last_failure();
    EXPECT_EQ(b.failed_solves(), 0) << b.last_failure();
  }
}

// The Fisher information of bearings k = 0..count-1 of the flight at the
// truth, with the filter's own sigma(r) of eq 16-17 (equal to the camera's
// here): sum of H_k^T H_k / sigma_k^2.
Eigen::Matrix3d FisherInformation(const ObliqueFlight& f, int count) {
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d d = f.object - f.At(k).position;
    const double sigma =
        BearingNoiseSigma(d.norm(), 20.0, 0.99, kWidthOfViewRad);
    const Eigen::Matrix<double, 2, 3> H = BearingJacobian<double>(d);
    J.noalias() += H.transpose() * H / (sigma * sigma);
  }
  return J;
}

// The linear-Gaussian limit: noise-free bearings put the solution on the
// truth, where the least-squares covariance is the inverse Fisher
// information exactly (window 0 keeps every bearing). The bins of old
// bearings keep it to first order in the UAV's displacement within a bin;
// the marginal prior keeps it here only because every estimate it was
// linearised at was already the truth; dropping old bearings loses it.
TEST(BatchSmootherTest, CovarianceIsTheInverseFisherInformation) {
  const ObliqueFlight f;
  auto final_cov = [&f](int window, SmootherHistory history) {
    EstimatorOptions o = FilterOptions();
    o.Section<BatchSmootherOptions>().window = window;
    o.Section<BatchSmootherOptions>().history = history;
    o.Section<BatchSmootherOptions>().bin_size = 10;
    o.Section<BatchSmootherOptions>().use_range_prior = false;
    BatchSmoother s(o, o.Section<BatchSmootherOptions>());
    RunNoiseFree(f, s, 300, 1.1);
    return s.InertialCovariance(f.At(299));
  };
  const Eigen::Matrix3d inverse_fisher = FisherInformation(f, 300).inverse();
  auto relative_difference = [&](const Eigen::Matrix3d& P) {
    return (P - inverse_fisher).norm() / inverse_fisher.norm();
  };
  EXPECT_LT(relative_difference(final_cov(0, SmootherHistory::kBinned)), 1e-6);
  EXPECT_LT(relative_difference(final_cov(50, SmootherHistory::kBinned)), 1e-2);
  EXPECT_LT(relative_difference(final_cov(50, SmootherHistory::kMarginal)),
            1e-3);
  EXPECT_GT(final_cov(50, SmootherHistory::kDropped).trace(),
            1.5 * inverse_fisher.trace());
}

TEST(BatchSmootherTest, UnobservableGeometryIsReported) {
  // Straight at the object: the bearings never fix the range.
  const Eigen::Vector3d object(300.0, 0.0, 0.0);
  UavState start;
  start.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  for (const bool prior : {true, false}) {
    EstimatorOptions o = FilterOptions();
    o.Section<BatchSmootherOptions>().use_range_prior = prior;
    BatchSmoother s(o, o.Section<BatchSmootherOptions>());
    ASSERT_TRUE(
        s.Initialize(start, TrueBearing(object, start.position), 200.0).ok());
    UavState uav = start;
    for (int k = 1; k <= 100; ++k) {
      uav = PropagateUav(start, Eigen::Vector3d::Zero(), k * kDt);
      ASSERT_TRUE(s.Update(uav, TrueBearing(object, uav.position)).ok());
    }
    EXPECT_TRUE(s.rank_deficient()) << "prior " << prior;
    EXPECT_LT(s.information_condition(),
              o.Section<BatchSmootherOptions>().min_rank_condition);
    const Eigen::Matrix3d P = s.InertialCovariance(uav);
    ASSERT_TRUE(IsSpd(P));
    // The covariance does not claim a range it cannot know: along the line
    // of sight it stays at the prior's eq 19 scale (e_R = 100 m).
    EXPECT_GT(std::sqrt(P(0, 0)), 50.0) << "prior " << prior;
    EXPECT_EQ(s.covariance_from_fallback(), !prior);
  }
}

TEST(BatchSmootherTest, RobustLossesConvergeWithNoiseFreeBearings) {
  const ObliqueFlight f;
  for (const RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    EstimatorOptions o = FilterOptions();
    o.Section<BatchSmootherOptions>().robust_loss = loss;
    o.Section<BatchSmootherOptions>().use_range_prior = false;
    BatchSmoother s(o, o.Section<BatchSmootherOptions>());
    RunNoiseFree(f, s, 300, 1.3);
    EXPECT_LT((s.InertialPosition(f.At(299)) - f.object).norm(), 1e-6);
  }
}

// ---------------------------------------------------------------------------
// Consistency: N seeded straight flights with parallax, 300 bearings at
// 50 Hz with sigma(true range) of eq 16-17 (the filter's own model has the
// same values but sees only its estimated ranges), a range guess uniform in
// +-50 % of the truth as in the paper. N NEES ~ chi2(3 N) for a consistent
// estimator: the mean must lie in the two-sided 95 % band.
// Known limit (measured, 1000 runs): in a near head-on approach (velocity
// 7 deg off the line of sight, range sd / range ~ 12 % after 6 s) the mean
// NEES is ~3.4 although the NEES against the Fisher information at the
// truth is ~3.15. The reported (J^T W J)^-1 is evaluated at the estimate,
// and through sigma(r) (eq 16-17) and the r^2 of the angle geometry it
// shrinks when the range error is short: E[NEES] grows by roughly
// 1 + 7.7 (sd_r / r)^2. The Laplace covariance is consistent once the range
// is well determined, as here (sd_r / r ~ 4 %).
struct MonteCarloResult {
  double mean_nees = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  int failed = 0;         // runs whose final solve failed
  int failed_solves = 0;  // all failed solves
};

MonteCarloResult MonteCarloNees(const EstimatorOptions& o, int runs,
                                unsigned seed) {
  const ObliqueFlight f;
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> guess(0.5, 1.5);
  MonteCarloResult result;
  double sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    BatchSmoother s(o, o.Section<BatchSmootherOptions>());
    auto measure = [&](const UavState& uav) {
      const Eigen::Vector3d rel = f.object - uav.position;
      const double sigma =
          BearingNoiseSigma(rel.norm(), 20.0, 0.99, kWidthOfViewRad);
      Bearing b = TrueBearing(f.object, uav.position);
      b.azimuth = WrapAngle(b.azimuth + sigma * normal(rng));
      b.elevation += sigma * normal(rng);
      return b;
    };
    const UavState uav0 = f.At(0);
    const double r0 = (f.object - uav0.position).norm();
    EXPECT_TRUE(s.Initialize(uav0, measure(uav0), guess(rng) * r0).ok());
    for (int k = 1; k < 300; ++k) {
      const UavState uav = f.At(k);
      EXPECT_TRUE(s.Update(uav, measure(uav)).ok());
    }
    if (!s.Solve().ok()) ++result.failed;
    result.failed_solves += s.failed_solves();
    const UavState end = f.At(299);
    sum += Nees(s.InertialPosition(end) - f.object, s.InertialCovariance(end));
  }
  result.mean_nees = sum / runs;
  const boost::math::chi_squared chi2(3.0 * runs);
  result.lo = boost::math::quantile(chi2, 0.025) / runs;
  result.hi = boost::math::quantile(chi2, 0.975) / runs;
  return result;
}

TEST(BatchSmootherConsistencyTest, MeanNeesInsideTheChiSquareBand) {
  constexpr int kRuns = 200;
  const MonteCarloResult r = MonteCarloNees(FilterOptions(), kRuns, 20240611);
  std::printf(
      "batch_smoother NEES (defaults): mean %.3f, 95%% band [%.3f, "
      "%.3f], %d runs\n",
      r.mean_nees, r.lo, r.hi, kRuns);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.failed_solves, 0);
  EXPECT_GE(r.mean_nees, r.lo);
  EXPECT_LE(r.mean_nees, r.hi);
}

TEST(BatchSmootherConsistencyTest, AllBearingsNoPriorIsConsistentToo) {
  constexpr int kRuns = 200;
  EstimatorOptions o = FilterOptions();
  o.Section<BatchSmootherOptions>().window = 0;
  o.Section<BatchSmootherOptions>().use_range_prior = false;
  const MonteCarloResult r = MonteCarloNees(o, kRuns, 99);
  std::printf(
      "batch_smoother NEES (window 0, no prior): mean %.3f, 95%% band "
      "[%.3f, %.3f], %d runs\n",
      r.mean_nees, r.lo, r.hi, kRuns);
  EXPECT_EQ(r.failed, 0);
  EXPECT_EQ(r.failed_solves, 0);
  EXPECT_GE(r.mean_nees, r.lo);
  EXPECT_LE(r.mean_nees, r.hi);
}

// ---------------------------------------------------------------------------
// Cost: a 60 s flight at 50 Hz with the defaults. The structural bounds are
// asserted (residuals <= window, one solve per cadence updates); the wall
// time is printed for docs/performance.md, not asserted (machine dependent).
TEST(BatchSmootherCostTest, SixtySecondFlightAtFiftyHertz) {
  const EstimatorOptions o = FilterOptions();
  const Eigen::Vector3d object(600.0, 30.0, -10.0);
  UavState start;
  start.velocity = Eigen::Vector3d(12.0, 2.0, 0.5);
  BatchSmoother s(o, o.Section<BatchSmootherOptions>());
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  constexpr int kSteps = 3000;  // 60 s at 50 Hz
  std::vector<UavState> uavs(kSteps);
  std::vector<Bearing> bearings(kSteps);
  for (int k = 0; k < kSteps; ++k) {
    uavs[k] = PropagateUav(start, Eigen::Vector3d::Zero(), k * kDt);
    const double sigma = BearingNoiseSigma((object - uavs[k].position).norm(),
                                           20.0, 0.99, kWidthOfViewRad);
    bearings[k] = TrueBearing(object, uavs[k].position);
    bearings[k].azimuth += sigma * normal(rng);
    bearings[k].elevation += sigma * normal(rng);
  }
  ASSERT_TRUE(s.Initialize(uavs[0], bearings[0], 500.0).ok());
  double worst = 0.0;
  const auto begin = std::chrono::steady_clock::now();
  for (int k = 1; k < kSteps; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(s.Predict({uavs[k - 1], Eigen::Vector3d::Zero(), kDt}).ok());
    ASSERT_TRUE(s.Update(uavs[k], bearings[k]).ok());
    const auto t1 = std::chrono::steady_clock::now();
    worst = std::max(worst, std::chrono::duration<double>(t1 - t0).count());
    ASSERT_LE(s.stored_bearings(), o.Section<BatchSmootherOptions>().window);
  }
  const double episode =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin)
          .count();
  EXPECT_EQ(s.solves(),
            (kSteps - 1) / o.Section<BatchSmootherOptions>().cadence);
  EXPECT_EQ(s.failed_solves(), 0) << s.last_failure();
  std::printf(
      "batch_smoother cost (defaults, 60 s at 50 Hz): %.1f us/step "
      "mean, %.1f us worst step, %.1f ms/episode, %.1f us/solve, %.1f Ceres "
      "iterations/solve, %d retries\n",
      1e6 * episode / (kSteps - 1), 1e6 * worst, 1e3 * episode,
      1e6 * episode / s.solves(),
      static_cast<double>(s.iterations()) / s.solves(), s.retries());
  EXPECT_LT((s.InertialPosition(uavs.back()) - object).norm(), 50.0);
}

}  // namespace
}  // namespace avoidlab
