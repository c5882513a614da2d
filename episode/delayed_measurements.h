#pragma once

// Camera latency (camera.latency_s): the bearings a source takes at step k
// are delivered L steps later, at step k + L, to tracks that take them as
// measured then (a filter unaware of the delay). Until step L nothing
// arrives. The delay buffer is allocated once, at construction; the source
// must be asked for every step in order, as an episode's flight does (one
// per episode, never shared between threads).

#include <optional>
#include <vector>

#include "avoidlab/episode/measurement_source.h"

namespace avoidlab {

class DelayedMeasurements final : public MeasurementSource {
 public:
  // Keeps a reference to `source`: it must outlive this one. delay_steps
  // >= 1.
  DelayedMeasurements(const MeasurementSource& source, int delay_steps,
                      int objects);
  DelayedMeasurements(MeasurementSource&&, int, int) = delete;

  bool Measure(long long k, const UavState& uav,
               std::span<std::optional<Sighting>> out) const override;

 private:
  const MeasurementSource& source_;
  long long delay_steps_;
  int objects_;
  // Slot k mod L: the sightings taken at step k, and whether step k was a
  // measurement instant, until step k + L reads and overwrites them.
  mutable std::vector<std::optional<Sighting>> taken_;
  mutable std::vector<char> instant_;
};

}  // namespace avoidlab
