#pragma once

// runs.csv: one row per run, every per-run metric, and the failure reason.
// Numbers are printed in their shortest round-trip form, so the file is
// byte-identical whenever the results are bit-identical. A value that does
// not exist is an empty cell; nan or inf only where the arithmetic produced
// one (docs/outputs.md, runs.csv, says which column is which).

#include <string>

#include "sim/episode.h"

namespace avoidlab {

// `with_metrics` (metrics.enabled) appends the failure code and the track
// metrics (RunMetricNames) after today's columns, which stay unchanged.
std::string RunsCsvHeader(int obstacles, bool with_metrics = false);
std::string RunsCsvRow(const EpisodeResult& result, bool with_metrics = false);

}  // namespace avoidlab
