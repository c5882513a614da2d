#include "avoidlab/estimators/particle_filter.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/particle_bearing_kernel.h"
#include "avoidlab/estimators/particle_weights.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {
namespace {

constexpr std::string_view kFilterName = "particle_filter";
// The initial range draw is redrawn below this fraction of the range guess
// (or below min_range, whichever is larger).
constexpr double kRangeFloorFraction = 0.1;
// Normals per particle of one draw event: azimuth, elevation, and up to six
// range draws; after the sixth the range is clamped to the floor.
constexpr std::uint64_t kNormalsPerParticle = 8;
constexpr int kRangeDraws = 6;

}  // namespace

ParticleFilter::ParticleFilter(const EstimatorBeliefs& options,
                               const ParticleFilterOptions& particle_filter)
    : options_(options),
      particle_filter_(particle_filter),
      bearing_(BearingModel::RangeDependent(options.m0, options.delta,
                                            options.width_of_view_rad())),
      streams_(options.random_key.seed, options.random_key.run),
      object_(options.random_key.object) {
  const std::size_t n =
      static_cast<std::size_t>(std::max(1, particle_filter.particles));
  const Eigen::Index rows = static_cast<Eigen::Index>(n);
  x_ = Particles::Zero(rows, 3);
  scratch_ = Particles::Zero(rows, 3);
  w_.assign(n, 0.0);
  previous_w_.assign(n, 0.0);
  azimuth_error_.assign(n, 0.0);
  elevation_error_.assign(n, 0.0);
  exponent_.assign(n, 0.0);
  inverse_variance_.assign(n, 0.0);
  uniforms_.assign(6 * n, 0.0);
  normals_.assign(3 * n, 0.0);
  // The regularised particle filter's Gaussian kernel, d = 3.
  constexpr double d = 3.0;
  bandwidth_ =
      std::pow(4.0 / ((d + 2.0) * static_cast<double>(n)), 1.0 / (d + 4.0));
  log_delta_ = std::log(options.delta);
  sigma_scale_ = options.m0 * options.width_of_view_rad() / 100.0 / 3.0;
}

std::vector<Eigen::Vector3d> ParticleFilter::particles() const {
  std::vector<Eigen::Vector3d> copy(static_cast<std::size_t>(x_.rows()));
  for (Eigen::Index i = 0; i < x_.rows(); ++i) {
    copy[static_cast<std::size_t>(i)] = x_.row(i).transpose();
  }
  return copy;
}

double ParticleFilter::allocated_bytes() const {
  const std::size_t doubles =
      static_cast<std::size_t>(x_.size() + scratch_.size()) + w_.size() +
      previous_w_.size() + azimuth_error_.size() + elevation_error_.size() +
      exponent_.size() + inverse_variance_.size() + uniforms_.size() +
      normals_.size();
  return static_cast<double>(doubles * sizeof(double));
}

double ParticleFilter::Sigma(double range) const {
  // eq 16-17: sigma = m0 (1 - delta^r) w_v / 300 (BearingNoiseSigma, to
  // rounding) with delta^r = exp(r ln delta); in the inner loop, where
  // -expm1 took a fifth of the step.
  return sigma_scale_ * (1.0 - std::exp(range * log_delta_));
}

Eigen::Matrix2d ParticleFilter::MeasurementCovariance(double range) const {
  const double sigma = Sigma(range);  // eq 28
  return Eigen::Matrix2d::Identity() * (sigma * sigma);
}

void ParticleFilter::Draw(const UavState& uav, const Bearing& bearing,
                          double range_guess, double e_r) {
  const std::uint64_t event = draw_events_++;
  // Angles: R_k of eq 28 at the range guess; range: the eq 19 variance
  // a1 e_R^2, redrawn below the floor.
  const double sigma_angle = Sigma(range_guess);
  const double sigma_range = std::sqrt(options_.a1) * e_r;
  const double range_floor =
      std::max(options_.min_range, kRangeFloorFraction * range_guess);
  const std::size_t n = w_.size();
  const StepDraws draws = streams_.Step(Stream::kEstimator, object_, event);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t base = i * kNormalsPerParticle;
    auto normal = [&](std::uint64_t k) { return draws.Normal(base + k); };
    const double theta = bearing.azimuth + sigma_angle * normal(0);
    const double phi = bearing.elevation + sigma_angle * normal(1);
    double r = range_guess + sigma_range * normal(2);
    for (int k = 1; r < range_floor && k < kRangeDraws; ++k) {
      r = range_guess + sigma_range * normal(2 + static_cast<std::uint64_t>(k));
    }
    r = std::max(r, range_floor);
    x_.row(static_cast<Eigen::Index>(i)) =
        (uav.position +
         SphericalToCartesian<double>(Eigen::Vector3d(r, theta, phi)))
            .transpose();
    w_[i] = 1.0 / static_cast<double>(n);
  }
  ess_ = static_cast<double>(n);
}

