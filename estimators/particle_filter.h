#pragma once

// A particle filter for one stationary object seen by bearings only
// (docs/estimators.md, Particle filter). State: N particles x_i, the
// object's inertial position (static), with log-weights. Initialisation
// draws each particle's bearing from the first bearing with R_k of eq 28 at
// the range guess and its range from the eq 19 range prior; an update
// weights each particle by the bearing's likelihood N(z - h(x_i); 0,
// R_k(r_i)) (eq 6 bearing, eq 28 at the particle's own range), and when
// the effective sample size is low resamples systematically and roughens
// the copies with a Gaussian kernel. Every draw comes from the track's own
// stream (EstimatorRandomKey, Stream::kEstimator). The particles are stored
// by component, N x 3, and the update's arithmetic per particle runs in
// particle_bearing_kernel.h's vectorised loops; the weights are kept
// normalised and multiplied by each likelihood (in the log domain only when
// that would underflow). Everything is allocated once, in the constructor;
// Predict and Update allocate nothing.

#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/particle_bearing_kernel.h"
#include "avoidlab/estimators/particle_filter_options.h"
#include "avoidlab/plant/random_streams.h"

namespace avoidlab {

class ParticleFilter final : public Estimator {
 public:
  ParticleFilter(const EstimatorBeliefs& options,
                 const ParticleFilterOptions& particle_filter);

  std::string_view name() const override { return "particle_filter"; }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  // Steps 5-6: a new draw around the point (the bearing of the point, its
  // range, the e_R of Initialize), translated so that its mean is the point.
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  // The weighted mean and covariance of the particles.
  Eigen::Vector3d InertialPosition(const UavState&) const override {
    return mean_;
  }
  Eigen::Matrix3d InertialCovariance(const UavState&) const override {
    return covariance_;
  }
  NativeEstimate Native() const override { return {mean_, covariance_}; }
  Eigen::Vector3d NativeOf(const UavState&,
                           const Eigen::Vector3d& object) const override {
    return object;
  }
  const Innovation& LastInnovation() const override { return innovation_; }

  // The particles by component: row i is particle i [m, F_I].
  using Particles = Eigen::Matrix<double, Eigen::Dynamic, 3>;

  int particle_count() const { return static_cast<int>(x_.rows()); }
  Eigen::Vector3d particle(int i) const { return x_.row(i).transpose(); }
  // A copy of every particle, for inspection.
  std::vector<Eigen::Vector3d> particles() const;
  // The bytes of every per-particle array the track holds.
  double allocated_bytes() const;
  // Normalised weights (sum 1).
  const std::vector<double>& weights() const { return w_; }
  // The effective sample size 1 / sum w_i^2 after the last update, before
  // any resampling (N after a draw).
  double effective_sample_size() const { return ess_; }
  // Resamplings since the track was made.
  long long resamplings() const { return resamplings_; }
  // The kernel bandwidth h = (4 / ((d + 2) N))^(1/(d + 4)), d = 3.
  double bandwidth() const { return bandwidth_; }
  // R_k of eq 28 at range r (sigma of eq 16-17 on both angles).
  Eigen::Matrix2d MeasurementCovariance(double range) const;

 private:
  // Draws every particle around uav + g u(bearing): angles with R_k at g,
  // range from N(g, a1 e_r^2) redrawn below the floor.
  void Draw(const UavState& uav, const Bearing& bearing, double range_guess,
            double e_r);
  // The weighted mean and covariance of the particles.
  void ComputeMoments();
  ParticleColumns Columns() const;
  // Multiplies the weights by the likelihood terms of BearingLikelihoodTerms
  // (their largest exponent `shift`) and normalises them; returns the
  // effective sample size, or 0 when no weight is left.
  double ReweightAndNormalize(double shift);
  // Systematic resampling, then the jitter of the kernel; `spread` is the
  // weighted covariance before it. False when spread is not positive
  // definite (the cloud collapsed).
  bool Resample(const Eigen::Matrix3d& spread);
  // sigma of eq 16-17 at range r, the bearing model's in the faster form
  // of the inner loop.
  double Sigma(double range) const;

  EstimatorBeliefs options_;
  ParticleFilterOptions particle_filter_;
  BearingModel bearing_;  // eq 16-17, 28 with the shared m0, delta, w_v
  RandomStreams streams_;
  std::uint64_t object_ = 0;  // the key's object index
  // Draw events so far (initialisations and resamplings): the step
  // counter of the next one's draws.
  std::uint64_t draw_events_ = 0;
  double bandwidth_ = 0.0;
  double log_delta_ = 0.0;          // ln delta of eq 16
  double sigma_scale_ = 0.0;        // m0 w_v / 300 of eq 16-17
  Particles x_;                     // the particles [m, F_I]
  Particles scratch_;               // resampling's copies
  std::vector<double> w_;           // normalised weights
  std::vector<double> previous_w_;  // the weights before an update
  // An update's terms per particle (BearingLikelihoodOutput).
  std::vector<double> azimuth_error_, elevation_error_, exponent_,
      inverse_variance_;
  // A resampling's roughening draws: 2 uniforms per normal, 3 normals per
  // particle.
  std::vector<double> uniforms_, normals_;
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  Innovation innovation_;
  double e_r_ = 0.0;  // e_R of eq 19 [m], from Initialize
  double ess_ = 0.0;
  long long resamplings_ = 0;
  bool initialized_ = false;
};

}  // namespace avoidlab
