#include "avoidlab/episode/trace_writer.h"

#include <cmath>

namespace avoidlab {
namespace {

// The first three components (NaN where there are fewer).
Eigen::Vector3d FirstThree(const NativeVector& v) {
  Eigen::Vector3d out = Eigen::Vector3d::Constant(std::nan(""));
  for (int i = 0; i < 3 && i < v.size(); ++i) out(i) = v(i);
  return out;
}

}  // namespace

const TableSchema& TraceSchema() {
  using enum CellType;
  static const TableSchema schema = [] {
    const bool kWritten = false;  // a real is written as computed
    TableSchema s{"trace", "trace.csv", "one row per step of one episode", {}};
    auto real = [&s](std::string name, std::string unit, std::string meaning,
                     std::string empty = {}, bool per_object = false) {
      s.columns.push_back({std::move(name), kReal, std::move(unit),
                           std::move(meaning), kWritten, std::move(empty),
                           per_object});
    };
    real("t", "s", "time since the start of the run");
    s.columns.push_back({"phase", kText, "", "prerun or closed_loop"});
    for (const char* axis : {"x", "y", "z"}) {
      real(axis, "m", std::string("the UAV's position, ") + axis);
    }
    for (const char* axis : {"u", "v", "w"}) {
      real(axis, "m/s", std::string("the UAV's velocity, ") + axis);
    }
    real("a_y", "m/s^2", "the commanded acceleration, y");
    real("a_z", "m/s^2", "the commanded acceleration, z");
    const std::string no_truth = "the object's truth is unknown (a replay)";
    const std::string no_track = "the object's track has not started";
    for (const char* axis : {"x", "y", "z"}) {
      real(std::string("{o}_true_") + axis, "m",
           std::string("the object's true position, ") + axis, no_truth, true);
    }
    for (const char* axis : {"x", "y", "z"}) {
      real(std::string("{o}_est_") + axis, "m",
           std::string("the track's current inertial estimate, ") + axis,
           no_track, true);
    }
    for (const char* axis : {"x", "y", "z"}) {
      real(std::string("{o}_smooth_") + axis, "m",
           std::string("the smoothed estimate guidance flies on, ") + axis,
           no_track + "; the pre-run", true);
    }
    for (int i = 0; i < 3; ++i) {
      real("{o}_P" + std::to_string(i) + std::to_string(i), "",
           "the native covariance's diagonal entry " + std::to_string(i) +
               " (units of that native component, squared)",
           no_track, true);
    }
    for (int i = 0; i < 3; ++i) {
      real("{o}_nerr" + std::to_string(i), "",
           "native estimate minus native truth, component " +
               std::to_string(i) + " (angles wrapped; Figs 11-12)",
           no_track + "; " + no_truth, true);
    }
    const std::string no_decision = "the pre-run; after arrival";
    s.columns.push_back({"critical_obstacle", kInteger, "",
                         "the obstacle guidance avoids (1..N), 0 when it "
                         "steers to the destination",
                         true, no_decision});
    s.columns.push_back({"side", kInteger, "",
                         "the tangent aimed at (1 or 2), 0 for the "
                         "destination",
                         true, no_decision});
    for (const char* axis : {"x", "y", "z"}) {
      real(std::string("aim_") + axis, "m",
           std::string("the aiming point, ") + axis, no_decision);
    }
    real("cone_a", "", "the collision cone's a (eq 31)",
         no_decision + "; no obstacle critical; the cone undefined");
    real("cone_b", "", "the collision cone's b (eq 31)",
         no_decision + "; no obstacle critical; the cone undefined");
    s.columns.push_back({"coasting", kInteger, "",
                         "1 when guidance coasts (the aiming point too close "
                         "ahead)",
                         true, no_decision});
    s.columns.push_back({"saturated", kInteger, "",
                         "1 when the command hit the acceleration limit", true,
                         no_decision});
    return s;
  }();
  return schema;
}

void TraceWriter::Vector(const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) table_.Real(v(i));
}

void TraceWriter::Empty(int cells) {
  for (int i = 0; i < cells; ++i) table_.Empty();
}

void TraceWriter::OnStart(const Scenario& scenario) {
  table_ = Table(ExpandedSchema(TraceSchema(), scenario.object_count() - 1));
}

void TraceWriter::OnStep(const EpisodeStep& step) {
  const Scenario& scenario = *step.scenario;
  const int objects = scenario.object_count();
  const UavState& uav = *step.uav;
  table_.Real(step.t);
  table_.Text(step.closed_loop ? "closed_loop" : "prerun");
  Vector(uav.position);
  Vector(uav.velocity);
  table_.Real(step.acceleration.y());
  table_.Real(step.acceleration.z());
  for (int j = 0; j < objects; ++j) {
    // A quantity of the truth, which a replayed log may lack.
    const bool truth_known = scenario.ObjectPosition(j).allFinite();
    if (truth_known) {
      Vector(scenario.ObjectPosition(j));
    } else {
      Empty(3);
    }
    // The track that follows object j (with data association, any slot).
    const int slot = SlotOfObject(step, j);
    const Track* followed =
        slot >= 0 ? &(*step.tracks)[static_cast<std::size_t>(slot)] : nullptr;
    if (followed && followed->initialized()) {
      const Track& track = *followed;
      Vector(track.Current(uav));
      if (track.phase() == Track::Phase::kClosedLoop) {
        Vector(track.Smoothed());
      } else {
        Empty(3);
      }
      // The first three native components (all there are of a position
      // state).
      const NativeEstimate native = track.estimator().Native();
      Vector(FirstThree(native.P.diagonal()));
      // Native estimate minus native truth, angles wrapped (Figs 11-12).
      if (truth_known) {
        Vector(FirstThree(NativeError(track.estimator(), uav,
                                      scenario.ObjectPosition(j),
                                      scenario.ObjectVelocity(j))));
      } else {
        Empty(3);
      }
    } else {
      // The track's 12 cells (the truth's 3 are above). trace.csv wrote 15
      // here before the table was declared: 3 cells more than its header.
      Empty(12);
    }
  }
  if (step.decision) {
    const GuidanceDecision& d = *step.decision;
    table_.Integer(d.critical_obstacle + 1);
    table_.Integer(d.side);
    Vector(d.aiming_point);
    // The chosen obstacle's cone, when there is one: none when no obstacle
    // is critical, and none when it is undefined (inside the estimated
    // safety sphere, or V parallel to r), where guidance leaves a = b = 0.
    // A defined cone never has both zero: a - b = 1 / (c d) > 0.
    if (d.critical_obstacle >= 0 && !(d.cone_a == 0.0 && d.cone_b == 0.0)) {
      table_.Real(d.cone_a);
      table_.Real(d.cone_b);
    } else {
      Empty(2);
    }
    table_.Integer(d.coasting ? 1 : 0);
    table_.Integer(d.saturated ? 1 : 0);
  } else {
    Empty(9);
  }
}

}  // namespace avoidlab
