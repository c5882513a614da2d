#include "avoidlab/episode/simulated_camera.h"

#include <cmath>

namespace avoidlab {

bool SimulatedCamera::Measure(long long k, const UavState& uav,
                              std::span<std::optional<Sighting>> out) const {
  for (auto& slot : out) slot.reset();
  if (k % period_steps_ != 0) return false;
  const int objects =
      std::min<int>(scenario_.object_count(), static_cast<int>(out.size()));
  const int obstacles = static_cast<int>(scenario_.obstacles.size());
  for (int j = 0; j < objects; ++j) {
    const Eigen::Vector3d relative = scenario_.ObjectPosition(j) - uav.position;
    // Step 4.5: the noise draw is taken whether or not it is used (CRN).
    const Eigen::Vector2d noise =
        streams_.Normal2(Stream::kMeasurementNoise, j, k);
    const double range = relative.norm();
    // A missed detection, from a stream of its own; the destination is
    // always seen.
    if (j < obstacles && may_miss_ &&
        !(streams_.Uniform(Stream::kDetection, j, k, 0) <
          camera_.DetectionProbability(range))) {
      continue;
    }
    if (const auto bearing = camera_.Measure(relative, noise)) {
      out[static_cast<std::size_t>(j)] =
          Sighting{*bearing, camera_.ReportedSigma(range)};
    }
  }
  // False alarms in the slots after the objects': a Poisson count by
  // inversion of the clutter stream's first uniform, then two uniforms
  // each (CRN: the objects' draws above are untouched).
  const int capacity =
      std::min<int>(camera_.ClutterCapacity(),
                    static_cast<int>(out.size()) - scenario_.object_count());
  if (capacity > 0) {
    const StepDraws draws = streams_.Step(Stream::kClutter, 0, k);
    const double rate = camera_.options().false_alarm_rate;
    const double u = draws.Uniform(0);
    double term = std::exp(-rate);
    double cumulative = term;
    int count = 0;
    while (u > cumulative && count < capacity) {
      ++count;
      term *= rate / count;
      cumulative += term;
    }
    const auto first = static_cast<std::size_t>(scenario_.object_count());
    for (int i = 0; i < count; ++i) {
      const auto index = static_cast<std::uint64_t>(2 * i + 1);
      out[first + static_cast<std::size_t>(i)] = Sighting{
          camera_.FalseAlarm(draws.Uniform(index), draws.Uniform(index + 1))};
    }
  }
  return true;
}

}  // namespace avoidlab
