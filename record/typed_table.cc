#include "avoidlab/record/typed_table.h"

#include <cmath>
#include <stdexcept>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/not_a_number.h"

namespace avoidlab {

TypedTable::TypedTable(
    std::vector<std::pair<std::string, TypedColumn::Kind>> columns) {
  for (auto& [name, kind] : columns) {
    if (!columns_.empty()) csv_ += ',';
    csv_ += name;
    columns_.push_back({std::move(name), kind, {}, {}, {}});
  }
  csv_ += '\n';
}

TypedColumn& TypedTable::Next(TypedColumn::Kind kind) {
  TypedColumn& column = columns_.at(next_);
  if (column.kind != kind) {
    throw std::logic_error("TypedTable: a cell of the wrong kind in column " +
                           column.name);
  }
  if (next_ > 0) csv_ += ',';
  next_ = (next_ + 1) % columns_.size();
  return column;
}

void TypedTable::Text(std::string_view value) {
  Next(TypedColumn::Kind::kText).texts.emplace_back(value);
  csv_ += value;
  if (next_ == 0) csv_ += '\n';
}

void TypedTable::Integer(long long value) {
  Next(TypedColumn::Kind::kInteger).integers.push_back(value);
  csv_ += std::to_string(value);
  if (next_ == 0) csv_ += '\n';
}

void TypedTable::Real(double value) {
  Next(TypedColumn::Kind::kReal).reals.push_back(value);
  csv_ += FormatReal(value);
  if (next_ == 0) csv_ += '\n';
}

void TypedTable::RealOrEmpty(double value) {
  const bool exists = std::isfinite(value);
  Next(TypedColumn::Kind::kReal).reals.push_back(exists ? value : kNaN);
  if (exists) csv_ += FormatReal(value);
  if (next_ == 0) csv_ += '\n';
}

}  // namespace avoidlab
