#include "avoidlab/record/table.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/not_a_number.h"
#include "avoidlab/record/markdown_table.h"

namespace avoidlab {
namespace {

std::string ObjectName(int j, int obstacles) {
  return j == obstacles ? std::string("dest") : fmt::format("ob{}", j + 1);
}

std::string Replaced(std::string text, std::string_view pattern,
                     std::string_view with) {
  for (std::size_t at = text.find(pattern); at != std::string::npos;
       at = text.find(pattern, at + with.size())) {
    text.replace(at, pattern.size(), with);
  }
  return text;
}

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// A CSV cell: quoted only when it must be.
std::string CsvText(const std::string& text) {
  return text.find_first_of(",\"\n") == std::string::npos ? text : Quoted(text);
}

std::string_view TypeName(CellType type) {
  switch (type) {
    case CellType::kText:
      return "text";
    case CellType::kInteger:
      return "integer";
    case CellType::kReal:
      return "real";
  }
  return "";
}

}  // namespace

TableSchema ExpandedSchema(const TableSchema& schema, int obstacles) {
  TableSchema out = schema;
  out.columns.clear();
  for (std::size_t i = 0; i < schema.columns.size();) {
    if (!schema.columns[i].per_object) {
      out.columns.push_back(schema.columns[i++]);
      continue;
    }
    // A run of per-object columns repeats as a block, object by object.
    std::size_t end = i;
    while (end < schema.columns.size() && schema.columns[end].per_object) {
      ++end;
    }
    for (int j = 0; j <= obstacles; ++j) {
      const std::string name = ObjectName(j, obstacles);
      for (std::size_t k = i; k < end; ++k) {
        TableColumn c = schema.columns[k];
        c.name = Replaced(c.name, "{o}", name);
        c.per_object = false;
        out.columns.push_back(std::move(c));
      }
    }
    i = end;
  }
  return out;
}

Table::Table(TableSchema schema) : schema_(std::move(schema)) {
  for (std::size_t c = 0; c < schema_.columns.size(); ++c) {
    if (schema_.columns[c].per_object) {
      throw std::logic_error("Table " + schema_.name +
                             ": a per-object column is left; expand the "
                             "schema first");
    }
    if (schema_.columns[c].type == CellType::kText) {
      slot_.push_back(texts_.size());
      texts_.emplace_back();
    } else {
      slot_.push_back(numeric_.size());
      numeric_.push_back(c);
    }
  }
}

const TableColumn& Table::Next(CellType type) {
  const TableColumn& column = schema_.columns.at(next_);
  if (column.type != type) {
    throw std::logic_error(
        fmt::format("Table {}: a {} cell in the {} column {}", schema_.name,
                    TypeName(type), TypeName(column.type), column.name));
  }
  return column;
}

void Table::Advance() {
  if (++next_ == schema_.columns.size()) {
    next_ = 0;
    ++rows_;
  }
}

void Table::Text(std::string_view value) {
  Next(CellType::kText);
  texts_[slot_[next_]].emplace_back(value);
  Advance();
}

void Table::Integer(long long value) {
  Next(CellType::kInteger);
  numbers_.push_back(static_cast<double>(value));
  empty_.push_back(0);
  Advance();
}

void Table::Real(double value) {
  const TableColumn& column = Next(CellType::kReal);
  const bool empty = column.non_finite_is_empty && !std::isfinite(value);
  numbers_.push_back(empty ? kNaN : value);
  empty_.push_back(empty ? 1 : 0);
  Advance();
}

void Table::Empty() {
  const TableColumn& column = schema_.columns.at(next_);
  if (column.type == CellType::kText) {
    texts_[slot_[next_]].emplace_back();
  } else {
    numbers_.push_back(kNaN);
    empty_.push_back(1);
  }
  Advance();
}

bool Table::IsEmpty(std::size_t row, std::size_t column) const {
  if (schema_.columns[column].type == CellType::kText) {
    return texts_[slot_[column]][row].empty();
  }
  return empty_[row * numeric_.size() + slot_[column]] != 0;
}

double Table::Number(std::size_t row, std::size_t column) const {
  return numbers_[row * numeric_.size() + slot_[column]];
}

const std::string& Table::TextOf(std::size_t row, std::size_t column) const {
  return texts_[slot_[column]][row];
}

std::string Table::CellText(std::size_t row, std::size_t column) const {
  switch (schema_.columns[column].type) {
    case CellType::kText: {
      const std::string& text = TextOf(row, column);
      return schema_.columns[column].quoted && !text.empty() ? Quoted(text)
                                                             : CsvText(text);
    }
    case CellType::kInteger:
      return IsEmpty(row, column)
                 ? std::string()
                 : std::to_string(std::llround(Number(row, column)));
    case CellType::kReal:
      if (IsEmpty(row, column)) return std::string();
      switch (schema_.columns[column].format) {
        case CellFormat::kFixed4:
          return fmt::format("{:.4f}", Number(row, column));
        case CellFormat::kFixed6:
          return fmt::format("{:.6f}", Number(row, column));
        case CellFormat::kShortest:
          break;
      }
      return FormatReal(Number(row, column));
  }
  return "";
}

std::string TableCsv(const Table& table) {
  const std::vector<TableColumn>& columns = table.schema().columns;
  std::string csv;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    csv += (c ? "," : "") + columns[c].name;
  }
  csv += '\n';
  for (std::size_t r = 0; r < table.rows(); ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c) csv += ',';
      csv += table.CellText(r, c);
    }
    csv += '\n';
  }
  return csv;
}