ParticleColumns ParticleFilter::Columns() const {
  return {x_.col(0).data(), x_.col(1).data(), x_.col(2).data(), w_.size()};
}

void ParticleFilter::ComputeMoments() {
  Eigen::Matrix3d cov;
  WeightedMoments(Columns(), w_.data(), mean_, cov);
  covariance_ = cov;
}

double ParticleFilter::ReweightAndNormalize(double shift) {
  const std::size_t n = w_.size();
  std::copy(w_.begin(), w_.end(), previous_w_.begin());
  double sum = ScaleWeightsByLikelihood(
      exponent_.data(), inverse_variance_.data(), shift, n, w_.data());
  if (!(sum >= std::numeric_limits<double>::min())) {
    // Every product underflowed (the particles that fit the bearing had all
    // but lost their weight): the same update in the log domain.
    double max_log_w = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      w_[i] = std::log(previous_w_[i]) + exponent_[i] +
              std::log(inverse_variance_[i]);
      max_log_w = std::max(max_log_w, w_[i]);
    }
    if (!std::isfinite(max_log_w)) return 0.0;
    sum = 0.0;
    for (double& w : w_) {
      w = std::exp(w - max_log_w);
      sum += w;
    }
  }
  if (!std::isfinite(sum)) return 0.0;
  return 1.0 / NormalizeWeights(sum, n, w_.data());
}

bool ParticleFilter::Resample(const Eigen::Matrix3d& spread) {
  const std::uint64_t event = draw_events_++;
  ++resamplings_;
  const std::size_t n = w_.size();
  // Systematic resampling: one uniform, N evenly spaced points on the
  // cumulative weights.
  const StepDraws draws = streams_.Step(Stream::kEstimator, object_, event);
  const double u0 = draws.Uniform(0);
  SystematicSelect(u0, w_, [&](std::size_t i, std::size_t j) {
    scratch_.row(static_cast<Eigen::Index>(i)) =
        x_.row(static_cast<Eigen::Index>(j));
  });
  x_.swap(scratch_);
  std::fill(w_.begin(), w_.end(), 1.0 / static_cast<double>(n));
  // Roughening: the copies of one particle would stay together forever (no
  // process noise), so each moves by the Gaussian kernel N(0, (h s)^2
  // spread); copy i by normals 1 + 3i .. 3 + 3i of the event (normal k of
  // uniforms 2k, 2k + 1, apart from the uniform 0 above), drawn together.
  const double scale = bandwidth_ * particle_filter_.bandwidth_scale;
  if (scale <= 0.0) return true;
  const Eigen::LLT<Eigen::Matrix3d> llt(spread);
  if (!spread.allFinite() || llt.info() != Eigen::Success) return false;
  const Eigen::Matrix3d L = scale * llt.matrixL().toDenseMatrix();
  draws.Uniforms(2, 6 * n, uniforms_.data());
  BoxMullerNormals(uniforms_.data(), 3 * n, normals_.data());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d z(normals_[3 * i], normals_[3 * i + 1],
                            normals_[3 * i + 2]);
    x_.row(static_cast<Eigen::Index>(i)) += (L * z).transpose();
  }
  return true;
}

