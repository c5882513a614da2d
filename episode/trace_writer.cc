#include "avoidlab/episode/trace_writer.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/common/fields.h"

namespace avoidlab {

void TraceWriter::Column(std::string name, bool numeric) {
  if (!columns_.empty()) csv_ += ',';
  csv_ += name;
  columns_.push_back(std::move(name));
  numeric_.push_back(numeric);
  if (!numeric) texts_.emplace_back();
}

void TraceWriter::Separator() {
  if (cell_++ > 0) csv_ += ',';
}

void TraceWriter::Real(double value) {
  Separator();
  csv_ += FormatReal(value);
  values_.push_back(value);
}

void TraceWriter::Vector(const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) Real(v(i));
}

void TraceWriter::Empty(int cells) {
  for (int i = 0; i < cells; ++i) {
    Separator();
    values_.push_back(NAN);
  }
}

void TraceWriter::Integer(long long value) {
  Separator();
  csv_ += std::to_string(value);
  values_.push_back(static_cast<double>(value));
}

void TraceWriter::Text(std::string_view value) {
  Separator();
  csv_ += value;
  texts_[text_++].emplace_back(value);
}

void TraceWriter::OnStart(const Scenario& scenario) {
  csv_.clear();
  columns_.clear();
  numeric_.clear();
  values_.clear();
  texts_.clear();
  steps_ = 0;
  Column("t");
  Column("phase", /*numeric=*/false);
  for (const char* name : {"x", "y", "z", "u", "v", "w", "a_y", "a_z"}) {
    Column(name);
  }
  for (int j = 0; j < scenario.object_count(); ++j) {
    const std::string p = j == scenario.destination_index()
                              ? std::string("dest")
                              : fmt::format("ob{}", j + 1);
    for (const char* name : {"true_x", "true_y", "true_z", "est_x", "est_y",
                             "est_z", "smooth_x", "smooth_y", "smooth_z", "P00",
                             "P11", "P22", "nerr0", "nerr1", "nerr2"}) {
      Column(p + "_" + name);
    }
  }
  for (const char* name :
       {"critical_obstacle", "side", "aim_x", "aim_y", "aim_z", "cone_a",
        "cone_b", "coasting", "saturated"}) {
    Column(name);
  }
  csv_ += '\n';
}

void TraceWriter::OnStep(const EpisodeStep& step) {
  const Scenario& scenario = *step.scenario;
  const int objects = scenario.object_count();
  const UavState& uav = *step.uav;
  cell_ = 0;
  text_ = 0;
  Real(step.t);
  Text(step.closed_loop ? "closed_loop" : "prerun");
  Vector(uav.position);
  Vector(uav.velocity);
  Real(step.acceleration.y());
  Real(step.acceleration.z());
  for (int j = 0; j < objects; ++j) {
    // A quantity of the truth, which a replayed log may lack.
    const bool truth_known = scenario.ObjectPosition(j).allFinite();
    if (truth_known) {
      Vector(scenario.ObjectPosition(j));
    } else {
      Empty(3);
    }
    const Track& track = (*step.tracks)[j];
    if (track.initialized()) {
      Vector(track.Current(uav));
      if (track.phase() == Track::Phase::kClosedLoop) {
        Vector(track.Smoothed());
      } else {
        Empty(3);
      }
      const NativeEstimate native = track.estimator().Native();
      Vector(native.P.diagonal());
      // Native estimate minus native truth, angles wrapped (Figs 11-12).
      if (truth_known) {
        Vector(NativeError(track.estimator(), uav, scenario.ObjectPosition(j)));
      } else {
        Empty(3);
      }
    } else {
      Empty(15);
    }
  }
  if (step.decision) {
    const GuidanceDecision& d = *step.decision;
    Integer(d.critical_obstacle + 1);
    Integer(d.side);
    Vector(d.aiming_point);
    // The chosen obstacle's cone, when there is one: none when no obstacle
    // is critical, and none when it is undefined (inside the estimated
    // safety sphere, or V parallel to r), where guidance leaves a = b = 0.
    // A defined cone never has both zero: a - b = 1 / (c d) > 0.
    if (d.critical_obstacle >= 0 && !(d.cone_a == 0.0 && d.cone_b == 0.0)) {
      Real(d.cone_a);
      Real(d.cone_b);
    } else {
      Empty(2);
    }
    Integer(d.coasting ? 1 : 0);
    Integer(d.saturated ? 1 : 0);
  } else {
    Empty(9);
  }
  csv_ += '\n';
  ++steps_;
}

}  // namespace avoidlab
