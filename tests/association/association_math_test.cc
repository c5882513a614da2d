#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "avoidlab/association/jpda_weights.h"
#include "avoidlab/association/optimal_assignment.h"
#include "avoidlab/association/ospa.h"
#include "avoidlab/association/pda_weights.h"

namespace avoidlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool Admissible(double entry, double unassigned_cost) {
  return std::isfinite(entry) && entry < unassigned_cost;
}

// J(a) of optimal_assignment.h.
double TotalCost(const Eigen::MatrixXd& cost, const std::vector<int>& a,
                 double unassigned_cost) {
  double total = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    total +=
        a[i] < 0 ? unassigned_cost : cost(static_cast<Eigen::Index>(i), a[i]);
  }
  return total;
}

// Every row has -1 or an admissible column of its own.
void ExpectValid(const Eigen::MatrixXd& cost, const std::vector<int>& a,
                 double unassigned_cost) {
  ASSERT_EQ(a.size(), static_cast<size_t>(cost.rows()));
  std::set<int> used;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] < 0) {
      EXPECT_EQ(a[i], -1);
      continue;
    }
    ASSERT_LT(a[i], cost.cols());
    EXPECT_TRUE(used.insert(a[i]).second) << "column " << a[i] << " twice";
    EXPECT_TRUE(
        Admissible(cost(static_cast<Eigen::Index>(i), a[i]), unassigned_cost))
        << "row " << i << " took a gated-out column";
  }
}

// The least J over every partial injection of rows into admissible columns,
// by exhaustive search.
double BruteForceOptimum(const Eigen::MatrixXd& cost, double unassigned_cost,
                         int row, std::vector<char>& used) {
  if (row == cost.rows()) return 0.0;
  double best =
      unassigned_cost + BruteForceOptimum(cost, unassigned_cost, row + 1, used);
  for (int j = 0; j < cost.cols(); ++j) {
    if (used[j] || !Admissible(cost(row, j), unassigned_cost)) continue;
    used[j] = 1;
    best = std::min(
        best,
        cost(row, j) + BruteForceOptimum(cost, unassigned_cost, row + 1, used));
    used[j] = 0;
  }
  return best;
}

double BruteForceOptimum(const Eigen::MatrixXd& cost, double unassigned_cost) {
  std::vector<char> used(static_cast<size_t>(cost.cols()), 0);
  return BruteForceOptimum(cost, unassigned_cost, 0, used);
}

// ---------------------------------------------------------------------------
// OptimalAssignment

TEST(OptimalAssignment, BeatsGreedyNearestNeighbour) {
  // Greedy (row by row, or smallest entry first) takes 1 at (0,0), then 4
  // at (1,1), then 9 at (2,2): 1 + 4 + 9 = 14. The six permutations cost
  // (0,1,2) 14, (0,2,1) 13, (1,0,2) 13, (1,2,0) 11, (2,0,1) 11, (2,1,0)
  // 3 + 4 + 3 = 10: the anti-diagonal is the unique optimum.
  Eigen::MatrixXd cost(3, 3);
  cost << 1, 2, 3,  //
      2, 4, 6,      //
      3, 6, 9;
  const std::vector<int> a = OptimalAssignment(cost, 100.0);
  EXPECT_EQ(a, (std::vector<int>{2, 1, 0}));
  EXPECT_DOUBLE_EQ(TotalCost(cost, a, 100.0), 10.0);
}

TEST(OptimalAssignment, MoreDetectionsThanTracks) {
  // Column pairs (a_0, a_1): (0,1) 5+1 = 6, (0,2) 5+8 = 13, (1,0) 1+2 = 3,
  // (1,2) 1+8 = 9, (2,0) 3+2 = 5, (2,1) 3+1 = 4. Optimum (1, 0), total 3.
  Eigen::MatrixXd cost(2, 3);
  cost << 5, 1, 3,  //
      2, 1, 8;
  EXPECT_EQ(OptimalAssignment(cost, 100.0), (std::vector<int>{1, 0}));
}