nlohmann::json TableJson(const Table& table) {
  const std::vector<TableColumn>& columns = table.schema().columns;
  nlohmann::json out;
  out["table"] = table.schema().name;
  nlohmann::json declared = nlohmann::json::array();
  for (const TableColumn& c : columns) {
    declared.push_back({{"name", c.name},
                        {"type", TypeName(c.type)},
                        {"unit", c.unit},
                        {"meaning", c.meaning}});
  }
  out["columns"] = declared;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t r = 0; r < table.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c].type == CellType::kText) {
        row.push_back(table.TextOf(r, c));
      } else if (table.IsEmpty(r, c) || !std::isfinite(table.Number(r, c))) {
        row.push_back(nullptr);
      } else if (columns[c].type == CellType::kInteger) {
        row.push_back(std::llround(table.Number(r, c)));
      } else {
        row.push_back(table.Number(r, c));
      }
    }
    rows.push_back(std::move(row));
  }
  out["rows"] = std::move(rows);
  return out;
}

std::string TableColumnsMarkdown(const TableSchema& schema) {
  MarkdownTable md({"column", "type", "unit", "empty when", "meaning"});
  for (const TableColumn& c : schema.columns) {
    std::string empty = c.empty_when;
    if (c.type == CellType::kReal && c.non_finite_is_empty) {
      empty = empty.empty() ? "not finite" : empty + "; not finite";
    }
    md.Row({"`" + c.name + "`", std::string(TypeName(c.type)), c.unit,
            empty.empty() ? "never" : empty, MarkdownCell(c.meaning)});
  }
  return md.Text();
}

bool SplitCsvRow(std::string_view row, std::vector<std::string>& fields) {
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

Status ReadTableCsv(const TableSchema& schema, std::string_view text,
                    std::string_view source, Table& table) {
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < text.size();) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) {
      return Status::Error(
          fmt::format("{}:{}: a line without its newline (a torn file)", source,
                      lines.size() + 1));
    }
    lines.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  if (lines.empty()) return Status::Error(fmt::format("{}: empty", source));
  std::vector<std::string> header;
  SplitCsvRow(lines[0], header);
  // The schema whose column names are the header's.
  auto names_of = [](const TableSchema& s) {
    std::vector<std::string> names;
    for (const TableColumn& c : s.columns) names.push_back(c.name);
    return names;
  };
  TableSchema expanded = schema;
  const bool per_object =
      std::any_of(schema.columns.begin(), schema.columns.end(),
                  [](const TableColumn& c) { return c.per_object; });
  bool found = !per_object && names_of(schema) == header;
  for (int obstacles = 0; per_object && !found && obstacles <= 64;
       ++obstacles) {
    expanded = ExpandedSchema(schema, obstacles);
    found = names_of(expanded) == header;
  }
  if (!found) {
    return Status::Error(fmt::format(
        "{}:1: the header is not the columns of {} (docs/outputs.md)", source,
        schema.file));
  }
  Table read(expanded);
  std::vector<std::string> cells;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string where = fmt::format("{}:{}", source, i + 1);
    if (!SplitCsvRow(lines[i], cells)) {
      return Status::Error(where + ": unbalanced quotes");
    }
    if (cells.size() != header.size()) {
      return Status::Error(fmt::format("{}: {} cells, expected {}", where,
                                       cells.size(), header.size()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const TableColumn& column = expanded.columns[c];
      const std::string& cell = cells[c];
      if (column.type == CellType::kText) {
        read.Text(cell);
        continue;
      }
      if (cell.empty()) {
        read.Empty();
        continue;
      }
      if (column.type == CellType::kInteger) {
        long long v = 0;
        const auto [ptr, ec] =
            std::from_chars(cell.data(), cell.data() + cell.size(), v);
        if (ec != std::errc() || ptr != cell.data() + cell.size()) {
          return Status::Error(
              fmt::format("{}: column {}: '{}' is not an "
                          "integer",
                          where, column.name, cell));
        }
        read.Integer(v);
        continue;
      }
      double v = 0.0;
      if (cell == "-nan") {
        v = -kNaN;
      } else {
        const auto [ptr, ec] =
            std::from_chars(cell.data(), cell.data() + cell.size(), v);
        if (ec != std::errc() || ptr != cell.data() + cell.size()) {
          return Status::Error(
              fmt::format("{}: column {}: '{}' is not a "
                          "number",
                          where, column.name, cell));
        }
      }
      read.Real(v);
    }
  }
  table = std::move(read);
  return Status::Ok();
}

}  // namespace avoidlab
