#pragma once

// The camera's bearings as the avionics report them: each turned by the
// navigation's attitude error of the step it is taken (NavigationError::
// Turned), before any latency delays it. The navigation error must have
// been advanced to step k before step k is measured, as the flight does.

#include "avoidlab/episode/measurement_source.h"
#include "avoidlab/plant/navigation_error.h"

namespace avoidlab {

class TurnedMeasurements final : public MeasurementSource {
 public:
  // Keeps references to both: they must outlive this source.
  TurnedMeasurements(const MeasurementSource& source,
                     const NavigationError& navigation)
      : source_(source), navigation_(navigation) {}
  TurnedMeasurements(MeasurementSource&&, const NavigationError&) = delete;
  TurnedMeasurements(const MeasurementSource&, NavigationError&&) = delete;

  bool Measure(long long k, const UavState& uav,
               std::span<std::optional<Sighting>> out) const override {
    const bool measured = source_.Measure(k, uav, out);
    for (auto& s : out) {
      if (s) s->bearing = navigation_.Turned(s->bearing);
    }
    return measured;
  }

 private:
  const MeasurementSource& source_;
  const NavigationError& navigation_;
};

}  // namespace avoidlab