TEST(OptimalAssignment, MoreTracksThanDetections) {
  // Two of three rows get a column, the third pays 10. Rows on columns
  // (0, 1): (r0, r1) 1+8+10 = 19, (r0, r2) 1+3+10 = 14, (r1, r0) 2+4+10 =
  // 16, (r1, r2) 2+3+10 = 15, (r2, r0) 3+4+10 = 17, (r2, r1) 3+8+10 = 21;
  // fewer assignments cost at least 1 + 20. Optimum {0, -1, 1}, total 14.
  Eigen::MatrixXd cost(3, 2);
  cost << 1, 4,  //
      2, 8,      //
      3, 3;
  const std::vector<int> a = OptimalAssignment(cost, 10.0);
  EXPECT_EQ(a, (std::vector<int>{0, -1, 1}));
  EXPECT_DOUBLE_EQ(TotalCost(cost, a, 10.0), 14.0);
}

TEST(OptimalAssignment, GatedEntryForcesUnassigned) {
  Eigen::MatrixXd cost(2, 2);
  cost << 1, 9,  //
      2, 7;
  // Ungated: (0,1) 1 + 7 = 8 beats (1,0) 9 + 2 = 11.
  EXPECT_EQ(OptimalAssignment(cost, 100.0), (std::vector<int>{0, 1}));
  // unassigned_cost 6 gates 9 and 7 out: row 0 on column 0 with row 1 left
  // costs 1 + 6 = 7, row 1 on column 0 with row 0 left 2 + 6 = 8.
  EXPECT_EQ(OptimalAssignment(cost, 6.0), (std::vector<int>{0, -1}));
  // An entry equal to unassigned_cost is gated too: 7 == 7 (the totals
  // 1 + 7 tie, the rule decides).
  EXPECT_EQ(OptimalAssignment(cost, 7.0), (std::vector<int>{0, -1}));
  // Just above, 7 < 7.5 is admissible: 1 + 7 = 8 < 1 + 7.5.
  EXPECT_EQ(OptimalAssignment(cost, 7.5), (std::vector<int>{0, 1}));
}

TEST(OptimalAssignment, NonFiniteEntriesAreNeverAssigned) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd cost(2, 2);
  cost << kInf, 1,  //
      nan, 5;
  // Row 0 can only take column 1 (1), and so can row 1 (5): row 1 on 1
  // with row 0 left costs 5 + 50, row 0 on 1 with row 1 left 1 + 50.
  EXPECT_EQ(OptimalAssignment(cost, 50.0), (std::vector<int>{1, -1}));
}

TEST(OptimalAssignment, AllGatedRow) {
  // Row 1 has nothing below 10. Rows 0 and 2: (0, 1) 1 + 1 = 2 is the best
  // pair ((1, 0) 2 + 2 = 4, others more).
  Eigen::MatrixXd cost(3, 3);
  cost << 1, 2, 3,   //
      kInf, 10, 11,  //
      2, 1, 3;
  EXPECT_EQ(OptimalAssignment(cost, 10.0), (std::vector<int>{0, -1, 1}));
}

TEST(OptimalAssignment, EmptyMatrices) {
  EXPECT_TRUE(OptimalAssignment(Eigen::MatrixXd(0, 3), 1.0).empty());
  EXPECT_TRUE(OptimalAssignment(Eigen::MatrixXd(0, 0), 1.0).empty());
  EXPECT_EQ(OptimalAssignment(Eigen::MatrixXd(3, 0), 1.0),
            (std::vector<int>{-1, -1, -1}));
}

TEST(OptimalAssignment, InfiniteUnassignedCostMaximisesCardinality) {
  // Both columns get a row; the least-cost such pair is (r0, r2) = 1 + 3,
  // even though leaving every row unassigned would not be "cheaper" by any
  // finite amount. Minus infinity gates everything out.
  Eigen::MatrixXd cost(3, 2);
  cost << 1, 4,  //
      2, 8,      //
      3, 3;
  EXPECT_EQ(OptimalAssignment(cost, kInf), (std::vector<int>{0, -1, 1}));
  // Large costs: assigning both columns (1e6 + 1e6) still wins over one.
  cost << 1e6, 1e6,  //
      kInf, kInf,    //
      0, kInf;
  EXPECT_EQ(OptimalAssignment(cost, kInf), (std::vector<int>{1, -1, 0}));
  EXPECT_EQ(OptimalAssignment(cost, -kInf), (std::vector<int>{-1, -1, -1}));
  EXPECT_THROW(
      OptimalAssignment(cost, std::numeric_limits<double>::quiet_NaN()),
      std::invalid_argument);
}