Status ParticleFilter::Initialize(const UavState& uav, const Bearing& first,
                                  double range_guess) {
  if (Status s = CheckFiniteBearing(kFilterName, first, "first bearing");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(kFilterName, "UAV position");
  if (Status s = CheckRangeGuess(kFilterName, range_guess, options_.min_range);
      !s.ok()) {
    return s;
  }
  // Steps 1-2: e_R of eq 19 from the range guess, kept for Step 6.
  e_r_ = options_.RangeScale(range_guess);
  Draw(uav, first, range_guess, e_r_);
  ComputeMoments();
  if (!IsPositiveDefinite(covariance_)) {
    return NotPositiveDefinite(kFilterName, "initial particle covariance");
  }
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

Status ParticleFilter::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(kFilterName);
  if (!std::isfinite(motion.dt) || motion.dt < 0.0 ||
      !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return Status::Error(FailureCode::kNonFinite,
                         "particle_filter: invalid UAV motion");
  }
  // The object is static and the particles are inertial: nothing moves.
  // Only the mean's range from the UAV at the interval's end is checked.
  const double dt = motion.dt;
  const Eigen::Vector3d uav_end = motion.start.position +
                                  motion.start.velocity * dt +
                                  0.5 * motion.acceleration * (dt * dt);
  return CheckRangeEstimate(kFilterName, (mean_ - uav_end).norm(),
                            options_.min_range, "after predict");
}

Status ParticleFilter::Update(const UavState& uav, const Bearing& measurement) {
  if (!initialized_) return NotInitialized(kFilterName);
  if (Status s = CheckFiniteBearing(kFilterName, measurement, "measurement");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(kFilterName, "UAV position");
  const Eigen::Vector3d d_mean = mean_ - uav.position;
  if (Status s = CheckRangeEstimate(kFilterName, d_mean.norm(),
                                    options_.min_range, "before update");
      !s.ok()) {
    return s;
  }
  if (!(d_mean.head<2>().norm() > 0.0)) {
    return Status::Error(FailureCode::kInvalidState,
                         "particle_filter: estimated line of sight is "
                         "vertical, azimuth undefined");
  }
  // Per particle: the bearing error z - h(x_i) (eq 6b-6c) and the
  // Gaussian likelihood's terms with R_k at its own range (eq 28).
  const std::size_t n = w_.size();
  BearingLikelihoodTerms(Columns(), uav.position, measurement,
                         {sigma_scale_, log_delta_, options_.min_range},
                         {azimuth_error_.data(), elevation_error_.data(),
                          exponent_.data(), inverse_variance_.data()});
  // The innovation at the mean (eq 6 bearing, azimuth wrapped); S is the
  // weighted spread of the particles' bearings h_i about the mean's (h_i -
  // h_mean = nu - e_i) plus R_k at the mean's range.
  const Eigen::Vector2d nu =
      BearingModel::Innovation(measurement, bearing_.Predict(d_mean));
  const BearingSpread spread =
      SpreadOfBearings(azimuth_error_.data(), elevation_error_.data(),
                       exponent_.data(), w_.data(), nu, n);
  if (!std::isfinite(spread.largest_exponent)) {
    return NonFinite(kFilterName, "particle weights");
  }
  const double s_mean = Sigma(d_mean.norm());
  innovation_ = {
      nu, spread.spread + Eigen::Matrix2d::Identity() * (s_mean * s_mean), true,
      false};
  ess_ = ReweightAndNormalize(spread.largest_exponent);
  if (!(ess_ > 0.0)) return NonFinite(kFilterName, "particle weights");
  ComputeMoments();
  if (ess_ < particle_filter_.resample_ess * static_cast<double>(n)) {
    if (!Resample(covariance_)) {
      return NotPositiveDefinite(
          kFilterName,
          "weighted particle covariance before resampling (the cloud "
          "collapsed)");
    }
    ComputeMoments();
  }
  if (!mean_.allFinite() || !covariance_.allFinite()) {
    return NonFinite(kFilterName, "state after update");
  }
  if (!IsPositiveDefinite(covariance_)) {
    return NotPositiveDefinite(kFilterName, "particle covariance after update");
  }
  if (Status s = CheckRangeEstimate(kFilterName, (mean_ - uav.position).norm(),
                                    options_.min_range, "after update");
      !s.ok()) {
    return s;
  }
  innovation_.applied = true;
  return Status::Ok();
}

Status ParticleFilter::Reinitialize(const UavState& uav,
                                    const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized(kFilterName);
  if (!inertial_point.allFinite() || !uav.position.allFinite()) {
    return NonFinite(kFilterName, "re-initialisation point");
  }
  const Eigen::Vector3d relative = inertial_point - uav.position;
  const double range = relative.norm();
  if (Status s =
          CheckReinitializationRange(kFilterName, range, options_.min_range);
      !s.ok()) {
    return s;
  }
  // Step 6: the draw of Initialize from the point's bearing and range, with
  // the e_R of Initialize (the initial P0, as the other filters restart);
  // then the cloud is translated onto the point, which the draw's own mean
  // misses by its sampling error and the curvature of the spherical draw.
  const Eigen::Vector2d b = BearingOf<double>(relative);
  Draw(uav, Bearing{b(0), b(1)}, range, e_r_);
  ComputeMoments();
  const Eigen::Vector3d shift = inertial_point - mean_;
  x_.rowwise() += shift.transpose();
  ComputeMoments();
  if (!IsPositiveDefinite(covariance_)) {
    return NotPositiveDefinite(kFilterName,
                               "re-initialisation particle covariance");
  }
  return Status::Ok();
}

}  // namespace avoidlab
