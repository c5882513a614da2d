#include "avoidlab/estimators/cv_ukf.h"

#include <array>

#include "avoidlab/estimators/bearing_update.h"

namespace avoidlab {
namespace {

constexpr std::array<bool, 6> kCartesianState = {false, false, false,
                                                 false, false, false};

}  // namespace

Status CvUkf::Correct(const UavState& uav, const Bearing& z, double range,
                      Vector6& x, Matrix6& P) {
  SigmaSet<kStates, kPoints> points;
  if (!DrawSigmaPoints(x, P, weights_, points)) {
    return NotPositiveDefinite(name(), "covariance before update");
  }
  SigmaSet<2, kPoints> bearings;
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector3d d = points.col(i).head<3>() - uav.position;
    if (!(d.head<2>().norm() > 0.0)) {
      return Status::Error(FailureCode::kInvalidState,
                           "cv_ukf: a sigma point's line of sight is "
                           "vertical, azimuth undefined");
    }
    bearings.col(i) = bearing().Predict(d);  // eq 6b-6c
  }
  return UnscentedBearingUpdate<kStates, kPoints>(
      name(), points, bearings, kCartesianState, weights_,
      bearing().Covariance(range), z, x, P, innovation_);
}

}  // namespace avoidlab
