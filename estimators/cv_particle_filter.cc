#include "avoidlab/estimators/cv_particle_filter.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/moving_object_prior.h"
#include "avoidlab/estimators/particle_weights.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {
namespace {

constexpr std::string_view kCvParticleFilter = "cv_particle_filter";
// The initial range draw is redrawn below this fraction of the range guess
// (or below min_range, whichever is larger), at most kRangeDraws times.
constexpr double kRangeFloor = 0.1;
constexpr int kRangeDraws = 6;
// Normals per particle of one initial draw: azimuth, elevation, up to six
// ranges, three velocity components, and one whose two uniforms draw a
// uniform_speed_course prior's speed and course.
constexpr std::uint64_t kDrawNormals = 12;

}  // namespace

CvParticleFilter::CvParticleFilter(const EstimatorBeliefs& shared,
                                   const ParticleFilterOptions& particle_filter,
                                   const MovingObjectOptions& model)
    : shared_(shared),
      particle_filter_(particle_filter),
      model_(model),
      motion_(MotionBelief(model)),
      bearing_(MakeBearingModel(shared, model)),
      streams_(shared.random_key.seed, shared.random_key.run),
      object_(shared.random_key.object) {
  const std::size_t n =
      static_cast<std::size_t>(std::max(1, particle_filter.particles));
  x_.assign(n, Vector6::Zero());
  scratch_.assign(n, Vector6::Zero());
  log_w_.assign(n, 0.0);
  w_.assign(n, 0.0);
  constexpr double d = 6.0;  // the Gaussian kernel's dimension
  bandwidth_ =
      std::pow(4.0 / ((d + 2.0) * static_cast<double>(n)), 1.0 / (d + 4.0));
}

void CvParticleFilter::Draw(const UavState& uav, const Bearing& bearing,
                            double range_guess) {
  const std::uint64_t event = draw_events_++;
  const double sigma_angle = bearing_.Sigma(range_guess);
  const double sigma_range = std::sqrt(shared_.a1) * e_r_;  // eq 19
  const double floor = std::max(shared_.min_range, kRangeFloor * range_guess);
  const Eigen::Vector3d guess = SphericalToCartesian<double>(
      Eigen::Vector3d(range_guess, bearing.azimuth, bearing.elevation));
  const Eigen::Vector3d v0 = PriorVelocity(model_, uav, guess);
  const Eigen::Matrix3d Lv =
      Eigen::LLT<Eigen::Matrix3d>(PriorVelocityCovariance(model_, uav, guess))
          .matrixL()
          .toDenseMatrix();
  // prior_shape = uniform_speed_course: drawn exactly.
  const bool uniform_prior =
      model_.prior_shape == VelocityPriorShape::kUniformSpeedCourse;
  const Eigen::Vector3d along = UniformPriorDirection(model_, uav, guess);
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along);
  const double spread = model_.course_spread_deg * std::numbers::pi / 180.0;
  const double sigma_up = model_.vertical_speed_sigma > 0.0
                              ? model_.vertical_speed_sigma
                              : model_.speed_sigma;
  const StepDraws draws = streams_.Step(Stream::kEstimator, object_, event);
  const std::size_t n = x_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t base = i * kDrawNormals;
    auto normal = [&](std::uint64_t k) { return draws.Normal(base + k); };
    const double theta = bearing.azimuth + sigma_angle * normal(0);
    const double phi = bearing.elevation + sigma_angle * normal(1);
    double r = range_guess + sigma_range * normal(2);
    for (int k = 1; r < floor && k < kRangeDraws; ++k) {
      r = range_guess + sigma_range * normal(2 + static_cast<std::uint64_t>(k));
    }
    r = std::max(r, floor);
    x_[i].head<3>() = uav.position + SphericalToCartesian<double>(
                                         Eigen::Vector3d(r, theta, phi));
    if (uniform_prior) {
      // Speed and course from the uniforms of normal 11 (unused here),
      // the vertical speed from normal 10.
      const double speed =
          model_.speed_min + (model_.speed_max - model_.speed_min) *
                                 draws.Uniform(2 * (base + 11));
      const double course =
          spread * (2.0 * draws.Uniform(2 * (base + 11) + 1) - 1.0);
      x_[i].tail<3>() =
          speed * (std::cos(course) * along + std::sin(course) * across) +
          (sigma_up * normal(10)) * Eigen::Vector3d::UnitZ();
    } else {
      x_[i].tail<3>() =
          v0 + Lv * Eigen::Vector3d(normal(8), normal(9), normal(10));
    }
    log_w_[i] = -std::log(static_cast<double>(n));
    w_[i] = 1.0 / static_cast<double>(n);
  }
  ess_ = static_cast<double>(n);
}

