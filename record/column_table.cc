#include "avoidlab/record/column_table.h"

#include <fmt/format.h>

#include <algorithm>

#include "avoidlab/record/markdown_table.h"
#include "avoidlab/record/run_record.h"

namespace avoidlab {
namespace {

std::string_view EmptyWhen(Missing missing) {
  switch (missing) {
    case Missing::kNever:
      return "never";
    case Missing::kMeasured:
      return "nothing measured";
    case Missing::kEstimate:
      return "no value";
    case Missing::kMetric:
      return "not finite";
  }
  return "";
}

std::string_view StatisticText(Statistic statistic) {
  switch (statistic) {
    case Statistic::kNone:
      return "";
    case Statistic::kFlights:
      return "runs that did not fail";
    case Statistic::kAllRuns:
      return "every run";
  }
  return "";
}

// One row per declared column of `file`; each group's columns once, with
// their name patterns as declared.
class TableWriter final : public RecordVisitor {
 public:
  explicit TableWriter(ColumnFile file) : file_(file) {}
  void Integer(const IntegerColumn& c, long long&) override {
    if (In(c.file)) Row(c.name, "integer", "", "never", {}, c.meaning);
  }
  void Real(const RealColumn& c, double&) override { RealRow(c, "real"); }
  void Text(const TextColumn& c, std::string&) override {
    if (In(ColumnFile::kRuns)) {
      Row(c.name, "text (quoted)", "", "no text", {}, c.meaning);
    }
  }
  // The table is made from a record of a run that did not fail: a choice
  // not written there (the failure code) is empty for such runs.
  void Choice(const ChoiceColumn& c, int&, bool written) override {
    if (!In(ColumnFile::kRuns)) return;
    std::string names;
    for (std::string_view n : c.choices) {
      names += (names.empty() ? "" : ", ") + std::string(n);
    }
    Row(c.name, "one of: " + names, "",
        written ? "never" : "the run did not fail", {}, c.meaning);
  }
  void DerivedReal(const RealColumn& c, double) override {
    RealRow(c, "real, derived");
  }
  void DerivedFlag(const FlagColumn& c, bool) override {
    if (In(ColumnFile::kRuns)) {
      Row(c.name, "0 or 1, derived", "", "never", {}, c.meaning);
    }
  }
  void Group(RecordGroup, std::size_t size,
             const std::function<void(std::size_t)>& resize,
             const std::function<void(int)>& element) override {
    if (resize) resize(std::max<std::size_t>(size, 1));
    element(0);
  }
  void WithOptional(OptionalColumns set, bool&,
                    const std::function<void()>& columns) override {
    const std::string_view saved = present_;
    present_ = set == OptionalColumns::kMetrics
                   ? "metrics.enabled"
                   : "association.method = gnn, pda or jpda";
    columns();
    present_ = saved;
  }
  std::string TakeText() { return table_.Text(); }

 private:
  bool In(ColumnFile file) const {
    return file == ColumnFile::kBoth || file == file_;
  }
  void RealRow(const RealColumn& c, std::string type) {
    if (!In(c.file)) return;
    if (c.format != CellFormat::kShortest) {
      type += fmt::format(", {} decimals", static_cast<int>(c.format));
    }
    Row(c.name, type, c.unit, EmptyWhen(c.missing), StatisticText(c.statistic),
        c.meaning);
  }
  void Row(std::string_view name, std::string_view type, std::string_view unit,
           std::string_view empty, std::string_view statistic,
           std::string_view meaning) {
    table_.Row({fmt::format("`{}`", name), std::string(present_),
                std::string(type), std::string(unit), std::string(empty),
                std::string(statistic), MarkdownCell(std::string(meaning))});
  }

  ColumnFile file_;
  std::string_view present_ = "always";
  MarkdownTable table_{{"column", "present", "type", "unit", "empty when",
                        "summary.json over", "meaning"}};
};

std::string FileColumns(ColumnFile file) {
  EpisodeResult shape;
  shape.has_metrics = true;
  shape.has_association = true;
  TableWriter writer(file);
  shape.DescribeColumns(writer);
  return writer.TakeText();
}

}  // namespace

std::string RunColumnsMarkdown() {
  return "Placeholders: `{i}` obstacle 1..N; `{object}` obstacle1..obstacleN "
         "then destination, `{o}` the same as ob1..obN, dest; `{b}` band "
         "1..5; `{k}` 1, 2, 3 sigma; `{c}` native component 0, 1, 2. Empty "
         "when: *nothing measured* is a run that ended in an exception; *no "
         "value* is NaN, a value that does not exist; *not finite* is NaN "
         "or infinite. summary.json's `columns` describes a column over the "
         "runs given (finite values only).\n\n`runs.csv`:\n\n" +
         FileColumns(ColumnFile::kRuns) + "\n`timing.csv`:\n\n" +
         FileColumns(ColumnFile::kTiming);
}

}  // namespace avoidlab
