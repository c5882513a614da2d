#include "avoidlab/episode/bearing_log_recorder.h"

#include "avoidlab/episode/bearing_log.h"

namespace avoidlab {

void BearingLogRecorder::OnStart(const Scenario& scenario) {
  comment_ = BearingLogHeaderLine(scenario.object_count() - 1, dt_) + "\n";
  table_ = Table(BearingLogSchema());
}

void BearingLogRecorder::Vector(const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) table_.Real(v(i));
}

void BearingLogRecorder::OnStep(const EpisodeStep& step) {
  if (!step.tracking) return;
  const Scenario& scenario = *step.scenario;
  const UavState& uav = *step.uav;
  auto uav_cells = [&] {
    Vector(uav.position);
    Vector(uav.velocity);
    Vector(step.acceleration);
  };
  bool any = false;
  for (int j = 0; j < static_cast<int>(step.sightings.size()); ++j) {
    const auto& sighting = step.sightings[static_cast<std::size_t>(j)];
    if (!sighting) continue;
    any = true;
    table_.Real(step.t);
    table_.Text(BearingLogObjectId(j, scenario.destination_index()));
    table_.Real(sighting->bearing.azimuth);
    table_.Real(sighting->bearing.elevation);
    table_.Real(sighting->sigma);  // unknown (NaN): an empty cell
    table_.Real(scenario.range_guesses[static_cast<std::size_t>(j)]);
    uav_cells();
    Vector(scenario.ObjectPosition(j));
  }
  // A step without sightings still carries the UAV's state and motion.
  if (!any) {
    table_.Real(step.t);
    for (int c = 0; c < 5; ++c) table_.Empty();
    uav_cells();
    for (int c = 0; c < 3; ++c) table_.Empty();
  }
}

}  // namespace avoidlab
