#pragma once

// One closed-loop episode (docs/design.md, One closed-loop step):
// scenario -> plant -> camera -> one track per object -> guidance -> plant.
// Only this layer and the metrics see the truth.

#include <cstdint>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode_step.h"
#include "avoidlab/record/run_record.h"

namespace avoidlab {

// Runs episode `run` of the study with seed `seed`. Never throws for a
// numerical failure: that comes back as RunStatus::kFailed with a reason.
EpisodeResult RunEpisode(const Config& config, std::uint64_t seed,
                         std::uint64_t run,
                         EpisodeObserver* observer = nullptr);

}  // namespace avoidlab
