#pragma once

// The measurement seam of an episode: where the bearings of each step come
// from. Today's simulated camera is the first implementation; a recorded
// bearing log fits the same interface, without touching the track bank or
// guidance.

#include <limits>
#include <optional>
#include <span>

#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

// One bearing of one object, with the noise standard deviation the world
// applied to each angle (for the Cramér-Rao bound; NaN when unknown).
struct Sighting {
  Bearing bearing;
  double sigma = std::numeric_limits<double>::quiet_NaN();
};

class MeasurementSource {
 public:
  virtual ~MeasurementSource() = default;
  // The bearings of step k taken from UAV state `uav`, one slot per object
  // (obstacles first, then the destination, then any false alarms of a
  // camera with clutter, unlabelled); a slot without a bearing at
  // this step is nullopt. Returns false when step k is no measurement
  // instant at all (every slot nullopt). A source may keep state from step
  // to step (DelayedMeasurements): it is asked for every step in order,
  // by one episode, and is not shared between threads.
  virtual bool Measure(long long k, const UavState& uav,
                       std::span<std::optional<Sighting>> out) const = 0;
};

}  // namespace avoidlab
