#pragma once

// A compact binary form of the run record, for sending a run's result from
// the process that ran it to the one that writes the study (MPI ranks).
// Every stored column of the record's declaration goes across (timings
// included), then the per-step series; reals are copied bit for bit (NaN
// payloads and -0.0 too), so a decoded record is bit-identical to the
// encoded one. Native byte order: every process of a job runs on the same
// architecture.

#include <string>
#include <string_view>

#include "avoidlab/record/run_record.h"

namespace avoidlab {

// Appends `result` to `out`.
void EncodeEpisodeResult(const EpisodeResult& result, std::string& out);

// Decodes one result from the front of `in` and advances `in` past it.
// False (and `result` unspecified) when `in` does not hold a whole,
// well-formed encoding.
bool DecodeEpisodeResult(std::string_view& in, EpisodeResult& result);

}  // namespace avoidlab
