#pragma once

// The one writer of the reports' Markdown tables (report.md of compare and
// tune, the docs' column tables): a header, the |---| rule, the rows.
// Cells are written as given, between "| " and " |" (an empty one as two
// spaces); an empty header cell is one space ("| |").

#include <string>
#include <vector>

namespace avoidlab {

class MarkdownTable {
 public:
  explicit MarkdownTable(std::vector<std::string> header);
  // One row; it has as many cells as the header.
  MarkdownTable& Row(std::vector<std::string> cells);
  std::size_t rows() const { return rows_.size(); }
  // "| a | b |\n|---|---|\n| 1 | 2 |\n".
  std::string Text() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Text that can sit in a cell: "|" escaped, line breaks as spaces.
std::string MarkdownCell(const std::string& text);

}  // namespace avoidlab
