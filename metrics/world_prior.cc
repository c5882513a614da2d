#include "avoidlab/metrics/world_prior.h"

#include <cmath>
#include <numbers>

#include "avoidlab/metrics/cramer_rao.h"

namespace avoidlab {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kFloor = 1e-3;  // [m/s]

// The covariance of (cos a, sin a) s for s uniform in [lo, hi] and a
// uniform in [a1, a2], independent.
Eigen::Matrix2d UniformPolarCovariance(double lo, double hi, double a1,
                                       double a2) {
  const double es = 0.5 * (lo + hi);
  const double es2 = (lo * lo + lo * hi + hi * hi) / 3.0;
  const double L = a2 - a1;
  Eigen::Vector2d ec;
  Eigen::Matrix2d ecc;
  if (L > 1e-12) {
    ec << (std::sin(a2) - std::sin(a1)) / L, (std::cos(a1) - std::cos(a2)) / L;
    const double s2 = (std::sin(2 * a2) - std::sin(2 * a1)) / (4 * L);
    const double sc = (std::cos(2 * a1) - std::cos(2 * a2)) / (4 * L);
    ecc << 0.5 + s2, sc, sc, 0.5 - s2;
  } else {
    ec << std::cos(a1), std::sin(a1);
    ecc = ec * ec.transpose();
  }
  return es2 * ecc - es * es * ec * ec.transpose();
}

}  // namespace

double RangeGuessStd(const ScenarioOptions& options, double range) {
  return options.family == EncounterFamily::kScripted
             ? options.scripted.range_guess_sigma
             : RangeGuessSigma(range, options.range_guess_error);
}

Eigen::Matrix3d VelocityPriorCovariance(const ScenarioOptions& options,
                                        const Scenario& start, int obstacle,
                                        const Eigen::Vector3d& relative) {
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  if (options.family == EncounterFamily::kIntruder) {
    const IntruderOptions& in = options.intruder;
    const double heading =
        std::atan2(start.uav.velocity.y(), start.uav.velocity.x());
    P.topLeftCorner<2, 2>() = UniformPolarCovariance(
        in.speed_min, in.speed_max, heading + in.angle_min_deg * kDegree,
        heading + in.angle_max_deg * kDegree);
  } else if (options.family == EncounterFamily::kScripted) {
    const ScriptedOptions& s = options.scripted;
    const Eigen::Vector3d v =
        start.obstacles[static_cast<std::size_t>(obstacle)].velocity;
    Eigen::Vector3d along(relative.x(), relative.y(), 0.0);
    along = along.norm() > 0.0 ? along.normalized() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along);
    const double s_across = v.head<2>().norm() * s.course_sigma_deg * kDegree;
    P = s.speed_sigma * s.speed_sigma * along * along.transpose() +
        s_across * s_across * across * across.transpose() +
        s.speed_sigma * s.speed_sigma * Eigen::Vector3d::UnitZ() *
            Eigen::Vector3d::UnitZ().transpose();
  }
  P.diagonal().array() += kFloor * kFloor;
  return P;
}

}  // namespace avoidlab
