#include "avoidlab/estimators/cv_ekf.h"

#include "avoidlab/estimators/bearing_update.h"

namespace avoidlab {

Status CvEkf::Correct(const UavState& uav, const Bearing& z, double range,
                      Vector6& x, Matrix6& P) {
  return KalmanBearingUpdate<6>(name(), bearing(), x.head<3>() - uav.position,
                                range, z, x, P, innovation_);
}

}  // namespace avoidlab
