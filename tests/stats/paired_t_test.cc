// The paired t-test against hand-computed cases: Student's t with 3 degrees
// of freedom has the closed-form CDF
//   F(t) = 1/2 + (1/pi) (u / (1 + u^2) + atan(u)),  u = t / sqrt(3).

#include "avoidlab/stats/paired_t.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace avoidlab {
namespace {

double StudentT3Cdf(double t) {
  const double u = t / std::sqrt(3.0);
  return 0.5 + (u / (1.0 + u * u) + std::atan(u)) / std::numbers::pi;
}

TEST(PairedT, MatchesAHandComputedCaseWithThreeDegreesOfFreedom) {
  // Differences 1, 2, 3, 4: mean 2.5, sd sqrt(5/3), se sqrt(5/12),
  // t = 2.5 / sqrt(5/12) = sqrt(15).
  const std::vector<double> a = {1.5, 2.0, 3.25, 4.0};
  const std::vector<double> b = {0.5, 0.0, 0.25, 0.0};
  const PairedTTest t = PairedT(a, b);
  EXPECT_EQ(t.runs, 4);
  EXPECT_DOUBLE_EQ(t.mean_difference, 2.5);
  EXPECT_NEAR(t.standard_error, std::sqrt(5.0 / 12.0), 1e-15);
  EXPECT_NEAR(t.t, std::sqrt(15.0), 1e-13);
  EXPECT_NEAR(t.p_greater, 1.0 - StudentT3Cdf(std::sqrt(15.0)), 1e-12);
  EXPECT_NEAR(t.p_greater, 0.015233, 1e-6);
  EXPECT_NEAR(t.p_two_sided, 2.0 * t.p_greater, 1e-15);
  // The 97.5 % point of t(3) is 3.182446 (tables): the 95 % interval's
  // half width is that times the standard error, where the CDF above
  // gives 0.975.
  EXPECT_NEAR(t.half_width_95 / t.standard_error, 3.182446, 1e-6);
  EXPECT_NEAR(StudentT3Cdf(t.half_width_95 / t.standard_error), 0.975, 1e-12);
  // The other way round the same evidence says "not larger".
  const PairedTTest r = PairedT(b, a);
  EXPECT_NEAR(r.t, -std::sqrt(15.0), 1e-13);
  EXPECT_NEAR(r.p_greater, 1.0 - t.p_greater, 1e-12);
  EXPECT_NEAR(r.p_two_sided, t.p_two_sided, 1e-15);
}

TEST(PairedT, PairingRemovesWhatTheRunsShare) {
  // A large common run effect and a small constant shift: the pairs see
  // only the shift.
  std::vector<double> a, b;
  for (int i = 0; i < 100; ++i) {
    const double run = (i % 7) * 10.0;
    b.push_back(run);
    a.push_back(run + 0.01 + ((i % 2) ? 1e-3 : -1e-3));
  }
  const PairedTTest t = PairedT(a, b);
  EXPECT_NEAR(t.mean_difference, 0.01, 1e-12);
  EXPECT_LT(t.p_greater, 1e-12);
}

TEST(PairedT, EqualDifferencesDecideWithoutVariance) {
  const std::vector<double> a = {1.0, 2.0, 3.0};
  const std::vector<double> up = {0.5, 1.5, 2.5};
  EXPECT_EQ(PairedT(a, up).p_greater, 0.0);
  EXPECT_EQ(PairedT(up, a).p_greater, 1.0);
  const PairedTTest same = PairedT(a, a);
  EXPECT_EQ(same.t, 0.0);
  EXPECT_EQ(same.p_greater, 1.0);
  EXPECT_EQ(same.p_two_sided, 1.0);
}

TEST(PairedT, RefusesWhatItCannotTest) {
  const std::vector<double> two = {1.0, 2.0};
  const std::vector<double> three = {1.0, 2.0, 3.0};
  const std::vector<double> one = {1.0};
  const std::vector<double> nan = {1.0, std::nan("")};
  EXPECT_THROW(PairedT(two, three), std::invalid_argument);
  EXPECT_THROW(PairedT(one, one), std::invalid_argument);
  EXPECT_THROW(PairedT(two, nan), std::invalid_argument);
}

}  // namespace
}  // namespace avoidlab
