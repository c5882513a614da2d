#pragma once

// Counter-based streams (docs/design.md, Common random numbers). Every draw is
// a pure function of (seed, run, stream, object, step, index), so the noise
// the world applies at step k of run i is the same whatever estimator,
// guidance law, filter parameters or thread count is used, and no draw
// depends on how many draws were taken before it.

#include <Eigen/Core>
#include <cstddef>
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
  // The camera's detection draws (camera.detection_probability), one
  // sub-stream per object.
  kDetection = 6,
  // The UAV's navigation error (navigation.*): sub-stream 0 position, 1
  // velocity, 2 attitude.
  kNavigation = 7,
  // The camera's false alarms (camera.false_alarm_rate): the count of
  // frame k at index 0, then two uniforms per false alarm.
  kClutter = 8,
};

// The draws of one (seed, run, stream, object, step), with the key's
// common part mixed once: Uniform(i) and Normal(i) equal
// RandomStreams::Uniform and Normal of the same key bit for bit, at a
// sixth of the hashing (for inner loops that take many draws of one step).
class StepDraws {
 public:
  explicit StepDraws(std::uint64_t prefix) : prefix_(prefix) {}
  double Uniform(std::uint64_t index) const;
  // out[k] = Uniform(first + k) for k < count, bit for bit.
  void Uniforms(std::uint64_t first, std::size_t count, double* out) const;
  double Normal(std::uint64_t index) const;
  // Both Box-Muller normals of the uniforms 2 index, 2 index + 1: the
  // first is Normal(index), the second its independent sine twin.
  Eigen::Vector2d NormalPair(std::uint64_t index) const;

 private:
  std::uint64_t prefix_;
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
  StepDraws Step(Stream stream, std::uint64_t object, std::uint64_t step) const;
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
  std::uint64_t seed_;
  std::uint64_t run_;
};

}  // namespace avoidlab
