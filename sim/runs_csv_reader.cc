#include "sim/runs_csv_reader.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <vector>

#include "plant/random_streams.h"
#include "plant/scenario.h"
#include "sim/run_table.h"
#include "sim/success_bands.h"

namespace avoidlab {
namespace {

// Splits one CSV row; fields may be quoted with "" for a quote.
bool SplitCsv(std::string_view row, std::vector<std::string>& fields) {
  fields.clear();
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char c = row[i];
    if (quoted) {
      if (c == '"' && i + 1 < row.size() && row[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(std::move(field));
  return !quoted;
}

// Empty = a value that does not exist (NaN in memory).
bool ParseReal(const std::string& text, double& value) {
  if (text.empty()) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const bool negative = *begin == '-';
  if (negative && std::string_view(begin + 1, end) == "nan") {
    value = -std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end;
}

template <class Integer>
bool ParseInteger(const std::string& text, Integer& value) {
  const auto [ptr, ec] =
      std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() &&
         ptr == text.data() + text.size();
}

template <std::size_t N>
bool ParseName(const std::string& text,
               const std::array<std::string_view, N>& names, int& index) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == text) {
      index = static_cast<int>(i);
      return true;
    }
  }
  return false;
}

}  // namespace

Status ParseRunsCsvRow(std::string_view row, const Config& config,
                       EpisodeResult& result) {
  const int obstacles = config.scenario.obstacles;
  const int objects = obstacles + 1;
  std::vector<std::string> f;
  if (!SplitCsv(row, f)) return Status::Error("unbalanced quotes");
  const std::size_t expected =
      5 + 5 * obstacles + objects + kBandCount * (obstacles + 1) + 5;
  if (f.size() != expected) {
    return Status::Error(fmt::format("{} fields, expected {}", f.size(),
                                     expected));
  }
  EpisodeResult r;
  std::size_t c = 0;
  bool ok = ParseInteger(f[c++], r.run);
  int status = 0;
  ok = ok && ParseName(f[c++], kRunStatusNames, status);
  r.status = static_cast<RunStatus>(status);
  ok = ok && ParseReal(f[c++], r.final_time);
  ok = ok && ParseInteger(f[c++], r.steps);
  ok = ok && ParseReal(f[c++], r.destination_miss);
  const Scenario scenario =
      DrawScenario(config.scenario,
                   RandomStreams(static_cast<std::uint64_t>(
                                     config.monte_carlo.seed),
                                 r.run));
  r.obstacles.resize(static_cast<std::size_t>(obstacles));
  for (int i = 0; i < obstacles && ok; ++i) {
    ObstacleOutcome& o = r.obstacles[static_cast<std::size_t>(i)];
    double ratio = 0.0;
    o.safety_radius = scenario.obstacles[static_cast<std::size_t>(i)]
                          .safety_radius;
    ok = ParseReal(f[c++], o.closest_approach) && ParseReal(f[c++], ratio) &&
         ParseReal(f[c++], o.time_of_closest_approach) &&
         ParseReal(f[c++], o.estimate_error_at_closest) &&
         ParseReal(f[c++], o.range_error_at_closest);
  }
  r.prerun_range_error.resize(static_cast<std::size_t>(objects));
  for (int j = 0; j < objects && ok; ++j) {
    ok = ParseReal(f[c++], r.prerun_range_error[static_cast<std::size_t>(j)]);
  }
  c += static_cast<std::size_t>(kBandCount * (obstacles + 1));  // derived
  ok = ok && ParseInteger(f[c++], r.saturated_steps);
  ok = ok && ParseInteger(f[c++], r.track_failures);
  r.reason = f[c++];
  r.track_failure_reason = f[c++];
  int code = 0;
  if (ok && !f[c].empty()) ok = ParseName(f[c], kFailureCodeNames, code);
  r.failure_code = static_cast<FailureCode>(code);
  if (!ok) return Status::Error("a field does not parse");
  result = std::move(r);
  return Status::Ok();
}

Status ReadRunsCsv(std::string_view text, std::string_view source,
                   const Config& config, RunsCsvRows& out) {
  out = RunsCsvRows{};
  const std::string header = RunsCsvHeader(config.scenario.obstacles, false);
  if (text.size() < header.size() &&
      std::string_view(header).substr(0, text.size()) == text) {
    return Status::Ok();  // the header itself was cut short: no rows
  }
  if (text.substr(0, header.size()) != header) {
    return Status::Error(fmt::format(
        "{}: the header does not match this config's runs.csv columns",
        source));
  }
  std::size_t pos = header.size();
  long long line = 1;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) break;  // a torn last row
    ++line;
    const std::string_view row = text.substr(pos, end - pos);
    EpisodeResult result;
    if (Status s = ParseRunsCsvRow(row, config, result); !s.ok()) {
      return Status::Error(
          fmt::format("{}:{}: {}", source, line, s.reason()));
    }
    const auto run = static_cast<long long>(result.run);
    if (run < 0 || run >= config.monte_carlo.runs) {
      return Status::Error(fmt::format(
          "{}:{}: run {} is outside 0..{} (monte_carlo.runs)", source, line,
          run, config.monte_carlo.runs - 1));
    }
    if (out.rows.contains(run)) {
      return Status::Error(
          fmt::format("{}:{}: run {} appears twice", source, line, run));
    }
    out.rows.emplace(run, std::make_pair(std::string(text.substr(pos, end - pos + 1)),
                                         std::move(result)));
    pos = end + 1;
  }
  out.whole_bytes = static_cast<long long>(pos);
  return Status::Ok();
}

}  // namespace avoidlab
