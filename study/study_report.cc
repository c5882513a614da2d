#include "avoidlab/study/study_report.h"

#include <fmt/format.h>

#include <string_view>

#include "avoidlab/study/monte_carlo.h"

namespace avoidlab {
namespace {

std::string Cell(const Proportion& p) {
  return fmt::format("{:5.1f} [{:4.1f}, {:4.1f}]", p.percent, p.lo, p.hi);
}

}  // namespace

std::string ThreadsText(int threads) {
  const int ranks = RunProcessCount();
  return ranks > 1 ? fmt::format("{} ranks x {} threads", ranks, threads)
                   : fmt::format("{} threads", threads);
}

namespace {

std::string Footer(const StudyOutcome& o) {
  const StudySummary& s = o.summary;
  std::string out = fmt::format(
      "  runs {}: ok {}, failed {}, timeouts {}; wall {:.1f} s on {}\n", s.runs,
      s.ok, s.failed, s.timeouts, o.wall_seconds, ThreadsText(o.threads));
  if (const auto note = o.summary_json.find("threads_note");
      note != o.summary_json.end() && note->is_string()) {
    out += "  (" + note->get<std::string>() + ")\n";
  }
  for (std::size_t i = 0; i < s.bands.size(); ++i) {
    const Distribution* d = s.Column(fmt::format("D{}_over_d", i + 1));
    if (!d) continue;
    out += fmt::format(
        "  obstacle {} closest approach D/d: p05 {:.2f}, median {:.2f}, p95 "
        "{:.2f} (min {:.2f}, max {:.2f})\n",
        i + 1, d->p05, d->median, d->p95, d->min, d->max);
  }
  if (const Distribution* d = s.Column("destination_miss_m")) {
    out += fmt::format(
        "  destination miss [m]: median {:.2f}, p95 {:.2f}, max {:.2f}\n",
        d->median, d->p95, d->max);
  }
  for (const auto& [reason, count] : s.failure_reasons) {
    out += fmt::format("  failed {} x: {}\n", count, reason);
  }
  if (s.runs_with_track_failures > 0) {
    out += fmt::format("  runs with a frozen track: {}\n",
                       s.runs_with_track_failures);
    for (const auto& [reason, count] : s.track_failure_reasons) {
      out += fmt::format("    {} x: {}\n", count, reason);
    }
  }
  return out;
}

}  // namespace

std::string StudyReport(const std::string& title, const StudyOutcome& outcome) {
  const StudySummary& s = outcome.summary;
  const std::size_t obstacles = s.bands.size();
  std::string out = title + "\n";
  out += "band ";
  for (std::size_t i = 0; i < obstacles; ++i) {
    out += fmt::format(" | {:^22}", fmt::format("obstacle {} [95% CI]", i + 1));
  }
  if (obstacles > 1) out += fmt::format(" | {:^22}", "all [95% CI]");
  out += "\n";
  for (int b = 0; b < kBandCount; ++b) {
    out += fmt::format("S-{}  ", b + 1);
    for (std::size_t i = 0; i < obstacles; ++i) {
      out += fmt::format(" | {:>22}", Cell(s.bands[i][b]));
    }
    if (obstacles > 1) out += fmt::format(" | {:>22}", Cell(s.all[b]));
    out += "\n";
  }
  return out + Footer(outcome);
}

std::string PaperTableReport(int table,
                             const std::vector<const PaperStudy*>& studies,
                             const std::vector<const StudyOutcome*>& outcomes) {
  std::string out;
  // Columns: (label, published, measured) triples.
  struct Column {
    std::string label;
    const BandPercents* published;
    const std::array<Proportion, kBandCount>* measured;
  };
  std::vector<Column> columns;
  std::string title;
  const long long runs = outcomes.empty() ? 0 : outcomes[0]->summary.runs;
  if (table == 2) {
    title = fmt::format(
        "Table 2: single obstacle with destination estimation ({} runs per "
        "law)",
        runs);
    for (std::size_t k = 0; k < studies.size(); ++k) {
      columns.push_back(
          {std::string(studies[k]->law == GuidanceLawKind::kDgg ? "DGG"
                                                                : "NGG"),
           &studies[k]->published[0], &outcomes[k]->summary.bands[0]});
    }
  } else {
    const PaperStudy& st = *studies[0];
    title = fmt::format(
        "Table {}: two obstacles with destination estimation, {} guidance "
        "({} runs)",
        table, st.law == GuidanceLawKind::kDgg ? "DGG" : "NGG", runs);
    columns.push_back(
        {"obstacle 1", &st.published[0], &outcomes[0]->summary.bands[0]});
    columns.push_back(
        {"obstacle 2", &st.published[1], &outcomes[0]->summary.bands[1]});
    columns.push_back({"both", &st.published[2], &outcomes[0]->summary.all});
  }
  out += title + "\n";
  out += "      ";
  for (const Column& c : columns) out += fmt::format("| {:^30} ", c.label);
  out += "\n band ";
  for (std::size_t i = 0; i < columns.size(); ++i) {
    out += fmt::format("| {:>5} {:>24} ", "paper", "measured [95% CI]");
  }
  out += "\n";
  for (int b = 0; b < kBandCount; ++b) {
    out += fmt::format(" S-{}  ", b + 1);
    for (const Column& c : columns) {
      out += fmt::format("| {:5.1f} {:>24} ", (*c.published)[b],
                         Cell((*c.measured)[b]));
    }
    out += "\n";
  }
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    out += fmt::format(" {}:\n", studies[k]->id);
    out += Footer(*outcomes[k]);
  }
  return out;
}

}  // namespace avoidlab
