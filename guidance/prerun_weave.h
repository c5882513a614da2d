#pragma once

// An observability manoeuvre during the pre-run (Step 4): instead of the
// paper's straight flight, the UAV weaves across its path with
//   a_y(t) = A cos(2 pi t / T),  a_x = a_z = 0,
// so that its lateral velocity A T / (2 pi) sin(2 pi t / T) and its lateral
// offset A (T / 2 pi)^2 (1 - cos(2 pi t / T)) are both back to zero after
// every whole period T. Bearings from an ownship at constant velocity
// cannot fix the range of an object moving at constant velocity (a scaled
// copy of the encounter gives the same bearings); an accelerating ownship
// can. A = 0 is the paper's straight pre-run.

#include <Eigen/Core>

namespace avoidlab {

// The weave's command at time t [s] for amplitude A [m/s^2] and period T [s]
// (T > 0), in F_I.
Eigen::Vector3d PrerunWeaveAcceleration(double amplitude, double period,
                                        double t);

}  // namespace avoidlab
