#include "avoidlab/episode/simulated_camera.h"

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
  return true;
}

}  // namespace avoidlab
