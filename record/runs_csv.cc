#include "avoidlab/record/runs_csv.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/not_a_number.h"

namespace avoidlab {
namespace {

std::string CsvQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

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
  FileWalker(ColumnFile file, bool with_metrics, int obstacles)
      : file_(file), with_metrics_(with_metrics), obstacles_(obstacles) {}

  void WithMetrics(bool& present,
                   const std::function<void()>& columns) override {
    if (!with_metrics_) return;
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
  int obstacles_;
};

class HeaderWriter final : public FileWalker {
 public:
  HeaderWriter(ColumnFile file, bool with_metrics)
      : FileWalker(file, with_metrics, -1) {}
  void Integer(const IntegerColumn& c, long long&) override {
    Add(c.name, c.file);
  }
  void Real(const RealColumn& c, double&) override { Add(c.name, c.file); }
  void Text(const TextColumn& c, std::string&) override {
    Add(c.name, ColumnFile::kRuns);
  }
  void Choice(const ChoiceColumn& c, int&, bool) override {
    Add(c.name, ColumnFile::kRuns);
  }
  void DerivedReal(const RealColumn& c, double) override {
    Add(c.name, c.file);
  }
  void DerivedFlag(const FlagColumn& c, bool) override {
    Add(c.name, ColumnFile::kRuns);
  }
  const std::string& text() const { return text_; }
  std::size_t columns() const { return columns_; }

 private:
  void Add(std::string_view pattern, ColumnFile file) {
    if (!InFile(file)) return;
    if (columns_++ > 0) text_ += ',';
    text_ += Name(pattern);
  }
  std::string text_;
  std::size_t columns_ = 0;
};

class RowWriter final : public FileWalker {
 public:
  RowWriter(ColumnFile file, bool with_metrics, bool measured)
      : FileWalker(file, with_metrics, -1), measured_(measured) {}
  void Integer(const IntegerColumn& c, long long& v) override {
    if (InFile(c.file)) Add(std::to_string(v));
  }
  void Real(const RealColumn& c, double& v) override {
    if (InFile(c.file)) Add(RealCell(c, v, measured_));
  }
  void Text(const TextColumn&, std::string& v) override {
    if (InFile(ColumnFile::kRuns)) Add(v.empty() ? v : CsvQuote(v));
  }
  void Choice(const ChoiceColumn& c, int& index, bool written) override {
    if (!InFile(ColumnFile::kRuns)) return;
    Add(written ? std::string(c.choices[static_cast<std::size_t>(index)])
                : std::string());
  }
  void DerivedReal(const RealColumn& c, double v) override {
    if (InFile(c.file)) Add(RealCell(c, v, measured_));
  }
  void DerivedFlag(const FlagColumn&, bool v) override {
    if (InFile(ColumnFile::kRuns)) Add(v ? "1" : "0");
  }
  std::string TakeText() { return std::move(text_) + "\n"; }

 private:
  void Add(const std::string& cell) {
    if (!first_) text_ += ',';
    first_ = false;
    text_ += cell;
  }
  bool measured_;
  bool first_ = true;
  std::string text_;
};

// Appends one record's runs.csv cells to typed columns (RunsCsvColumns);
// the first record walked names them.
class ColumnCollector final : public FileWalker {
 public:
  ColumnCollector(std::vector<TypedColumn>& columns, ColumnFile file,
                  bool with_metrics)
      : FileWalker(file, with_metrics, -1), columns_(columns) {}
  // Before each record: `measured` as Measured(record), or true for the
  // empty record that only names the columns (`add_values` false).
  void Start(bool measured, bool add_values) {
    measured_ = measured;
    add_values_ = add_values;
    next_ = 0;
  }
  void Integer(const IntegerColumn& c, long long& v) override {
    if (InFile(c.file))
      Next(c.name, TypedColumn::Kind::kInteger).integers.push_back(v);
  }
  void Real(const RealColumn& c, double& v) override {
    if (InFile(c.file)) AddReal(c, v);
  }
  void Text(const TextColumn& c, std::string& v) override {
    if (InFile(ColumnFile::kRuns)) {
      Next(c.name, TypedColumn::Kind::kText).texts.push_back(v);
    }
  }
  void Choice(const ChoiceColumn& c, int& index, bool written) override {
    if (!InFile(ColumnFile::kRuns)) return;
    Next(c.name, TypedColumn::Kind::kText)
        .texts.push_back(
            written ? std::string(c.choices[static_cast<std::size_t>(index)])
                    : std::string());
  }
  void DerivedReal(const RealColumn& c, double v) override {
    if (InFile(c.file)) AddReal(c, v);
  }
  void DerivedFlag(const FlagColumn& c, bool v) override {
    if (InFile(ColumnFile::kRuns)) {
      Next(c.name, TypedColumn::Kind::kInteger).integers.push_back(v ? 1 : 0);
    }
  }

