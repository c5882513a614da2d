#pragma once

// A small output table (bands.csv, paired.csv, estimation.csv): its columns
// are named once with their kind and each row is added cell by cell; every
// cell is made once and kept two ways, as the CSV text and as typed columns
// (record/typed_column.h) for a program that reads the table in memory.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "avoidlab/record/typed_column.h"

namespace avoidlab {

class TypedTable {
 public:
  explicit TypedTable(
      std::vector<std::pair<std::string, TypedColumn::Kind>> columns);

  // The cells of a row, in column order; each must match its column's kind.
  void Text(std::string_view value);
  void Integer(long long value);
  // Shortest round-trip text; a value that is not finite is written as it
  // is ("nan", "inf").
  void Real(double value);
  // The same for a finite value; any other is an empty cell (NaN in
  // memory): a quantity that does not exist.
  void RealOrEmpty(double value);

  const std::vector<TypedColumn>& columns() const { return columns_; }
  // The header and every row.
  const std::string& csv() const { return csv_; }

 private:
  TypedColumn& Next(TypedColumn::Kind kind);
  std::vector<TypedColumn> columns_;
  std::string csv_;
  std::size_t next_ = 0;  // the next cell's column
};

}  // namespace avoidlab
