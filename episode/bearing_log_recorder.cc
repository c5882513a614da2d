#include "avoidlab/episode/bearing_log_recorder.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/episode/bearing_log.h"
#include "avoidlab/episode/csv_cells.h"

namespace avoidlab {
void BearingLogRecorder::OnStart(const Scenario& scenario) {
  csv_ = BearingLogHeaderLine(scenario.object_count() - 1, dt_) + "\n";
  for (std::size_t c = 0; c < kBearingLogColumns.size(); ++c) {
    csv_ += fmt::format("{}{}", c ? "," : "", kBearingLogColumns[c]);
  }
  csv_ += "\n";
}

void BearingLogRecorder::OnStep(const EpisodeStep& step) {
  if (!step.tracking) return;
  const Scenario& scenario = *step.scenario;
  const UavState& uav = *step.uav;
  std::string uav_cells;
  AppendVectorCells(uav_cells, uav.position);
  AppendVectorCells(uav_cells, uav.velocity);
  AppendVectorCells(uav_cells, step.acceleration);
  const std::string t = FormatReal(step.t);
  bool any = false;
  for (int j = 0; j < static_cast<int>(step.sightings.size()); ++j) {
    const auto& sighting = step.sightings[static_cast<std::size_t>(j)];
    if (!sighting) continue;
    any = true;
    csv_ += fmt::format(
        "{},{},{},{},{},{}", t,
        BearingLogObjectId(j, scenario.destination_index()),
        FormatReal(sighting->bearing.azimuth),
        FormatReal(sighting->bearing.elevation),
        std::isnan(sighting->sigma) ? "" : FormatReal(sighting->sigma),
        FormatReal(scenario.range_guesses[static_cast<std::size_t>(j)]));
    csv_ += uav_cells;
    AppendVectorCells(csv_, scenario.ObjectPosition(j));
    csv_ += "\n";
  }
  // A step without sightings still carries the UAV's state and motion.
  if (!any) csv_ += fmt::format("{},,,,,{},,,\n", t, uav_cells);
}

}  // namespace avoidlab
