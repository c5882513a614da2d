// `avoidlab replay LOG`: the configured estimators open loop over a
// recorded bearing log (docs/replay.md); trace.csv as `avoidlab run`
// writes it, runs.csv with the track metrics (errors only where the log
// has the truth), manifest.json. The work is study/replay_study.h.

#include <fmt/format.h>

#include <iostream>

#include "avoidlab/cli/commands.h"
#include "avoidlab/cli/output_flags.h"
#include "avoidlab/cli/study_recording.h"
#include "avoidlab/study/replay_study.h"
#include "avoidlab/study/stop_signal.h"

namespace avoidlab {

int ReplayCommand(const SharedFlags& flags, const ReplayFlags& replay,
                  const nlohmann::json& invocation) {
  ReplayInput input;
  if (Status s = PrepareReplay(
          replay.log,
          [&flags](const Config& start, Config& config) {
            return ResolveConfig(flags, start, config);
          },
          replay.range_guess, input);
      !s.ok()) {
    return BadInput(s);
  }
  StudyDirectory dir;
  if (Status s =
          StartSingleRunOutput(flags, input.config, OutputKind::kReplay, dir);
      !s.ok()) {
    return BadInput(s);
  }
  StudyRecording recording(flags, "replay", dir.path(), input.config,
                           invocation);
  recording.SetFallback("interrupted", "stopped before its outputs");
  ReplayOutcome outcome;
  if (Status s = RunReplayStudy(input, dir, invocation, StopRequested, outcome);
      !s.ok()) {
    return Failure(s);
  }
  if (outcome.interrupted) {
    std::cerr << CommandLabel("replay") << ": interrupted; nothing written\n";
    return StopExitStatus();
  }
  const BearingLog& log = input.log;
  const EpisodeResult& result = outcome.result;
  int with_truth = 0;
  for (const auto& truth : log.truth) with_truth += truth.has_value();
  std::cout << fmt::format(
      "replay of {}: {} steps, t = {} .. {} s; {}\n  {}{}; truth for {} of "
      "{} objects\n",
      replay.log, log.steps.size(), log.steps.front().k * input.config.sim.dt,
      log.steps.back().k * input.config.sim.dt, SkippedRowsText(log.skipped),
      kRunStatusNames[static_cast<int>(result.status)],
      result.reason.empty() ? "" : " (" + result.reason + ")", with_truth,
      log.object_count());
  std::cout << "  wrote " << dir.path().string()
            << "/{trace.csv,runs.csv,manifest.json}\n";
  return kExitOk;
}

}  // namespace avoidlab
