#include "avoidlab/record/markdown_table.h"

#include <stdexcept>

namespace avoidlab {
namespace {

std::string Line(const std::vector<std::string>& cells, bool header) {
  std::string line = "|";
  for (const std::string& cell : cells) {
    line += header && cell.empty() ? " |" : " " + cell + " |";
  }
  return line + "\n";
}

}  // namespace

MarkdownTable::MarkdownTable(std::vector<std::string> header)
    : header_(std::move(header)) {}

MarkdownTable& MarkdownTable::Row(std::vector<std::string> cells) {
  if (cells.size() != header_.size()) {
    throw std::logic_error(
        "MarkdownTable::Row: " + std::to_string(cells.size()) +
        " cells under " + std::to_string(header_.size()) + " columns");
  }
  rows_.push_back(std::move(cells));
  return *this;
}

std::string MarkdownTable::Text() const {
  std::string text = Line(header_, true) + "|";
  for (std::size_t k = 0; k < header_.size(); ++k) text += "---|";
  text += "\n";
  for (const std::vector<std::string>& row : rows_) text += Line(row, false);
  return text;
}

std::string MarkdownCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else if (c == '\n') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace avoidlab
