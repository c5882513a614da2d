#include "avoidlab/episode/delayed_measurements.h"

#include <algorithm>

namespace avoidlab {

DelayedMeasurements::DelayedMeasurements(const MeasurementSource& source,
                                         int delay_steps, int objects)
    : source_(source),
      delay_steps_(delay_steps),
      objects_(objects),
      taken_(static_cast<std::size_t>(delay_steps) *
             static_cast<std::size_t>(objects)),
      instant_(static_cast<std::size_t>(delay_steps), 0) {}

bool DelayedMeasurements::Measure(
    long long k, const UavState& uav,
    std::span<std::optional<Sighting>> out) const {
  const long long slots = delay_steps_;
  const auto slot = [&](long long step) {
    return static_cast<std::size_t>(step % slots);
  };
  const std::span<std::optional<Sighting>> now(
      taken_.data() + slot(k) * static_cast<std::size_t>(objects_),
      static_cast<std::size_t>(objects_));
  // The slot of step k - L is the one step k overwrites: deliver it first.
  for (auto& o : out) o.reset();
  const bool delivered = k >= delay_steps_ && instant_[slot(k)] != 0;
  if (delivered) {
    std::copy_n(now.begin(), std::min(out.size(), now.size()), out.begin());
  }
  instant_[slot(k)] = source_.Measure(k, uav, now) ? 1 : 0;
  return delivered;
}

}  // namespace avoidlab
