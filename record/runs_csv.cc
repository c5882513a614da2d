#include "avoidlab/record/runs_csv.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/not_a_number.h"

namespace avoidlab {
namespace {

std::string RealText(double v, CellFormat format) {
  switch (format) {
    case CellFormat::kFixed4:
      return fmt::format("{:.4f}", v);
    case CellFormat::kFixed6:
      return fmt::format("{:.6f}", v);
    case CellFormat::kShortest:
      break;
  }
  return FormatReal(v);
}

// The cell of a real under its column's rules for what does not exist
// (record/record_visitor.h, Missing); `measured` is false for a run that
// ended in an exception.
std::string RealCell(const RealColumn& c, double v, bool measured) {
  switch (c.missing) {
    case Missing::kNever:
      return RealText(v, c.format);
    case Missing::kMeasured:
      return measured ? RealText(v, c.format) : std::string();
    case Missing::kEstimate:
      return measured && !std::isnan(v) ? RealText(v, c.format) : std::string();
    case Missing::kMetric:
      return std::isfinite(v) ? RealText(v, c.format) : std::string();
  }
  return std::string();
}

// Walks the columns of one file, the metric columns only when the layout
// has them. `obstacles` >= 0 sizes the groups (a reader); -1 keeps the
// record's sizes.
class FileWalker : public ColumnWalker {
 public:
  FileWalker(ColumnFile file, const RunsCsvLayout& layout, int obstacles)
      : file_(file),
        with_metrics_(layout.with_metrics),
        with_association_(layout.with_association),
        obstacles_(obstacles) {}

  void WithOptional(OptionalColumns set, bool& present,
                    const std::function<void()>& columns) override {
    if (!(set == OptionalColumns::kMetrics ? with_metrics_
                                           : with_association_)) {
      return;
    }
    if (obstacles_ >= 0) present = true;  // a reader: the row has them
    columns();
  }

 protected:
  long long GroupSize(RecordGroup group) override {
    if (obstacles_ < 0) return -1;
    return group == RecordGroup::kObject ? obstacles_ + 1 : obstacles_;
  }
  bool InFile(ColumnFile file) const {
    return file == ColumnFile::kBoth || file == file_;
  }

 private:
  ColumnFile file_;
  bool with_metrics_;
  bool with_association_;
  int obstacles_;
};

// The columns of one file as a table schema: each column's expanded name,
// its type, unit and meaning, and the cell rules of RealCell.
class SchemaBuilder final : public FileWalker {
 public:
  SchemaBuilder(ColumnFile file, const RunsCsvLayout& layout,
                TableSchema& schema)
      : FileWalker(file, layout, -1), schema_(schema) {}
  void Integer(const IntegerColumn& c, long long&) override {
    if (InFile(c.file)) Add(c.name, CellType::kInteger, "", c.meaning);
  }
  void Real(const RealColumn& c, double&) override { AddReal(c); }
  void Text(const TextColumn& c, std::string&) override {
    if (!InFile(ColumnFile::kRuns)) return;
    Add(c.name, CellType::kText, "", c.meaning).quoted = true;
  }
  void Choice(const ChoiceColumn& c, int&, bool) override {
    if (InFile(ColumnFile::kRuns)) Add(c.name, CellType::kText, "", c.meaning);
  }
  void DerivedReal(const RealColumn& c, double) override { AddReal(c); }
  void DerivedFlag(const FlagColumn& c, bool) override {
    if (InFile(ColumnFile::kRuns)) {
      Add(c.name, CellType::kInteger, "", c.meaning);
    }
  }

