// batch_smoother: nonlinear least squares over the stored bearings
// (batch_smoother.h).

#include "avoidlab/estimators/batch_smoother.h"

#include <fmt/format.h>

#include <algorithm>

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration BatchSmootherRegistration() {
  return {
      .name = "batch_smoother",
      .description =
          "Nonlinear least squares (Ceres) on the inertial position from the "
          "stored bearings: a sliding window, older bearings in bins",
      .sections = {MakeOptionsSection<BatchSmootherOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .native_components = {"x [m]", "y [m]", "z [m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<BatchSmoother>(shared,
                                               own.Get<BatchSmootherOptions>());
      },
      // Measured on `avoidlab run` flights of 40-800 s (peak resident size
      // against the number of bearings), rounded up: the residual block,
      // its cost and the slot of each stored bearing. Without a robust loss
      // the bearings share one block, so this is an upper bound. A window is
      // allocated in full when the track starts; window 0 grows. Binned
      // history grows too, one slot per bin_size bearings (the window's
      // fixed window x 512 bytes are then left out of the estimate).
      .memory =
          [](const EstimatorSections& own) {
            const BatchSmootherOptions& s = own.Get<BatchSmootherOptions>();
            if (s.window > 0 && s.history == SmootherHistory::kBinned) {
              return TrackMemory{
                  .bytes_per_bearing = 512.0 / std::max(1, s.bin_size),
                  .bearings_held = 0.0,
                  .setting = fmt::format(
                      "estimator.smoother.history = binned, bin_size = {}",
                      s.bin_size)};
            }
            return TrackMemory{.bytes_per_bearing = 512.0,
                               .bearings_held = static_cast<double>(
                                   s.window > 0 ? s.window : 0),
                               .setting = fmt::format(
                                   "estimator.smoother.window = {}", s.window)};
          },
  };
}

}  // namespace avoidlab::builtin
