#pragma once

// Reads the rows of runs.csv / runs.partial.csv back into EpisodeResults,
// so a resumed study (or a reproduction from finished studies) is
// summarised from the same values an uninterrupted one would hold. Every
// real is written in its shortest round-trip form, so it reads back to the
// same double; the safety radius, which runs.csv holds only as D/d, is
// re-drawn from the run's random stream.

#include <map>
#include <string>
#include <string_view>

#include "common/status.h"
#include "sim/config.h"
#include "sim/episode.h"

namespace avoidlab {

// One row (without its newline) of a runs.csv written for `config`.
Status ParseRunsCsvRow(std::string_view row, const Config& config,
                       EpisodeResult& result);

// The whole rows of `text` (header first, as RunsCsvHeader writes it for
// `config`), by run index, with each row's text (newline included) kept
// byte for byte. A last row without its newline (a killed writer) is
// dropped; `whole_bytes` receives the length of the header and the whole
// rows. `source` names the file in messages.
struct RunsCsvRows {
  std::map<long long, std::pair<std::string, EpisodeResult>> rows;
  long long whole_bytes = 0;
};
Status ReadRunsCsv(std::string_view text, std::string_view source,
                   const Config& config, RunsCsvRows& out);

}  // namespace avoidlab
