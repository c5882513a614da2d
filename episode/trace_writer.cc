#include "avoidlab/episode/trace_writer.h"

#include <fmt/format.h>

#include "avoidlab/common/fields.h"
#include "avoidlab/episode/csv_cells.h"

namespace avoidlab {
namespace {

// A quantity of the truth, which a replayed log may lack: empty cells then.
void AppendTruthQuantity(std::string& out, bool truth_known,
                         const Eigen::Vector3d& v) {
  if (truth_known) {
    AppendVectorCells(out, v);
  } else {
    out += ",,,";
  }
}

}  // namespace

void TraceWriter::OnStart(const Scenario& scenario) {
  const int objects = scenario.object_count();
  csv_ = "t,phase,x,y,z,u,v,w,a_y,a_z";
  for (int j = 0; j < objects; ++j) {
    const std::string p = j == scenario.destination_index()
                              ? std::string("dest")
                              : fmt::format("ob{}", j + 1);
    csv_ += fmt::format(
        ",{0}_true_x,{0}_true_y,{0}_true_z,{0}_est_x,{0}_est_y,{0}_est_z,"
        "{0}_smooth_x,{0}_smooth_y,{0}_smooth_z,{0}_P00,{0}_P11,{0}_P22,"
        "{0}_nerr0,{0}_nerr1,{0}_nerr2",
        p);
  }
  csv_ +=
      ",critical_obstacle,side,aim_x,aim_y,aim_z,cone_a,cone_b,coasting,"
      "saturated\n";
}

void TraceWriter::OnStep(const EpisodeStep& step) {
  const Scenario& scenario = *step.scenario;
  const int objects = scenario.object_count();
  const UavState& uav = *step.uav;
  csv_ += fmt::format("{},{}", FormatReal(step.t),
                      step.closed_loop ? "closed_loop" : "prerun");
  AppendVectorCells(csv_, uav.position);
  AppendVectorCells(csv_, uav.velocity);
  csv_ += fmt::format(",{},{}", FormatReal(step.acceleration.y()),
                      FormatReal(step.acceleration.z()));
  for (int j = 0; j < objects; ++j) {
    const bool truth_known = scenario.ObjectPosition(j).allFinite();
    AppendTruthQuantity(csv_, truth_known, scenario.ObjectPosition(j));
    const Track& track = (*step.tracks)[j];
    if (track.initialized()) {
      AppendVectorCells(csv_, track.Current(uav));
      if (track.phase() == Track::Phase::kClosedLoop) {
        AppendVectorCells(csv_, track.Smoothed());
      } else {
        csv_ += ",,,";
      }
      const NativeEstimate native = track.estimator().Native();
      csv_ +=
          fmt::format(",{},{},{}", FormatReal(native.P(0, 0)),
                      FormatReal(native.P(1, 1)), FormatReal(native.P(2, 2)));
      // Native estimate minus native truth, angles wrapped (Figs 11-12).
      AppendTruthQuantity(
          csv_, truth_known,
          NativeError(track.estimator(), uav, scenario.ObjectPosition(j)));
    } else {
      csv_ += ",,,,,,,,,,,,,,,";
    }
  }
  if (step.decision) {
    const GuidanceDecision& d = *step.decision;
    csv_ += fmt::format(",{},{}", d.critical_obstacle + 1, d.side);
    AppendVectorCells(csv_, d.aiming_point);
    // The chosen obstacle's cone, when there is one: none when no obstacle
    // is critical, and none when it is undefined (inside the estimated
    // safety sphere, or V parallel to r), where guidance leaves a = b = 0.
    // A defined cone never has both zero: a - b = 1 / (c d) > 0.
    if (d.critical_obstacle >= 0 && !(d.cone_a == 0.0 && d.cone_b == 0.0)) {
      csv_ += fmt::format(",{},{}", FormatReal(d.cone_a), FormatReal(d.cone_b));
    } else {
      csv_ += ",,";
    }
    csv_ += fmt::format(",{},{}\n", d.coasting ? 1 : 0, d.saturated ? 1 : 0);
  } else {
    csv_ += ",,,,,,,,,\n";
  }
}

}  // namespace avoidlab
