#pragma once

// An output table declared once. A TableSchema names every column with its
// type, unit and meaning, what a value that does not exist is, and which
// runs summary.json describes it over (as the run record's columns do,
// record/record_visitor.h); a Table holds the rows' typed cells. One writer
// renders any table: as CSV (the files), as JSON, as the Markdown of the
// docs' column tables, and as rows of the study database. (runs.csv and
// timing.csv have the run record's own declaration.)

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/record/record_visitor.h"

namespace avoidlab {

enum class CellType { kText = 0, kInteger = 1, kReal = 2 };

struct TableColumn {
  std::string name;  // "rmse_m"; with per_object, a pattern: "{o}_true_x"
  CellType type = CellType::kReal;
  std::string unit;  // "m", "%", "" for none
  std::string meaning;
  // A real that is not finite: an empty cell (a value that does not
  // exist), or written as computed ("nan", "inf").
  bool non_finite_is_empty = true;
  // When a cell may be empty, in words ("" for never; an empty non-finite
  // real says itself).
  std::string empty_when = {};
  // Repeated per object, {o} standing for ob1..obN, then dest.
  bool per_object = false;
  // Which runs summary.json describes it over (kNone: it does not).
  Statistic statistic = Statistic::kNone;
  // A real's text: shortest round-trip, or fixed decimals (timings).
  CellFormat format = CellFormat::kShortest;
  // A text that is not empty is always quoted (runs.csv's reason).
  bool quoted = false;
};

struct TableSchema {
  std::string name;  // "bands": also the database table's
  std::string file;  // "bands.csv"
  std::string meaning;
  std::vector<TableColumn> columns;
};

// The schema with each per-object column repeated for `obstacles` + 1
// objects in place (the order trace.csv writes them: every column of ob1,
// then of ob2, ..., then of dest).
TableSchema ExpandedSchema(const TableSchema& schema, int obstacles);

class Table {
 public:
  // `schema` has no per-object pattern left (ExpandedSchema).
  explicit Table(TableSchema schema);

  // The cells of a row, in column order, each of its column's type.
  void Text(std::string_view value);
  void Integer(long long value);
  void Real(double value);
  // A cell that does not exist (NaN in memory).
  void Empty();

  const TableSchema& schema() const { return schema_; }
  std::size_t rows() const { return rows_; }
  // The numeric (integer and real) columns' indices, and their cells row
  // by row in one buffer (rows() x that many, NaN where a cell is empty).
  const std::vector<std::size_t>& numeric_columns() const { return numeric_; }
  const std::vector<double>& numbers() const { return numbers_; }
  // One list per text column, in column order.
  const std::vector<std::vector<std::string>>& texts() const { return texts_; }

  bool IsEmpty(std::size_t row, std::size_t column) const;
  double Number(std::size_t row, std::size_t column) const;
  const std::string& TextOf(std::size_t row, std::size_t column) const;
  // The cell's CSV text.
  std::string CellText(std::size_t row, std::size_t column) const;

 private:
  const TableColumn& Next(CellType type);
  void Advance();
  TableSchema schema_;
  std::vector<std::size_t> slot_;  // per column: its index among numbers
                                   // or among texts
  std::vector<std::size_t> numeric_;
  std::vector<double> numbers_;
  std::vector<char> empty_;  // per numeric cell
  std::vector<std::vector<std::string>> texts_;
  std::size_t rows_ = 0;
  std::size_t next_ = 0;  // the next cell's column
};

// The header and every row. A text with a comma, a quote or a newline is
// quoted (none of the tables' texts has one).
std::string TableCsv(const Table& table);
// {"table": name, "columns": [{name, type, unit, meaning}...], "rows":
// [[cell, ...], ...]} with null for an empty or non-finite cell.
nlohmann::json TableJson(const Table& table);
// The docs' column table of a schema (Markdown).
std::string TableColumnsMarkdown(const TableSchema& schema);

// Splits one CSV row; a field may be quoted, with "" for a quote. False
// for an unbalanced quote.
bool SplitCsvRow(std::string_view row, std::vector<std::string>& fields);

// Reads TableCsv's text back into a table of `schema` (a schema with
// per-object columns is expanded to the header's object count). Errors
// name `source`, the line and the column. The table's cells equal the
// written ones, so TableCsv of it gives `text` again.
Status ReadTableCsv(const TableSchema& schema, std::string_view text,
                    std::string_view source, Table& table);

}  // namespace avoidlab
