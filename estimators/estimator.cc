#include "avoidlab/estimators/estimator.h"

#include "avoidlab/plant/spherical.h"

namespace avoidlab {

Eigen::Vector3d NativeError(const Estimator& estimator, const UavState& uav,
                            const Eigen::Vector3d& object) {
  const NativeEstimate native = estimator.Native();
  Eigen::Vector3d e = native.x - estimator.NativeOf(uav, object);
  for (int i = 0; i < 3; ++i) {
    if (native.angle[static_cast<std::size_t>(i)]) e(i) = WrapAngle(e(i));
  }
  return e;
}

}  // namespace avoidlab