 private:
  TableColumn& Add(std::string_view pattern, CellType type,
                   std::string_view unit, std::string_view meaning) {
    TableColumn column;
    column.name = Name(pattern);
    column.type = type;
    column.unit = unit;
    column.meaning = meaning;
    // RealCell decides what is empty; a real given is written as computed.
    column.non_finite_is_empty = false;
    schema_.columns.push_back(std::move(column));
    return schema_.columns.back();
  }
  void AddReal(const RealColumn& c) {
    if (!InFile(c.file)) return;
    TableColumn& column = Add(c.name, CellType::kReal, c.unit, c.meaning);
    column.format = c.format;
    column.statistic = c.statistic;
  }
  TableSchema& schema_;
};

// One record's cells of one file, appended to a table of its schema.
class RowFiller final : public FileWalker {
 public:
  RowFiller(ColumnFile file, const RunsCsvLayout& layout, bool measured,
            Table& table)
      : FileWalker(file, layout, -1), measured_(measured), table_(table) {}
  void Integer(const IntegerColumn& c, long long& v) override {
    if (InFile(c.file)) table_.Integer(v);
  }
  void Real(const RealColumn& c, double& v) override { AddReal(c, v); }
  void Text(const TextColumn&, std::string& v) override {
    if (InFile(ColumnFile::kRuns)) table_.Text(v);
  }
  void Choice(const ChoiceColumn& c, int& index, bool written) override {
    if (!InFile(ColumnFile::kRuns)) return;
    if (written) {
      table_.Text(c.choices[static_cast<std::size_t>(index)]);
    } else {
      table_.Empty();
    }
  }
  void DerivedReal(const RealColumn& c, double v) override { AddReal(c, v); }
  void DerivedFlag(const FlagColumn&, bool v) override {
    if (InFile(ColumnFile::kRuns)) table_.Integer(v ? 1 : 0);
  }

 private:
  void AddReal(const RealColumn& c, double v) {
    if (!InFile(c.file)) return;
    if (RealCell(c, v, measured_).empty()) {
      table_.Empty();
    } else {
      table_.Real(v);
    }
  }
  bool measured_;
  Table& table_;
};

// Empty = a value that does not exist (NaN in memory).
bool ParseReal(const std::string& text, double& value) {
  if (text.empty()) {
    value = kNaN;
    return true;
  }
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (text == "-nan") {
    value = -kNaN;
    return true;
  }
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end;
}

bool ParseInteger(const std::string& text, long long& value) {
  const auto [ptr, ec] =
      std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && ptr == text.data() + text.size();
}

class RowReader final : public FileWalker {
 public:
  RowReader(const std::vector<std::string>& cells, const RunsCsvLayout& layout)
      : FileWalker(ColumnFile::kRuns, layout, layout.obstacles),
        cells_(cells) {}
  void Integer(const IntegerColumn& c, long long& v) override {
    if (!InFile(c.file)) return;
    const std::string& cell = Next();
    if (!ParseInteger(cell, v)) Fail(c.name, cell, "an integer");
  }
  void Real(const RealColumn& c, double& v) override {
    if (!InFile(c.file)) return;
    const std::string& cell = Next();
    if (!ParseReal(cell, v)) Fail(c.name, cell, "a number");
  }
  void Text(const TextColumn&, std::string& v) override { v = Next(); }
  void Choice(const ChoiceColumn& c, int& index, bool written) override {
    const std::string& cell = Next();
    index = 0;
    if (cell.empty() && !written) return;  // a code of a run that did not fail
    for (std::size_t i = 0; i < c.choices.size(); ++i) {
      if (c.choices[i] == cell) {
        index = static_cast<int>(i);
        return;
      }
    }
    Fail(c.name, cell, "one of its names");
  }
  void DerivedReal(const RealColumn& c, double) override {
    if (InFile(c.file)) Next();
  }
  void DerivedFlag(const FlagColumn&, bool) override { Next(); }
  const Status& status() const { return status_; }

