#pragma once

// A compact binary form of EpisodeResult, for sending a run's result from
// the process that ran it to the one that writes the study (MPI ranks).
// Every field goes across, the metrics and the per-step series included;
// reals are copied bit for bit (NaN payloads and -0.0 too), so a decoded
// result is bit-identical to the encoded one. Native byte order: every
// process of a job runs on the same architecture.

#include <string>
#include <string_view>

#include "sim/episode.h"

namespace avoidlab {

// Appends `result` to `out`.
void EncodeEpisodeResult(const EpisodeResult& result, std::string& out);

// Decodes one result from the front of `in` and advances `in` past it.
// False (and `result` unspecified) when `in` does not hold a whole,
// well-formed encoding.
bool DecodeEpisodeResult(std::string_view& in, EpisodeResult& result);

}  // namespace avoidlab