TEST(OptimalAssignment, MatchesBruteForceOnRandom4x5) {
  std::mt19937 gen(20240611);
  std::uniform_real_distribution<double> entry(0.0, 10.0);
  std::bernoulli_distribution infinite(0.15);
  const double unassigned_cost = 6.0;  // gates about 40 % of the entries
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::MatrixXd cost(4, 5);
    for (Eigen::Index j = 0; j < 5; ++j) {
      for (Eigen::Index i = 0; i < 4; ++i) {
        cost(i, j) = infinite(gen) ? kInf : entry(gen);
      }
    }
    const std::vector<int> a = OptimalAssignment(cost, unassigned_cost);
    ExpectValid(cost, a, unassigned_cost);
    EXPECT_NEAR(TotalCost(cost, a, unassigned_cost),
                BruteForceOptimum(cost, unassigned_cost), 1e-9)
        << "trial " << trial << "\n"
        << cost;
  }
}

TEST(OptimalAssignment, MatchesBruteForceOnRandomShapesWithTies) {
  // Sizes 0..6 each way, small integer costs (many ties, negative ones
  // included), and unassigned costs below, inside and above their range.
  std::mt19937 gen(7);
  std::uniform_int_distribution<int> size(0, 6);
  std::uniform_int_distribution<int> entry(-2, 4);
  const double unassigned_costs[] = {-1.0, 0.0, 1.5, 3.0, 100.0};
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::MatrixXd cost(size(gen), size(gen));
    for (Eigen::Index j = 0; j < cost.cols(); ++j) {
      for (Eigen::Index i = 0; i < cost.rows(); ++i) cost(i, j) = entry(gen);
    }
    const double u = unassigned_costs[trial % 5];
    const std::vector<int> a = OptimalAssignment(cost, u);
    ExpectValid(cost, a, u);
    EXPECT_NEAR(TotalCost(cost, a, u), BruteForceOptimum(cost, u), 1e-9)
        << "trial " << trial << " u " << u << "\n"
        << cost;
    EXPECT_EQ(OptimalAssignment(cost, u), a) << "not deterministic";
  }
}

// ---------------------------------------------------------------------------
// PdaWeights

TEST(PdaWeights, HandComputedStep) {
  // P_D = 0.9, P_G = 0.99, lambda = 0.2, sqrt(det(2 pi S)) = 0.5:
  //   L_1 = 0.9 e^{-1/2} / 0.5 / 0.2 = 9 * 0.6065306597126334
  //       = 5.458775937413701,
  //   L_2 = 0.9 e^{-4/2} / 0.5 / 0.2 = 9 * 0.1353352832366127
  //       = 1.218017549129514,
  //   1 - P_D P_G = 1 - 0.891 = 0.109,
  //   D = 0.109 + 5.458775937413701 + 1.218017549129514 = 6.785793486543215,
  //   beta_0 = 0.109 / D = 0.016062970412547322,
  //   beta_1 = L_1 / D = 0.8044418015724913,
  //   beta_2 = L_2 / D = 0.1794952280149614.
  const PdaParameters p{0.9, 0.99, 0.2};
  const double nis[] = {1.0, 4.0};
  const std::vector<double> beta = PdaWeights(nis, 0.5, p);
  ASSERT_EQ(beta.size(), 3u);
  EXPECT_NEAR(beta[0], 0.016062970412547322, 1e-12);
  EXPECT_NEAR(beta[1], 0.8044418015724913, 1e-12);
  EXPECT_NEAR(beta[2], 0.1794952280149614, 1e-12);
  EXPECT_NEAR(beta[0] + beta[1] + beta[2], 1.0, 1e-15);
}