 private:
  void AddReal(const RealColumn& c, double v) {
    Next(c.name, TypedColumn::Kind::kReal)
        .reals.push_back(RealCell(c, v, measured_).empty() ? kNaN : v);
  }
  // The next column (named on the first record); a sink for the record
  // that only names them.
  TypedColumn& Next(std::string_view pattern, TypedColumn::Kind kind) {
    if (next_ == columns_.size()) {
      columns_.push_back({Name(pattern), kind, {}, {}, {}});
    }
    TypedColumn& column = columns_[next_++];
    if (add_values_) return column;
    sink_ = TypedColumn{};
    return sink_;
  }
  std::vector<TypedColumn>& columns_;
  TypedColumn sink_;
  std::size_t next_ = 0;
  bool measured_ = true;
  bool add_values_ = true;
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
      : FileWalker(ColumnFile::kRuns, layout.with_metrics, layout.obstacles),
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

std::string RunsCsvHeader(const RunsCsvLayout& layout) {
  EpisodeResult shape = Shaped(layout);
  HeaderWriter header(ColumnFile::kRuns, layout.with_metrics);
  shape.DescribeColumns(header);
  return header.text() + "\n";
}

std::size_t RunsCsvColumnCount(const RunsCsvLayout& layout) {
  EpisodeResult shape = Shaped(layout);
  HeaderWriter header(ColumnFile::kRuns, layout.with_metrics);
  shape.DescribeColumns(header);
  return header.columns();
}

std::string RunsCsvRow(const EpisodeResult& result,
                       const RunsCsvLayout& layout) {
  EpisodeResult copy = result;  // DescribeColumns visits mutable members
  RowWriter row(ColumnFile::kRuns, layout.with_metrics, Measured(result));
  copy.DescribeColumns(row);
  return row.TakeText();
}

std::string RunsCsv(const std::vector<EpisodeResult>& results,
                    const RunsCsvLayout& layout) {
  std::string csv = RunsCsvHeader(layout);
  for (const EpisodeResult& r : results) csv += RunsCsvRow(r, layout);
  return csv;
}

std::vector<TypedColumn> RunsCsvColumns(
    const std::vector<EpisodeResult>& results, const RunsCsvLayout& layout) {
  std::vector<TypedColumn> columns;
  ColumnCollector collector(columns, ColumnFile::kRuns, layout.with_metrics);
  EpisodeResult shape = Shaped(layout);
  collector.Start(true, /*add_values=*/false);
  shape.DescribeColumns(collector);
  for (const EpisodeResult& r : results) {
    EpisodeResult copy = r;  // DescribeColumns visits mutable members
    collector.Start(Measured(r), /*add_values=*/true);
    copy.DescribeColumns(collector);
  }
  return columns;
}

std::vector<TypedColumn> TimingCsvColumns(
    const std::vector<EpisodeResult>& results) {
  std::vector<TypedColumn> columns;
  ColumnCollector collector(columns, ColumnFile::kTiming, false);
  EpisodeResult shape;
  collector.Start(true, /*add_values=*/false);
  shape.DescribeColumns(collector);
  for (const EpisodeResult& r : results) {
    EpisodeResult copy = r;
    collector.Start(true, /*add_values=*/true);
    copy.DescribeColumns(collector);
  }
  return columns;
}

std::string TimingCsv(const std::vector<EpisodeResult>& results) {
  EpisodeResult shape;
  HeaderWriter header(ColumnFile::kTiming, false);
  shape.DescribeColumns(header);
  std::string csv = header.text() + "\n";
  for (const EpisodeResult& r : results) {
    EpisodeResult copy = r;
    RowWriter row(ColumnFile::kTiming, false, true);
    copy.DescribeColumns(row);
    csv += row.TakeText();
  }
  return csv;
}

namespace {

// ParseRunsCsvRow with the layout's column count already known (a whole
// file counts it once, not once a row).
Status ParseRow(std::string_view row, const RunsCsvLayout& layout,
                std::size_t expected, EpisodeResult& result) {
  std::vector<std::string> cells;
  if (!SplitCsv(row, cells)) return Status::Error("unbalanced quotes");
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
