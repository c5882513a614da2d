#include "avoidlab/testing/conformance_flight.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "avoidlab/plant/spherical.h"

namespace avoidlab::testing_support {

Eigen::Vector3d WeavingFlight::Acceleration(int k) {
  const double t = k * kDt;
  if (t < 10.0) return Eigen::Vector3d::Zero();
  return {0.0, 4.0 * std::sin(0.6 * (t - 10.0)),
          -2.0 * std::sin(0.4 * (t - 10.0))};
}

UavState WeavingFlight::Start() {
  UavState u;
  u.velocity = {15.0, 0.0, 0.0};
  return u;
}

Bearing BearingFrom(const Eigen::Vector3d& relative,
                    const Eigen::Vector2d& noise) {
  const Eigen::Vector2d b = BearingOf<double>(relative);
  return {WrapAngle(b(0) + noise(0)), b(1) + noise(1)};
}

bool SymmetricPositiveDefinite(const NativeMatrix& P) {
  return P.rows() == P.cols() && P.allFinite() &&
         (P - P.transpose()).norm() <= 1e-9 * P.norm() &&
         Eigen::LLT<NativeMatrix>(P).info() == Eigen::Success;
}

}  // namespace avoidlab::testing_support
