#include "avoidlab/guidance/prerun_weave.h"

#include <cmath>
#include <numbers>

namespace avoidlab {

Eigen::Vector3d PrerunWeaveAcceleration(double amplitude, double period,
                                        double t) {
  const double phase = 2.0 * std::numbers::pi * t / period;
  return {0.0, amplitude * std::cos(phase), 0.0};
}

}  // namespace avoidlab
