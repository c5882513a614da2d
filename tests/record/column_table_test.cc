// The run record's column table covers every column the writer writes
// (docs/outputs.md holds it: tests/comparison/declared_tables_test.cc).

#include "avoidlab/record/column_table.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/record/runs_csv.h"

namespace avoidlab {
namespace {

// True when `name` is `pattern` with each {placeholder} standing for one
// or more lower-case letters or digits.
bool MatchesPattern(std::string_view name, std::string_view pattern) {
  if (pattern.empty()) return name.empty();
  if (pattern.front() != '{') {
    return !name.empty() && name.front() == pattern.front() &&
           MatchesPattern(name.substr(1), pattern.substr(1));
  }
  const std::string_view rest = pattern.substr(pattern.find('}') + 1);
  for (std::size_t n = 1; n <= name.size(); ++n) {
    const char c = name[n - 1];
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) break;
    if (MatchesPattern(name.substr(n), rest)) return true;
  }
  return false;
}

// Every header column of a two-obstacle runs.csv with metrics matches one
// documented pattern, and every documented runs.csv pattern names one.
TEST(ColumnTable, EveryWrittenColumnIsDocumented) {
  const std::string table = RunColumnsMarkdown();
  const std::string runs = table.substr(0, table.find("`timing.csv`"));
  std::vector<std::string> patterns;
  for (std::size_t at = runs.find("\n| `"); at != std::string::npos;
       at = runs.find("\n| `", at + 1)) {
    const std::size_t begin = at + 4;
    patterns.push_back(runs.substr(begin, runs.find('`', begin) - begin));
  }
  ASSERT_GT(patterns.size(), 30u);
  EXPECT_TRUE(MatchesPattern("D12_m", "D{i}_m"));
  EXPECT_FALSE(MatchesPattern("D_m", "D{i}_m"));
  std::string header = RunsCsvHeader({2, true, true});
  header.pop_back();
  std::set<std::size_t> used;
  std::stringstream columns(header);
  for (std::string name; std::getline(columns, name, ',');) {
    bool found = false;
    for (std::size_t i = 0; i < patterns.size() && !found; ++i) {
      if (MatchesPattern(name, patterns[i])) found = true, used.insert(i);
    }
    EXPECT_TRUE(found) << name;
  }
  EXPECT_EQ(used.size(), patterns.size());
}

}  // namespace
}  // namespace avoidlab
