#pragma once

// Counter-based streams (docs/design.md, Common random numbers). Every draw is
// a pure function of (seed, run, stream, object, step, index), so the noise
// the world applies at step k of run i is the same whatever estimator,
// guidance law, filter parameters or thread count is used, and no draw
// depends on how many draws were taken before it.

#include <Eigen/Core>
#include <cstdint>

namespace avoidlab {

enum class Stream : std::uint64_t {
  kScenario = 1,          // the random encounter and the range guesses
  kProcessNoise = 2,      // truth perturbation of the UAV position
  kMeasurementNoise = 3,  // bearing noise, one sub-stream per object
  // A randomised estimator's own draws (a particle filter's), keyed by the
  // track's EstimatorRandomKey; never drawn by the world.
  kEstimator = 4,
  // The world's object motion noise (nearly_constant_velocity), one
  // sub-stream per object.
  kObjectMotion = 5,
};

class RandomStreams {
 public:
  RandomStreams(std::uint64_t seed, std::uint64_t run)
      : seed_(seed), run_(run) {}

  std::uint64_t seed() const { return seed_; }
  std::uint64_t run() const { return run_; }

  // Uniform in the open interval (0, 1).
  double Uniform(Stream stream, std::uint64_t object, std::uint64_t step,
                 std::uint64_t index) const;
  // Uniform in [lo, hi).
  double Uniform(Stream stream, std::uint64_t object, std::uint64_t step,
                 std::uint64_t index, double lo, double hi) const {
    return lo + (hi - lo) * Uniform(stream, object, step, index);
  }
  // Standard normal (Box-Muller over two uniforms of the same key).
  double Normal(Stream stream, std::uint64_t object, std::uint64_t step,
                std::uint64_t index) const;
  Eigen::Vector2d Normal2(Stream stream, std::uint64_t object,
                          std::uint64_t step) const {
    return {Normal(stream, object, step, 0), Normal(stream, object, step, 1)};
  }
  Eigen::Vector3d Normal3(Stream stream, std::uint64_t object,
                          std::uint64_t step) const {
    return {Normal(stream, object, step, 0), Normal(stream, object, step, 1),
            Normal(stream, object, step, 2)};
  }

 private:
  std::uint64_t Bits(Stream stream, std::uint64_t object, std::uint64_t step,
                     std::uint64_t index) const;
  std::uint64_t seed_;
  std::uint64_t run_;
};

}  // namespace avoidlab