TEST(PdaWeights, SumToOneOnRandomInputs) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> count(0, 8);
  for (int trial = 0; trial < 200; ++trial) {
    const PdaParameters p{unit(gen), unit(gen), 10.0 * unit(gen)};
    std::vector<double> nis(static_cast<size_t>(count(gen)));
    for (double& q : nis) q = 30.0 * unit(gen);
    const std::vector<double> beta = PdaWeights(nis, 1e-3 + unit(gen), p);
    ASSERT_EQ(beta.size(), nis.size() + 1);
    double sum = 0.0;
    for (double b : beta) {
      EXPECT_GE(b, 0.0);
      sum += b;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    // A smaller nis is a likelier detection.
    for (size_t i = 0; i < nis.size(); ++i) {
      for (size_t j = 0; j < nis.size(); ++j) {
        if (nis[i] < nis[j]) {
          EXPECT_GE(beta[i + 1], beta[j + 1]);
        }
      }
    }
  }
}

TEST(PdaWeights, NoDetection) {
  EXPECT_EQ(PdaWeights({}, 0.5, PdaParameters{0.9, 0.99, 0.2}),
            (std::vector<double>{1.0}));
  EXPECT_EQ(PdaWeights({}, 0.5, PdaParameters{1.0, 1.0, 0.0}),
            (std::vector<double>{1.0}));
}

TEST(PdaWeights, ZeroClutterIsTheLimit) {
  // lambda = 0: beta_0 = 0, and the detections share by likelihood alone,
  //   beta_1 = e^{-1/2} / (e^{-1/2} + e^{-2}) = 1 / (1 + e^{-3/2})
  //          = 0.8175744761936437,
  //   beta_2 = e^{-3/2} / (1 + e^{-3/2}) = 0.18242552380635632.
  const double nis[] = {1.0, 4.0};
  const std::vector<double> beta =
      PdaWeights(nis, 0.5, PdaParameters{0.9, 0.99, 0.0});
  ASSERT_EQ(beta.size(), 3u);
  EXPECT_EQ(beta[0], 0.0);
  EXPECT_NEAR(beta[1], 0.8175744761936437, 1e-12);
  EXPECT_NEAR(beta[2], 0.18242552380635632, 1e-12);
  // ... which lambda -> 0 approaches: beta_0 = 0.109 lambda / D, D ~ 1.
  const std::vector<double> near_zero =
      PdaWeights(nis, 0.5, PdaParameters{0.9, 0.99, 1e-9});
  EXPECT_NEAR(near_zero[0], 0.0, 1e-9);
  EXPECT_NEAR(near_zero[1], beta[1], 1e-9);
  EXPECT_NEAR(near_zero[2], beta[2], 1e-9);
  // P_D P_G = 1 with clutter: 1 - P_D P_G = 0, so beta_0 = 0 as well.
  EXPECT_EQ(PdaWeights(nis, 0.5, PdaParameters{1.0, 1.0, 0.2})[0], 0.0);
  // Nothing can explain anything (P_D = 0, no clutter): keep the prediction.
  EXPECT_EQ(PdaWeights(nis, 0.5, PdaParameters{0.0, 0.99, 0.0}),
            (std::vector<double>{1.0, 0.0, 0.0}));
}

TEST(PdaWeights, HugeNisDoesNotUnderflow) {
  // e^{-5e5} is 0 in double: done naively, lambda = 0 would be 0 / 0.
  // In logs, beta_1 / beta_2 = e^{(1e6 + 2 - 1e6) / 2} = e, so
  //   beta_1 = 1 / (1 + e^{-1}) = 0.7310585786300049,
  //   beta_2 = 0.2689414213699951.
  const double far[] = {1e6, 1e6 + 2.0};
  const std::vector<double> no_clutter =
      PdaWeights(far, 0.5, PdaParameters{0.9, 0.99, 0.0});
  EXPECT_EQ(no_clutter[0], 0.0);
  EXPECT_NEAR(no_clutter[1], 0.7310585786300049, 1e-12);
  EXPECT_NEAR(no_clutter[2], 0.2689414213699951, 1e-12);
  // With clutter, far detections are clutter: beta_0 = 1.
  const std::vector<double> clutter =
      PdaWeights(far, 0.5, PdaParameters{0.9, 0.99, 0.2});
  for (double b : clutter) EXPECT_FALSE(std::isnan(b));
  EXPECT_NEAR(clutter[0], 1.0, 1e-15);
  // An infinite nis is a zero likelihood.
  const double mixed[] = {kInf, 1.0};
  const std::vector<double> beta =
      PdaWeights(mixed, 0.5, PdaParameters{0.9, 0.99, 0.0});
  EXPECT_EQ(beta, (std::vector<double>{0.0, 0.0, 1.0}));
}

