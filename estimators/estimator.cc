#include "avoidlab/estimators/estimator.h"

#include "avoidlab/plant/spherical.h"

namespace avoidlab {

Status Estimator::ReinitializeState(const UavState& uav,
                                    const Eigen::Vector3d& position,
                                    const Eigen::Vector3d&) {
  return Reinitialize(uav, position);
}

Eigen::Vector3d Estimator::InertialVelocity(const UavState&) const {
  return Eigen::Vector3d::Zero();
}

Eigen::Matrix<double, 6, 6> Estimator::InertialStateCovariance(
    const UavState& uav) const {
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  P.topLeftCorner<3, 3>() = InertialCovariance(uav);
  return P;
}

NativeVector Estimator::NativeOfState(const UavState& uav,
                                      const Eigen::Vector3d& position,
                                      const Eigen::Vector3d&) const {
  return NativeOf(uav, position);
}

NativeVector NativeError(const Estimator& estimator, const UavState& uav,
                         const Eigen::Vector3d& position,
                         const Eigen::Vector3d& velocity) {
  const NativeEstimate native = estimator.Native();
  NativeVector e = native.x - estimator.NativeOfState(uav, position, velocity);
  for (int i = 0; i < e.size(); ++i) {
    if (native.angle[static_cast<std::size_t>(i)]) e(i) = WrapAngle(e(i));
  }
  return e;
}

}  // namespace avoidlab
