#pragma once

// A recorded bearing log as a measurement source: step k's bearings are
// the log's rows of that step; a step the log does not have is no
// measurement instant. The UAV state passed in is not used: the log's own
// UAV state is what the bearings were taken from.

#include "avoidlab/episode/bearing_log.h"
#include "avoidlab/episode/measurement_source.h"

namespace avoidlab {

class LoggedMeasurements final : public MeasurementSource {
 public:
  // Keeps a reference to `log`: it must outlive the source.
  explicit LoggedMeasurements(const BearingLog& log) : log_(log) {}
  LoggedMeasurements(BearingLog&&) = delete;

  bool Measure(long long k, const UavState& uav,
               std::span<std::optional<Sighting>> out) const override;

  // The log's step k, or null when the log has no row at step k.
  const LoggedStep* Find(long long k) const;

 private:
  const BearingLog& log_;
};

}  // namespace avoidlab
