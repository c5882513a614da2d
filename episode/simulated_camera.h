#pragma once

// The simulated camera as a measurement source: bearings of the scenario's
// true objects every camera period, noise of eq 16-17 from the measurement
// noise stream of (seed, run, object, step) - drawn whether or not the
// object is seen, so the world's noise does not depend on anything else
// (common random numbers). An obstacle is missed in a frame with
// probability 1 - P_D(r), by a draw of the detection stream. False alarms
// (camera.false_alarm_rate) fill the slots after the objects', as many as
// the span holds (Camera::ClutterCapacity()), from the clutter stream.

#include "avoidlab/episode/measurement_source.h"
#include "avoidlab/plant/camera.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/scenario.h"

namespace avoidlab {

class SimulatedCamera final : public MeasurementSource {
 public:
  // Keeps references to `scenario` and `streams`: they must outlive it.
  SimulatedCamera(const Scenario& scenario, const CameraOptions& options,
                  const RandomStreams& streams, int period_steps)
      : scenario_(scenario),
        camera_(options),
        streams_(streams),
        period_steps_(period_steps),
        may_miss_(options.detection_probability < 1.0 ||
                  options.detection_range_m > 0.0) {}

  // It keeps references: temporaries would dangle.
  SimulatedCamera(Scenario&&, const CameraOptions&, const RandomStreams&,
                  int) = delete;
  SimulatedCamera(const Scenario&, const CameraOptions&, RandomStreams&&,
                  int) = delete;

  bool Measure(long long k, const UavState& uav,
               std::span<std::optional<Sighting>> out) const override;

 private:
  const Scenario& scenario_;
  Camera camera_;
  const RandomStreams& streams_;
  int period_steps_;
  bool may_miss_;  // P_D < 1 somewhere: obstacles can be missed
};

}  // namespace avoidlab
