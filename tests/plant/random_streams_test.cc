#include "avoidlab/plant/random_streams.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace avoidlab {
namespace {

TEST(RandomStreams, PureFunctionOfKey) {
  const RandomStreams a(42, 7), b(42, 7);
  // Draw in different orders: the values depend only on the key.
  const double late = a.Normal(Stream::kMeasurementNoise, 1, 500, 0);
  for (int k = 0; k < 100; ++k) (void)a.Normal(Stream::kProcessNoise, 0, k, 0);
  EXPECT_EQ(late, b.Normal(Stream::kMeasurementNoise, 1, 500, 0));
  EXPECT_EQ(a.Uniform(Stream::kScenario, 0, 0, 3),
            b.Uniform(Stream::kScenario, 0, 0, 3));
}

TEST(RandomStreams, DifferentKeysDiffer) {
  const RandomStreams s(1, 0);
  std::set<double> seen;
  for (std::uint64_t stream = 1; stream <= 3; ++stream) {
    for (std::uint64_t object = 0; object < 3; ++object) {
      for (std::uint64_t step = 0; step < 50; ++step) {
        seen.insert(s.Uniform(static_cast<Stream>(stream), object, step, 0));
      }
    }
  }
  EXPECT_EQ(seen.size(), 3u * 3u * 50u);
  EXPECT_NE(RandomStreams(1, 0).Uniform(Stream::kScenario, 0, 0, 0),
            RandomStreams(1, 1).Uniform(Stream::kScenario, 0, 0, 0));
  EXPECT_NE(RandomStreams(1, 0).Uniform(Stream::kScenario, 0, 0, 0),
            RandomStreams(2, 0).Uniform(Stream::kScenario, 0, 0, 0));
}

// Moments of 200 000 normals: mean within 4 standard errors of 0, variance
// within 4 standard errors of 1 (se of the variance = sqrt(2/N)).
TEST(RandomStreams, NormalMomentsWithinSamplingError) {
  const RandomStreams s(123, 4);
  constexpr int kN = 200000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  for (int k = 0; k < kN; ++k) {
    const double x = s.Normal(Stream::kMeasurementNoise, k % 3, k / 3, 0);
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  EXPECT_LT(std::abs(mean), 4.0 / std::sqrt(kN));
  EXPECT_LT(std::abs(var - 1.0), 4.0 * std::sqrt(2.0 / kN));
  EXPECT_LT(std::abs(sum4 / kN - 3.0), 4.0 * std::sqrt(96.0 / kN));
}

TEST(RandomStreams, UniformInOpenUnitInterval) {
  const RandomStreams s(9, 9);
  double sum = 0.0;
  constexpr int kN = 100000;
  for (int k = 0; k < kN; ++k) {
    const double u = s.Uniform(Stream::kScenario, 0, k, 1);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // se of the mean of U(0,1) = sqrt(1/12/N).
  EXPECT_LT(std::abs(sum / kN - 0.5), 4.0 * std::sqrt(1.0 / 12.0 / kN));
}

TEST(StepDraws, UniformsAreTheUniformsOneByOne) {
  const RandomStreams s(3, 4);
  const StepDraws draws = s.Step(Stream::kEstimator, 2, 17);
  std::vector<double> batch(1000);
  draws.Uniforms(5, batch.size(), batch.data());
  for (std::size_t k = 0; k < batch.size(); ++k) {
    ASSERT_EQ(batch[k], s.Uniform(Stream::kEstimator, 2, 17, 5 + k)) << k;
  }
}

}  // namespace
}  // namespace avoidlab