 private:
  const std::string& Next() { return cells_[next_++]; }
  void Fail(std::string_view pattern, const std::string& cell,
            std::string_view expected) {
    if (!status_.ok()) return;
    status_ = Status::Error(fmt::format("column {}: '{}' is not {}",
                                        Name(pattern), cell, expected));
  }
  const std::vector<std::string>& cells_;
  std::size_t next_ = 0;
  Status status_;
};

// An empty record with the groups of `layout`.
EpisodeResult Shaped(const RunsCsvLayout& layout) {
  EpisodeResult r;
  r.obstacles.resize(static_cast<std::size_t>(layout.obstacles));
  r.tracks.resize(static_cast<std::size_t>(layout.obstacles + 1));
  return r;
}

}  // namespace

TableSchema RunsSchema(const RunsCsvLayout& layout) {
  TableSchema schema{"runs",
                     "runs.csv",
                     "one row per run: every per-run value and the failure "
                     "reason (the run record)",
                     {}};
  EpisodeResult shape = Shaped(layout);
  SchemaBuilder builder(ColumnFile::kRuns, layout, schema);
  shape.DescribeColumns(builder);
  return schema;
}

TableSchema TimingSchema() {
  TableSchema schema{"timing",
                     "timing.csv",
                     "one row per run: its measured CPU and estimator time "
                     "(not deterministic)",
                     {}};
  EpisodeResult shape;
  SchemaBuilder builder(ColumnFile::kTiming, RunsCsvLayout{}, schema);
  shape.DescribeColumns(builder);
  return schema;
}

Table RunsTable(const std::vector<EpisodeResult>& results,
                const RunsCsvLayout& layout) {
  Table table(RunsSchema(layout));
  for (const EpisodeResult& r : results) {
    EpisodeResult copy = r;  // DescribeColumns visits mutable members
    RowFiller filler(ColumnFile::kRuns, layout, Measured(r), table);
    copy.DescribeColumns(filler);
  }
  return table;
}

Table TimingTable(const std::vector<EpisodeResult>& results) {
  Table table(TimingSchema());
  for (const EpisodeResult& r : results) {
    EpisodeResult copy = r;
    RowFiller filler(ColumnFile::kTiming, RunsCsvLayout{}, true, table);
    copy.DescribeColumns(filler);
  }
  return table;
}

std::string RunsCsvHeader(const RunsCsvLayout& layout) {
  return TableCsv(Table(RunsSchema(layout)));
}

std::size_t RunsCsvColumnCount(const RunsCsvLayout& layout) {
  return RunsSchema(layout).columns.size();
}

std::string RunsCsvRow(const EpisodeResult& result,
                       const RunsCsvLayout& layout) {
  const std::string csv = TableCsv(RunsTable({result}, layout));
  return csv.substr(csv.find('\n') + 1);
}

std::string RunsCsv(const std::vector<EpisodeResult>& results,
                    const RunsCsvLayout& layout) {
  return TableCsv(RunsTable(results, layout));
}

std::string TimingCsv(const std::vector<EpisodeResult>& results) {
  return TableCsv(TimingTable(results));
}

namespace {

// ParseRunsCsvRow with the layout's column count already known (a whole
// file counts it once, not once a row).
Status ParseRow(std::string_view row, const RunsCsvLayout& layout,
                std::size_t expected, EpisodeResult& result) {
  std::vector<std::string> cells;
  if (!SplitCsvRow(row, cells)) return Status::Error("unbalanced quotes");
  if (cells.size() != expected) {
    return Status::Error(
        fmt::format("{} fields, expected {}", cells.size(), expected));
  }
  EpisodeResult r;
  RowReader reader(cells, layout);
  r.DescribeColumns(reader);
  if (!reader.status().ok()) return reader.status();
  result = std::move(r);
  return Status::Ok();
}

}  // namespace

Status ParseRunsCsvRow(std::string_view row, const RunsCsvLayout& layout,
                       EpisodeResult& result) {
  return ParseRow(row, layout, RunsCsvColumnCount(layout), result);
}

Status ReadRunsCsv(std::string_view text, std::string_view source,
                   const RunsCsvLayout& layout, long long runs,
                   RunsCsvRows& out) {
  out = RunsCsvRows{};
  const std::string header = RunsCsvHeader(layout);
  if (text.size() < header.size() &&
      std::string_view(header).substr(0, text.size()) == text) {
    return Status::Ok();  // the header itself was cut short: no rows
  }
  if (text.substr(0, header.size()) != header) {
    return Status::Error(fmt::format(
        "{}: the header does not match this config's runs.csv columns",
        source));
  }
  const std::size_t columns = RunsCsvColumnCount(layout);
  std::size_t pos = header.size();
  long long line = 1;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) break;  // a torn last row
    ++line;
    EpisodeResult result;
    if (Status s =
            ParseRow(text.substr(pos, end - pos), layout, columns, result);
        !s.ok()) {
      return Status::Error(fmt::format("{}:{}: {}", source, line, s.reason()));
    }
    const auto run = static_cast<long long>(result.run);
    if (run < 0 || run >= runs) {
      return Status::Error(
          fmt::format("{}:{}: run {} is outside 0..{} (monte_carlo.runs)",
                      source, line, run, runs - 1));
    }
    if (out.rows.contains(run)) {
      return Status::Error(
          fmt::format("{}:{}: run {} appears twice", source, line, run));
    }
    out.rows.emplace(
        run, std::make_pair(std::string(text.substr(pos, end - pos + 1)),
                            std::move(result)));
    pos = end + 1;
  }
  out.whole_bytes = static_cast<long long>(pos);
  return Status::Ok();
}

}  // namespace avoidlab
