#pragma once

// A particle filter for one moving object seen by bearings only
// (docs/estimators.md, Constant-velocity particle filter): N particles of
// the object's inertial position and velocity x = [p; v] with log-weights,
// on the two models apart from any filter -- each particle moves by the
// motion model (motion_model.h: x' = F x plus a draw of its Q) and is
// weighted by the bearing model's likelihood N(z - h(p_i - X); 0,
// R(r_i)) (bearing_model.h). Initialisation draws each particle's bearing
// from the first bearing, its range from the eq 19 range prior and its
// velocity from the velocity prior (moving_object_prior.h); a low
// effective sample size resamples systematically and roughens the copies
// with a 6-D Gaussian kernel. Every draw comes from the track's own stream
// (EstimatorRandomKey, Stream::kEstimator). The particles are allocated
// once; Predict and Update allocate nothing.

#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/motion_model.h"
#include "avoidlab/estimators/moving_object_options.h"
#include "avoidlab/estimators/particle_filter_options.h"
#include "avoidlab/plant/random_streams.h"

namespace avoidlab {

class CvParticleFilter final : public Estimator {
 public:
  using Vector6 = MotionModel::Vector6;
  using Matrix6 = MotionModel::Matrix6;

  CvParticleFilter(const EstimatorBeliefs& shared,
                   const ParticleFilterOptions& particle_filter,
                   const MovingObjectOptions& model);

  std::string_view name() const override { return "cv_particle_filter"; }
  EstimatedState state() const override {
    return EstimatedState::kPositionVelocity;
  }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  // Steps 5-6: a new draw around the point (its bearing and range, the e_R
  // of Initialize, the velocity prior), translated so that its mean
  // position is the point.
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  // The same draw translated so that its mean is [position; velocity].
  Status ReinitializeState(const UavState& uav, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& velocity) override;
  Eigen::Vector3d InertialPosition(const UavState&) const override {
    return mean_.head<3>();
  }
  Eigen::Matrix3d InertialCovariance(const UavState&) const override {
    return covariance_.topLeftCorner<3, 3>();
  }
  Eigen::Vector3d InertialVelocity(const UavState&) const override {
    return mean_.tail<3>();
  }
  Eigen::Matrix<double, 6, 6> InertialStateCovariance(
      const UavState&) const override {
    return covariance_;
  }
  NativeEstimate Native() const override { return {mean_, covariance_}; }
  Eigen::Vector3d NativeOf(const UavState&,
                           const Eigen::Vector3d& object) const override {
    return object;
  }
  NativeVector NativeOfState(const UavState&, const Eigen::Vector3d& position,
                             const Eigen::Vector3d& velocity) const override;
  const Innovation& LastInnovation() const override { return innovation_; }

  int particle_count() const { return static_cast<int>(x_.size()); }
  const std::vector<Vector6>& particles() const { return x_; }
  const std::vector<double>& weights() const { return w_; }
  double effective_sample_size() const { return ess_; }
  long long resamplings() const { return resamplings_; }
  // The kernel bandwidth h = (4 / ((d + 2) N))^(1/(d + 4)), d = 6.
  double bandwidth() const { return bandwidth_; }

 private:
  void Draw(const UavState& uav, const Bearing& bearing, double range_guess);
  void ComputeMoments();
  bool Resample(const Matrix6& spread);

  EstimatorBeliefs shared_;
  ParticleFilterOptions particle_filter_;
  MovingObjectOptions model_;
  MotionModel motion_;
  BearingModel bearing_;
  RandomStreams streams_;
  std::uint64_t object_ = 0;
  // Draw events so far (initialisations, predictions with motion noise,
  // resamplings): the step counter of the next one's draws.
  std::uint64_t draw_events_ = 0;
  double bandwidth_ = 0.0;
  std::vector<Vector6> x_;        // the particles [m, m/s; F_I]
  std::vector<Vector6> scratch_;  // resampling's copies
  std::vector<double> log_w_;
  std::vector<double> w_;
  Vector6 mean_ = Vector6::Zero();
  Matrix6 covariance_ = Matrix6::Zero();
  Innovation innovation_;
  double e_r_ = 0.0;  // e_R of eq 19 [m], from Initialize
  double ess_ = 0.0;
  long long resamplings_ = 0;
  bool initialized_ = false;
};

}  // namespace avoidlab
