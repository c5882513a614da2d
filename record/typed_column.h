#pragma once

// One column of an output table in memory, as a reader of the CSV file
// gets it without the text: a real column holds doubles (NaN where the file
// has an empty cell), an integer column 64-bit integers, a text column
// strings ("" for an empty cell). The Python package hands these to numpy
// and pandas.

#include <string>
#include <vector>

namespace avoidlab {

struct TypedColumn {
  enum class Kind { kReal, kInteger, kText };
  std::string name;
  Kind kind = Kind::kReal;
  std::vector<double> reals;        // kReal
  std::vector<long long> integers;  // kInteger
  std::vector<std::string> texts;   // kText
};

}  // namespace avoidlab
