// particle_filter: weighted particles of the inertial position, systematic
// resampling with roughening (particle_filter.h).

#include "avoidlab/estimators/particle_filter.h"

#include <fmt/format.h>

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration ParticleFilterRegistration() {
  return {
      .name = "particle_filter",
      .description =
          "Particle filter on the obstacle's inertial position: eq 19 range "
          "prior, per-particle eq 28 likelihood, systematic resampling with "
          "Gaussian-kernel roughening",
      .sections = {MakeOptionsSection<ParticleFilterOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kMeasurementNoise},
      .native_components = {"x [m]", "y [m]", "z [m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<ParticleFilter>(
            shared, own.Get<ParticleFilterOptions>());
      },
      // Per particle, allocated when the track is made: the particle and
      // its resampling copy (two 3-vectors), the weight and the weight
      // before an update, the update's four terms, and a resampling's six
      // uniforms and three normals: 168 bytes.
      .memory =
          [](const EstimatorSections& own) {
            const int n = own.Get<ParticleFilterOptions>().particles;
            return TrackMemory{
                .setting =
                    fmt::format("estimator.particle_filter.particles = {}", n),
                .fixed_bytes = 168.0 * static_cast<double>(n)};
          },
  };
}

}  // namespace avoidlab::builtin
