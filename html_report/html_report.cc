#include "avoidlab/html_report/html_report.h"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/database/study_diff.h"

namespace avoidlab {
namespace embedded {
extern const std::string_view kChartJs;
extern const std::string_view kReportJs;
extern const std::string_view kReportCss;
}  // namespace embedded

namespace {

// The tables the page draws or shows; the others (the per-step series,
// the timings) stay in the database and the folder.
const std::set<std::string>& ReportedTables() {
  static const std::set<std::string> names = {
      "runs", "bands", "paired", "estimation", "series_tgo", "trace"};
  return names;
}

// A cell as JSON: a number, null for an empty cell, and a real that is
// not finite as its CSV text ("nan", "inf", "-inf").
nlohmann::json Cell(const Table& t, std::size_t r, std::size_t k) {
  const TableColumn& c = t.schema().columns[k];
  if (c.type == CellType::kText) return t.TextOf(r, k);
  if (t.IsEmpty(r, k)) return nullptr;
  const double v = t.Number(r, k);
  if (c.type == CellType::kInteger) return std::llround(v);
  if (std::isfinite(v)) return v;
  return t.CellText(r, k);
}

nlohmann::json TableJson(const std::string& part, const Table& t) {
  nlohmann::json columns = nlohmann::json::array();
  nlohmann::json data = nlohmann::json::object();
  const TableSchema& s = t.schema();
  for (std::size_t k = 0; k < s.columns.size(); ++k) {
    const TableColumn& c = s.columns[k];
    columns.push_back({{"name", c.name},
                       {"unit", c.unit},
                       {"meaning", c.meaning},
                       {"text", c.type == CellType::kText}});
    nlohmann::json cells = nlohmann::json::array();
    for (std::size_t r = 0; r < t.rows(); ++r) cells.push_back(Cell(t, r, k));
    data[c.name] = std::move(cells);
  }
  return {{"name", s.name},   {"part", part},       {"file", s.file},
          {"rows", t.rows()}, {"columns", columns}, {"data", data}};
}

nlohmann::json BandsJson(const StudyDatabase::Contents& contents) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [part, table] : contents.tables) {
    PartBands bands;
    if (table.schema().name != "runs" || !BandsOfRuns(table, part, bands)) {
      continue;
    }
    nlohmann::json percent, lo, hi;
    for (const Proportion& p : bands.bands) {
      percent.push_back(p.percent);
      lo.push_back(p.lo);
      hi.push_back(p.hi);
    }
    out.push_back({{"part", part},
                   {"runs", bands.runs},
                   {"failed", bands.failed},
                   {"percent", percent},
                   {"lo", lo},
                   {"hi", hi}});
  }
  return out;
}

nlohmann::json TuningJson(const StudyDatabase::Contents& contents) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [part, records] : contents.evaluations) {
    const std::string header_name =
        part.empty() ? "journal_header.json" : part + "/journal_header.json";
    nlohmann::json parameters = nlohmann::json::array();
    nlohmann::json objective;
    for (const auto& [name, text] : contents.files) {
      if (name != header_name) continue;
      const nlohmann::json header = nlohmann::json::parse(text, nullptr, false);
      if (header.is_object()) {
        parameters = header.value("parameters", nlohmann::json::array());
        objective = header.value("objective", nlohmann::json());
      }
    }
    nlohmann::json evaluations = nlohmann::json::array();
    for (std::size_t seq = 0; seq < records.size(); ++seq) {
      const EvaluationRecord& r = records[seq];
      auto finite = [](double v) {
        return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
      };
      nlohmann::json physical = nlohmann::json::array();
      for (double x : r.physical) physical.push_back(finite(x));
      evaluations.push_back(
          {{"seq", seq},
           {"phase", r.phase},
           {"label", r.label},
           {"index", r.index},
           {"objective", finite(r.objective)},
           {"cpu_us_per_track_step", finite(r.cpu_us_per_track_step)},
           {"physical", physical}});
    }
    out.push_back({{"part", part},
                   {"parameters", parameters},
                   {"objective", objective},
                   {"evaluations", evaluations}});
  }
  return out;
}

// JSON inside <script>: no "<" can close the element early.
std::string ScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string HtmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string HtmlReport(const ReportStudy& study,
                       const std::string& generated_utc) {
  const StudyDatabase::Contents& c = study.contents;
  const nlohmann::json manifest =
      c.manifest.is_object() ? c.manifest : nlohmann::json::object();
  nlohmann::json differences = nlohmann::json::array();
  for (const SettingDifference& d :
       DifferingSettings(ConfigToJson(Config{}),
                         manifest.value("config", nlohmann::json()))) {
    differences.push_back({d.key, d.a, d.b});
  }
  nlohmann::json tables = nlohmann::json::array();
  for (const auto& [part, table] : c.tables) {
    if (ReportedTables().contains(table.schema().name)) {
      tables.push_back(TableJson(part, table));
    }
  }
  nlohmann::json files = nlohmann::json::object();
  for (const auto& [name, text] : c.files) {
    if (name == "report.md" || name == "tables.txt") files[name] = text;
  }
  const std::string title =
      fmt::format("avoidlab {} {}", study.command, study.label);
  const nlohmann::json data = {
      {"title", title},
      {"generated_utc", generated_utc},
      {"study",
       {{"id", study.id},
        {"command", study.command},
        {"label", study.label},
        {"directory", study.directory},
        {"status", study.status},
        {"note", c.note},
        {"started_utc", manifest.value("started_utc", "")},
        {"finished_utc", manifest.value("finished_utc", "")},
        {"wall_seconds", manifest.value("wall_seconds", 0.0)},
        {"seed", manifest.value("seed", nlohmann::json())},
        {"runs", manifest.value("runs", nlohmann::json())},
        {"threads", manifest.value("threads", nlohmann::json())},
        {"build", manifest.value("build", nlohmann::json::object())},
        {"invocation", manifest.value("invocation", nlohmann::json::array())}}},
      {"config_toml", manifest.value("config_toml", "")},
      {"config_differences", differences},
      {"tables", tables},
      {"bands", BandsJson(c)},
      {"tuning", TuningJson(c)},
      {"files", files}};
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta "
      "charset=\"utf-8\">\n<meta name=\"viewport\" "
      "content=\"width=device-width, initial-scale=1\">\n<meta "
      "name=\"generator\" content=\"avoidlab report\">\n<title>{}</title>\n"
      "<style>\n{}</style>\n</head>\n<body>\n<main id=\"report\"><h1>{}</h1>"
      "<p class=\"lede\">Loading the report...</p></main>\n"
      "<script type=\"application/json\" id=\"avoidlab-data\">{}</script>\n"
      "<script>\n{}\n</script>\n<script>\n{}</script>\n</body>\n</html>\n",
      HtmlEscaped(title), embedded::kReportCss, HtmlEscaped(title),
      ScriptSafe(
          data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)),
      embedded::kChartJs, embedded::kReportJs);
}

}  // namespace avoidlab
