#pragma once

// The intruder encounter family (docs/world.md, Encounter families): each
// obstacle is an aircraft on a straight line at constant speed whose closest
// point of approach (CPA) to the unavoided UAV -- the UAV flying its initial
// velocity -- is drawn, in the manner of straight-line encounter models
// (AVOIDDS: Smyers et al. 2023). At the time t_cpa after the start the
// horizontal separation is the horizontal miss distance HMD, perpendicular
// to the horizontal relative velocity (so t_cpa is the horizontal CPA),
// and the intruder is VMD above the UAV along +z. The encounter angle is
// the intruder's horizontal heading minus the UAV's (180 deg: head on);
// the intruder keeps its altitude. The side of the miss (left or right of
// the relative velocity) is a fair draw.

#include <Eigen/Core>

#include "avoidlab/common/fields.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

// Defaults: the small-UAS preset, sized to the paper's UAV (5-20 m/s) and
// safety sphere (20 m); experiments/scenarios/intruder_avoidds.toml holds
// the AVOIDDS preset (60-70 m/s aircraft).
struct IntruderOptions {
  double speed_min = 5.0;  // intruder ground speed [m/s]
  double speed_max = 15.0;
  double hmd_min = 0.0;  // horizontal miss distance [m]
  double hmd_max = 10.0;
  double vmd_min = -5.0;  // vertical miss distance [m]
  double vmd_max = 5.0;
  double angle_min_deg = 100.0;  // encounter angle [deg]
  double angle_max_deg = 260.0;
  double time_to_cpa_min = 20.0;  // [s]
  double time_to_cpa_max = 25.0;

  void DescribeFields(FieldVisitor& v);
  // Ranges, then each pair ordered (min <= max).
  Status Validate() const;
};

struct IntruderState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// The intruder of obstacle `index` against the UAV's initial state `uav`,
// from the scenario stream (keys of its own: the paper family's draws
// stay as they are).
IntruderState DrawIntruder(const IntruderOptions& options, const UavState& uav,
                           const RandomStreams& streams, int index);

}  // namespace avoidlab
