#include "avoidlab/episode/logged_measurements.h"

#include <algorithm>

namespace avoidlab {

const LoggedStep* LoggedMeasurements::Find(long long k) const {
  const auto it = std::lower_bound(
      log_.steps.begin(), log_.steps.end(), k,
      [](const LoggedStep& step, long long key) { return step.k < key; });
  return it != log_.steps.end() && it->k == k ? &*it : nullptr;
}

bool LoggedMeasurements::Measure(long long k, const UavState& /*uav*/,
                                 std::span<std::optional<Sighting>> out) const {
  for (auto& slot : out) slot.reset();
  const LoggedStep* step = Find(k);
  if (!step) return false;
  const std::size_t objects = std::min(out.size(), step->sightings.size());
  for (std::size_t j = 0; j < objects; ++j) out[j] = step->sightings[j];
  return true;
}

}  // namespace avoidlab
