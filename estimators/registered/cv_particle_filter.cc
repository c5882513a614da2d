// cv_particle_filter: weighted particles of the object's inertial position
// and velocity, moved by the motion model and weighted by the bearing
// model (cv_particle_filter.h).

#include "avoidlab/estimators/cv_particle_filter.h"

#include <fmt/format.h>

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration CvParticleFilterRegistration() {
  return {
      .name = "cv_particle_filter",
      .description =
          "Particle filter on the object's inertial position and velocity (a "
          "moving state): eq 19 range prior and the velocity prior, each "
          "particle moved by the motion model and weighted by the bearing "
          "model, systematic resampling with Gaussian-kernel roughening",
      .sections = {MakeOptionsSection<ParticleFilterOptions>(),
                   MakeOptionsSection<MovingObjectOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kMeasurementNoise},
      .state = EstimatedState::kPositionVelocity,
      .native_components = {"x [m]", "y [m]", "z [m]", "v_x [m/s]", "v_y [m/s]",
                            "v_z [m/s]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<CvParticleFilter>(
            shared, own.Get<ParticleFilterOptions>(),
            own.Get<MovingObjectOptions>());
      },
      // The particles and their resampling copies (two 6-vectors), the
      // log-weight and the weight: 112 bytes each.
      .memory =
          [](const EstimatorSections& own) {
            const int n = own.Get<ParticleFilterOptions>().particles;
            return TrackMemory{
                .setting =
                    fmt::format("estimator.particle_filter.particles = {}", n),
                .fixed_bytes = 112.0 * static_cast<double>(n)};
          },
  };
}

}  // namespace avoidlab::builtin