TEST(PdaWeights, RejectsBadParameters) {
  const double nis[] = {1.0};
  EXPECT_THROW(PdaWeights(nis, 0.5, PdaParameters{1.1, 0.99, 0.2}),
               std::invalid_argument);
  EXPECT_THROW(PdaWeights(nis, 0.5, PdaParameters{0.9, 0.99, -1.0}),
               std::invalid_argument);
  EXPECT_THROW(PdaWeights(nis, 0.0, PdaParameters{0.9, 0.99, 0.2}),
               std::invalid_argument);
  const double negative[] = {-1.0};
  EXPECT_THROW(PdaWeights(negative, 0.5, PdaParameters{0.9, 0.99, 0.2}),
               std::invalid_argument);
}

TEST(PdaCombinedInnovation, WeightsEachInnovation) {
  // 0.5 (1, 0) + 0.3 (0, 2) = (0.5, 0.6); beta_0 = 0.2 weights nothing.
  const Eigen::Vector2d innovations[] = {{1.0, 0.0}, {0.0, 2.0}};
  const double beta[] = {0.2, 0.5, 0.3};
  const Eigen::Vector2d nu = PdaCombinedInnovation(innovations, beta);
  EXPECT_NEAR(nu.x(), 0.5, 1e-15);
  EXPECT_NEAR(nu.y(), 0.6, 1e-15);
  EXPECT_EQ(PdaCombinedInnovation({}, std::vector<double>{1.0}),
            Eigen::Vector2d::Zero());
  EXPECT_THROW(PdaCombinedInnovation(innovations, std::span(beta, 2)),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------
// Ospa

using Points = std::vector<Eigen::Vector3d>;

TEST(Ospa, IdenticalSetsAreZero) {
  const Points x = {{1, 2, 3}, {-4, 5, 0}, {0, 0, 7}};
  const Points shuffled = {x[2], x[0], x[1]};
  EXPECT_EQ(OspaDistance(x, x, 10.0, 2.0), 0.0);
  EXPECT_EQ(OspaDistance(x, shuffled, 10.0, 2.0), 0.0);
  EXPECT_EQ(OspaDistance(Points{}, Points{}, 10.0, 2.0), 0.0);
}

TEST(Ospa, OneEmptySetIsTheCutoff) {
  const Points x = {{1, 2, 3}, {4, 5, 6}};
  const OspaParts parts = Ospa(x, Points{}, 10.0, 2.0);
  EXPECT_EQ(parts.distance, 10.0);
  EXPECT_EQ(parts.localisation, 0.0);
  EXPECT_EQ(parts.cardinality, 10.0);
  EXPECT_EQ(OspaDistance(Points{}, x, 10.0, 1.0), 10.0);
}

TEST(Ospa, SinglePairIsTheirDistanceUpToTheCutoff) {
  // |(3, 4, 0)| = 5 < c = 10: ((1/1) 5^1)^1 = 5.
  EXPECT_DOUBLE_EQ(
      OspaDistance(Points{{0, 0, 0}}, Points{{3, 4, 0}}, 10.0, 1.0), 5.0);
  // |(30, 40, 0)| = 50 is cut to 10.
  EXPECT_DOUBLE_EQ(
      OspaDistance(Points{{0, 0, 0}}, Points{{30, 40, 0}}, 10.0, 1.0), 10.0);
}

TEST(Ospa, CardinalityTerm) {
  // m = 1, n = 2, c = 10, p = 2: the coincident pair costs 0, the extra
  // point c^2 = 100: d = sqrt((0 + 100) / 2) = sqrt(50) = 7.0710678118654755,
  // all of it cardinality.
  const Points x = {{0, 0, 0}};
  const Points y = {{0, 0, 0}, {100, 0, 0}};
  const OspaParts parts = Ospa(x, y, 10.0, 2.0);
  EXPECT_NEAR(parts.distance, 7.0710678118654755, 1e-12);
  EXPECT_EQ(parts.localisation, 0.0);
  EXPECT_NEAR(parts.cardinality, 7.0710678118654755, 1e-12);
  // The extra point the other way round pays the same.
  EXPECT_NEAR(OspaDistance(y, x, 10.0, 2.0), 7.0710678118654755, 1e-12);
}

TEST(Ospa, OptimalPairingIsNotIndexOrder) {
  // Index order pairs (0,0,0)-(10,1,0) and (10,0,0)-(0,1,0), each
  // sqrt(101) = 10.04987562112089 apart: (2 sqrt(101)) / 2 = 10.05. The
  // crossed pairing is 1 + 1: d = (1 + 1) / 2 = 1 (c = 100, p = 1).
  const Points x = {{0, 0, 0}, {10, 0, 0}};
  const Points y = {{10, 1, 0}, {0, 1, 0}};
  EXPECT_NEAR(OspaDistance(x, y, 100.0, 1.0), 1.0, 1e-12);
  // p = 2: sqrt((1 + 1) / 2) = 1 too; mixed with a cutoff c = 0.5 the two
  // pairs cost 0.5^2 each: sqrt(0.25) = 0.5.
  EXPECT_NEAR(OspaDistance(x, y, 100.0, 2.0), 1.0, 1e-12);
  EXPECT_NEAR(OspaDistance(x, y, 0.5, 2.0), 0.5, 1e-12);
}

TEST(Ospa, PartsAndMixedCase) {
  // x = {(0,0,0), (5,0,0)}, y = {(0,0,1), (5,2,0), (50,0,0)}, c = 4, p = 2:
  // pairs at 1 and 2 (squares 1 + 4 = 5), one extra point 4^2 = 16, n = 3:
  //   localisation = sqrt(5 / 3), cardinality = sqrt(16 / 3),
  //   distance = sqrt(21 / 3) = sqrt(7).
  const Points x = {{0, 0, 0}, {5, 0, 0}};
  const Points y = {{0, 0, 1}, {5, 2, 0}, {50, 0, 0}};
  const OspaParts parts = Ospa(x, y, 4.0, 2.0);
  EXPECT_NEAR(parts.localisation, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_NEAR(parts.cardinality, std::sqrt(16.0 / 3.0), 1e-12);
  EXPECT_NEAR(parts.distance, std::sqrt(7.0), 1e-12);
}

Points RandomPoints(std::mt19937& gen, int count) {
  std::uniform_real_distribution<double> coordinate(-10.0, 10.0);
  Points points(static_cast<size_t>(count));
  for (Eigen::Vector3d& q : points) {
    q = {coordinate(gen), coordinate(gen), coordinate(gen)};
  }
  return points;
}

TEST(Ospa, SymmetricAndATriangleInequality) {
  std::mt19937 gen(11);
  std::uniform_int_distribution<int> count(0, 5);
  for (int trial = 0; trial < 200; ++trial) {
    const Points x = RandomPoints(gen, count(gen));
    const Points y = RandomPoints(gen, count(gen));
    const Points z = RandomPoints(gen, count(gen));
    const double p = trial % 2 == 0 ? 1.0 : 2.0;
    const double xy = OspaDistance(x, y, 8.0, p);
    const OspaParts parts = Ospa(x, y, 8.0, p);
    // Equal sizes sum the pairs in another order: equal up to rounding.
    EXPECT_NEAR(xy, OspaDistance(y, x, 8.0, p), 1e-12);
    EXPECT_NEAR(
        std::pow(parts.distance, p),
        std::pow(parts.localisation, p) + std::pow(parts.cardinality, p), 1e-9);
    EXPECT_GE(xy, 0.0);
    EXPECT_LE(xy, 8.0 + 1e-12);
    EXPECT_LE(OspaDistance(x, z, 8.0, p),
              xy + OspaDistance(y, z, 8.0, p) + 1e-9);
  }
}

TEST(Ospa, RejectsBadParameters) {
  const Points x = {{0, 0, 0}};
  EXPECT_THROW(OspaDistance(x, x, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(OspaDistance(x, x, 1.0, 0.5), std::invalid_argument);
}

// JPDA, two tracks sharing detection 0 (the second cannot take
// detection 1), with a_ij = P_D N(nu_ij; 0, S_i) = a11 2, a12 1, a21 3 and
// the per-track unassigned factor u = (1 - P_D P_G) lambda = 0.5. The
// feasible events and their weights:
//   (none, none) u^2 = 0.25      (1, none) a11 u = 1
//   (2, none) a12 u = 0.5        (none, 1) u a21 = 1.5
//   (2, 1) a12 a21 = 3           ((1, 1) is infeasible)
// Z = 6.25: beta_11 = 1 / Z = 0.16, beta_12 = (0.5 + 3) / Z = 0.56,
// beta_10 = (0.25 + 1.5) / Z = 0.28; beta_21 = (1.5 + 3) / Z = 0.72,
// beta_20 = (0.25 + 1 + 0.5) / Z = 0.28, beta_22 = 0.
TEST(JpdaWeights, HandComputedTwoTracks) {
  const double zero = -std::numeric_limits<double>::infinity();
  Eigen::MatrixXd a(2, 2);
  a << std::log(2.0), std::log(1.0), std::log(3.0), zero;
  const auto beta = JpdaWeights(a, std::log(0.5));
  ASSERT_TRUE(beta.has_value());
  EXPECT_NEAR((*beta)(0, 0), 0.28, 1e-12);
  EXPECT_NEAR((*beta)(0, 1), 0.16, 1e-12);
  EXPECT_NEAR((*beta)(0, 2), 0.56, 1e-12);
  EXPECT_NEAR((*beta)(1, 0), 0.28, 1e-12);
  EXPECT_NEAR((*beta)(1, 1), 0.72, 1e-12);
  EXPECT_EQ((*beta)(1, 2), 0.0);
}

// One track is PDA: the same weights as PdaWeights for the same inputs.
TEST(JpdaWeights, OneTrackIsPda) {
  const std::vector<double> nis = {0.5, 2.0, 6.0};
  const double normaliser = 0.02;
  const PdaParameters p{0.9, 0.99, 0.3};
  const std::vector<double> pda = PdaWeights(nis, normaliser, p);
  Eigen::MatrixXd a(1, 3);
  for (int j = 0; j < 3; ++j) {
    a(0, j) = std::log(0.9) - std::log(normaliser) -
              0.5 * nis[static_cast<std::size_t>(j)];
  }
  const auto beta = JpdaWeights(a, std::log((1.0 - 0.9 * 0.99) * 0.3));
  ASSERT_TRUE(beta.has_value());
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR((*beta)(0, j), pda[static_cast<std::size_t>(j)], 1e-12) << j;
  }
}

// A track with nothing in its gate keeps beta_0 = 1; too many events give
// nullopt (the caller's PDA fallback); no clutter (u = 0) forces every
// track that can to take a detection.
TEST(JpdaWeights, EmptyGatesLimitsAndNoClutter) {
  const double zero = -std::numeric_limits<double>::infinity();
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(2, 2, zero);
  a(0, 0) = 0.0;
  const auto beta = JpdaWeights(a, std::log(0.1));
  ASSERT_TRUE(beta.has_value());
  EXPECT_EQ((*beta)(1, 0), 1.0);
  EXPECT_NEAR((*beta)(0, 0) + (*beta)(0, 1), 1.0, 1e-12);
  EXPECT_FALSE(JpdaWeights(Eigen::MatrixXd::Zero(6, 6), 0.0, 100).has_value());
  Eigen::MatrixXd b(2, 2);
  b << 0.0, 0.0, 0.0, zero;  // track 2 can take detection 0 only
  const auto forced = JpdaWeights(b, zero);
  ASSERT_TRUE(forced.has_value());
  EXPECT_NEAR((*forced)(0, 2), 1.0, 1e-12);  // track 1 must take detection 1
  EXPECT_NEAR((*forced)(1, 1), 1.0, 1e-12);
}

}  // namespace
}  // namespace avoidlab
