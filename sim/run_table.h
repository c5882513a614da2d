#pragma once

// runs.csv: one row per run, every per-run metric, and the failure reason.
// Numbers are printed in their shortest round-trip form, so the file is
// byte-identical whenever the results are bit-identical.

#include <string>

#include "sim/episode.h"

namespace avoidlab {

std::string RunsCsvHeader(int obstacles);
std::string RunsCsvRow(const EpisodeResult& result);

}  // namespace avoidlab
