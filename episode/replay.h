#pragma once

// `avoidlab replay`: the configured estimators run open loop over a
// recorded bearing log (docs/replay.md). The log's steps drive the same
// track bank as a closed-loop episode, through the measurement seam
// (episode/logged_measurements.h); steps missing between two rows are
// predicted through with the UAV propagated by the logged acceleration.
// There is no guidance: the UAV flies as logged. Observers see the same
// EpisodeStep as in `avoidlab run` (no decision), so the trace and the
// track metrics are those of a run; without the truth of an object its
// true position is NaN and so is every error of its track.

#include "avoidlab/config/config.h"
#include "avoidlab/episode/bearing_log.h"
#include "avoidlab/episode/episode_step.h"

namespace avoidlab {

// The scenario the log stands for: the config's obstacle count and safety
// radius, the logged true positions (NaN where the log has none), the
// range guesses of the first sightings, the UAV at the log's first step.
Scenario ReplayScenario(const Config& config, const BearingLog& log);

// Replays `log` (parsed with this config's sim.dt and scenario.obstacles).
// A track failure ends the replay as a failed run, as in an episode.
EpisodeResult ReplayLog(const Config& config, const BearingLog& log,
                        EpisodeObserver* observer = nullptr);

// The per-run track metrics of objects without truth carry no error: set
// to NaN (empty runs.csv cells), their "diverged" included.
void DropMetricsWithoutTruth(const BearingLog& log, EpisodeResult& result);

}  // namespace avoidlab