void CvParticleFilter::ComputeMoments() {
  Vector6 mean = Vector6::Zero();
  for (std::size_t i = 0; i < x_.size(); ++i) mean += w_[i] * x_[i];
  Matrix6 cov = Matrix6::Zero();
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const Vector6 e = x_[i] - mean;
    cov.noalias() += (w_[i] * e) * e.transpose();
  }
  mean_ = mean;
  covariance_ = 0.5 * (cov + cov.transpose());
}

bool CvParticleFilter::Resample(const Matrix6& spread) {
  const std::uint64_t event = draw_events_++;
  ++resamplings_;
  const std::size_t n = x_.size();
  // Systematic resampling: one uniform, N evenly spaced points.
  const StepDraws draws = streams_.Step(Stream::kEstimator, object_, event);
  SystematicResample(draws.Uniform(0), x_, scratch_, log_w_, w_);
  // Roughening with shrinkage (Liu & West 2001): each copy is pulled
  // towards the mean by a = sqrt(1 - (h s)^2) and jittered by N(0, (h s)^2
  // spread), so the cloud keeps its mean and covariance instead of growing
  // by (h s)^2 at every resampling; normals 1.. of the event.
  const double scale =
      std::min(bandwidth_ * particle_filter_.bandwidth_scale, 1.0);
  if (scale <= 0.0) return true;
  const Eigen::LLT<Matrix6> llt(spread);
  if (!spread.allFinite() || llt.info() != Eigen::Success) return false;
  const Matrix6 L = scale * llt.matrixL().toDenseMatrix();
  const double shrink = std::sqrt(1.0 - scale * scale);
  for (std::size_t i = 0; i < n; ++i) {
    x_[i] = mean_ + shrink * (x_[i] - mean_);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t base = 1 + 3 * i;
    Vector6 z;
    for (int k = 0; k < 3; ++k) {
      z.segment<2>(2 * k) =
          draws.NormalPair(base + static_cast<std::uint64_t>(k));
    }
    x_[i] += L * z;
  }
  return true;
}

Status CvParticleFilter::Initialize(const UavState& uav, const Bearing& first,
                                    double range_guess) {
  if (Status s = CheckFiniteBearing(kCvParticleFilter, first, "first bearing");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite())
    return NonFinite(kCvParticleFilter, "UAV position");
  if (Status s =
          CheckRangeGuess(kCvParticleFilter, range_guess, shared_.min_range);
      !s.ok()) {
    return s;
  }
  e_r_ = shared_.RangeScale(range_guess);  // eq 19, kept for Step 6
  Draw(uav, first, range_guess);
  ComputeMoments();
  if (!IsPositiveDefinite(covariance_)) {
    return NotPositiveDefinite(kCvParticleFilter,
                               "initial particle covariance");
  }
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

Status CvParticleFilter::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(kCvParticleFilter);
  const double dt = motion.dt;
  if (!std::isfinite(dt) || dt < 0.0 || !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return Status::Error(FailureCode::kNonFinite,
                         "cv_particle_filter: invalid UAV motion");
  }
  // Every particle by the motion model: x' = F x + L w, L L^T = Q(dt).
  const Matrix6 F = motion_.belief().Transition(dt);
  const Matrix6 Q = motion_.belief().Noise(dt);
  const bool noisy = dt > 0.0 && Q.diagonal().maxCoeff() > 0.0;
  if (noisy) {
    const std::uint64_t event = draw_events_++;
    const Eigen::LLT<Matrix6> llt(Q);
    if (llt.info() != Eigen::Success) {
      return NotPositiveDefinite(kCvParticleFilter, "motion noise Q");
    }
    const Matrix6 L = llt.matrixL().toDenseMatrix();
    const StepDraws draws = streams_.Step(Stream::kEstimator, object_, event);
    for (std::size_t i = 0; i < x_.size(); ++i) {
      Vector6 z;
      for (int k = 0; k < 3; ++k) {
        z.segment<2>(2 * k) =
            draws.NormalPair(3 * i + static_cast<std::uint64_t>(k));
      }
      x_[i] = F * x_[i] + L * z;
    }
  } else {
    for (Vector6& x : x_) x = F * x;
  }
  ComputeMoments();
  if (!mean_.allFinite() || !covariance_.allFinite()) {
    return NonFinite(kCvParticleFilter, "state after predict");
  }
  const Eigen::Vector3d uav_end = motion.start.position +
                                  motion.start.velocity * dt +
                                  0.5 * motion.acceleration * (dt * dt);
  return CheckRangeEstimate(kCvParticleFilter,
                            (mean_.head<3>() - uav_end).norm(),
                            shared_.min_range, "after predict");
}

