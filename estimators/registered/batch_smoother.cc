// batch_smoother: nonlinear least squares over the stored bearings
// (batch_smoother.h).

#include "avoidlab/estimators/batch_smoother.h"

#include <fmt/format.h>

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration BatchSmootherRegistration() {
  return {
      .name = "batch_smoother",
      .description =
          "Nonlinear least squares (Ceres) on the inertial position from the "
          "stored bearings, sliding window with marginal prior",
      .sections = {MakeOptionsSection<BatchSmootherOptions>()},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<BatchSmoother>(shared,
                                               own.Get<BatchSmootherOptions>());
      },
      // Measured on `avoidlab run` flights of 40-800 s (peak resident size
      // against the number of bearings), rounded up: the residual block,
      // its cost and the slot of each stored bearing. A window is
      // allocated in full when the track starts; window 0 grows.
      .memory =
          [](const EstimatorSections& own) {
            const int window = own.Get<BatchSmootherOptions>().window;
            return TrackMemory{
                .bytes_per_bearing = 512.0,
                .bearings_held = static_cast<double>(window > 0 ? window : 0),
                .setting =
                    fmt::format("estimator.smoother.window = {}", window)};
          },
  };
}

}  // namespace avoidlab::builtin