Status CvParticleFilter::Update(const UavState& uav,
                                const Bearing& measurement) {
  if (!initialized_) return NotInitialized(kCvParticleFilter);
  if (Status s =
          CheckFiniteBearing(kCvParticleFilter, measurement, "measurement");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite())
    return NonFinite(kCvParticleFilter, "UAV position");
  const Eigen::Vector3d d_mean = mean_.head<3>() - uav.position;
  if (Status s = CheckRangeEstimate(kCvParticleFilter, d_mean.norm(),
                                    shared_.min_range, "before update");
      !s.ok()) {
    return s;
  }
  if (!(d_mean.head<2>().norm() > 0.0)) {
    return Status::Error(FailureCode::kInvalidState,
                         "cv_particle_filter: estimated line of sight is "
                         "vertical, azimuth undefined");
  }
  // The innovation at the mean; S is the weighted spread of the particles'
  // bearings plus R at the mean's range.
  const double max_log_w = AddBearingLogLikelihood(
      bearing_, x_, w_, uav.position, mean_.head<3>(), measurement,
      shared_.min_range, [&](double r) { return bearing_.Sigma(r); }, log_w_,
      innovation_);
  const std::size_t n = x_.size();
  if (!std::isfinite(max_log_w))
    return NonFinite(kCvParticleFilter, "particle weights");
  ess_ = NormalizeLogWeights(log_w_, w_, max_log_w);
  ComputeMoments();
  if (ess_ < particle_filter_.resample_ess * static_cast<double>(n)) {
    if (!Resample(covariance_)) {
      return NotPositiveDefinite(kCvParticleFilter,
                                 "weighted particle covariance before "
                                 "resampling (the cloud collapsed)");
    }
    ComputeMoments();
  }
  if (!mean_.allFinite() || !covariance_.allFinite()) {
    return NonFinite(kCvParticleFilter, "state after update");
  }
  if (!IsPositiveDefinite(covariance_)) {
    return NotPositiveDefinite(kCvParticleFilter,
                               "particle covariance after update");
  }
  if (Status s = CheckRangeEstimate(kCvParticleFilter,
                                    (mean_.head<3>() - uav.position).norm(),
                                    shared_.min_range, "after update");
      !s.ok()) {
    return s;
  }
  innovation_.applied = true;
  return Status::Ok();
}

Status CvParticleFilter::Reinitialize(const UavState& uav,
                                      const Eigen::Vector3d& inertial_point) {
  return ReinitializeState(
      uav, inertial_point,
      PriorVelocity(model_, uav, inertial_point - uav.position));
}

Status CvParticleFilter::ReinitializeState(const UavState& uav,
                                           const Eigen::Vector3d& position,
                                           const Eigen::Vector3d& velocity) {
  if (!initialized_) return NotInitialized(kCvParticleFilter);
  if (Status s =
          CheckStateReinitialization(kCvParticleFilter, uav.position, position,
                                     velocity, shared_.min_range);
      !s.ok()) {
    return s;
  }
  const Eigen::Vector3d relative = position - uav.position;
  const double range = relative.norm();
  const Eigen::Vector2d b = BearingOf<double>(relative);
  Draw(uav, Bearing{b(0), b(1)}, range);
  ComputeMoments();
  // The draw translated so that its mean is the state given.
  Vector6 target;
  target << position, velocity;
  const Vector6 shift = target - mean_;
  for (Vector6& x : x_) x += shift;
  ComputeMoments();
  if (!IsPositiveDefinite(covariance_)) {
    return NotPositiveDefinite(kCvParticleFilter,
                               "re-initialisation particle covariance");
  }
  return Status::Ok();
}

NativeVector CvParticleFilter::NativeOfState(
    const UavState&, const Eigen::Vector3d& position,
    const Eigen::Vector3d& velocity) const {
  NativeVector x(6);
  x << position, velocity;
  return x;
}

}  // namespace avoidlab
