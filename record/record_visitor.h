#pragma once

// The per-run record describes its columns once, through a RecordVisitor,
// as the options describe their keys through a FieldVisitor: name, unit,
// meaning, type, how a value that does not exist is written, and how
// summary.json summarises it. The same description writes and reads
// runs.csv, writes timing.csv, encodes a record for the processes of an MPI
// job, fills the record of a run that measured nothing, collects the
// statistics of summary.json and prints the documented column table
// (docs/outputs.md).

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace avoidlab {

// The file a column belongs to; `run` is in both.
enum class ColumnFile { kRuns = 0, kTiming = 1, kBoth = 2 };

// How a real that is not a plain number is written.
enum class Missing {
  // A quantity of the scenario: always written as it is.
  kNever = 0,
  // A quantity of the true trajectory, which every run that flew has:
  // written as computed, so a nan or inf really came out of the arithmetic;
  // an empty cell only in a run that measured nothing (an exception).
  kMeasured = 1,
  // A quantity of an estimate, which may not exist (no re-initialisation
  // after a pre-run, no estimate at the closest approach): NaN is an empty
  // cell.
  kEstimate = 2,
  // A track metric: a value that is not finite (no sample, a singular
  // covariance) is an empty cell.
  kMetric = 3,
};

// Which runs summary.json describes a column over (summary.json
// "columns": min, quantiles, max and mean of the finite values).
enum class Statistic {
  kNone = 0,
  kFlights = 1,  // the runs that did not fail
  kAllRuns = 2,  // every run that has the column (failed ones included)
};

// Shortest round-trip text, or a fixed number of decimals (timings).
enum class CellFormat { kShortest = 0, kFixed4 = 4, kFixed6 = 6 };

inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// A column's name is a pattern: the placeholders of the groups it sits in
// (RecordGroup) are replaced by the element's index or label.
struct RealColumn {
  std::string_view name;
  std::string_view unit;  // "m", "s", "" for dimensionless
  std::string_view meaning;
  Missing missing = Missing::kMeasured;
  Statistic statistic = Statistic::kNone;
  // The value a run that measured nothing holds (an exception in the run).
  double unmeasured = kNotMeasured;
  ColumnFile file = ColumnFile::kRuns;
  CellFormat format = CellFormat::kShortest;
};

struct IntegerColumn {
  std::string_view name;
  std::string_view meaning;
  ColumnFile file = ColumnFile::kRuns;
};

// Free text, CSV-quoted when not empty.
struct TextColumn {
  std::string_view name;
  std::string_view meaning;
};

// One of a fixed list of names.
struct ChoiceColumn {
  std::string_view name;
  std::string_view meaning;
  std::span<const std::string_view> choices;
};

// 1 or 0.
struct FlagColumn {
  std::string_view name;
  std::string_view meaning;
};

// Columns repeated once per element of a group, named by a placeholder.
// The column sets only some studies have: the track metrics
// (metrics.enabled) and the data association's (association.method = gnn
// or pda).
enum class OptionalColumns { kMetrics = 0, kAssociation = 1 };

enum class RecordGroup {
  kObstacle = 0,  // {i}: 1..N
  kObject = 1,    // {object}: obstacle1..obstacleN, destination;
                  // {o}: ob1..obN, dest (obstacles first)
  kBand = 2,      // {b}: the success bands 1..5
  kSigma = 3,     // {k}: 1, 2, 3 sigma
  kComponent = 4  // {c}: the native state components 0, 1, 2
};

class RecordVisitor {
 public:
  virtual ~RecordVisitor() = default;
  virtual void Integer(const IntegerColumn& column, long long& value) = 0;
  virtual void Real(const RealColumn& column, double& value) = 0;
  virtual void Text(const TextColumn& column, std::string& value) = 0;
  // `index` indexes column.choices; `written` false is an empty cell (the
  // failure code of a run that did not fail), read back as index 0.
  virtual void Choice(const ChoiceColumn& column, int& index, bool written) = 0;
  // A column computed from stored ones (D/d, the band flags): written,
  // documented and summarised, never stored, encoded or read back.
  virtual void DerivedReal(const RealColumn& column, double value) = 0;
  virtual void DerivedFlag(const FlagColumn& column, bool value) = 0;
  // The group's columns for each of its `size` elements: `element(j)`
  // describes element j. `resize` (null for a group of fixed size) lets a
  // reader size the vector behind the group before its elements are read.
  virtual void Group(RecordGroup group, std::size_t size,
                     const std::function<void(std::size_t)>& resize,
                     const std::function<void(int)>& element) = 0;
  // Columns that exist only in some studies (`set`); `present` says
  // whether this record holds them (a reader sets it).
  virtual void WithOptional(OptionalColumns set, bool& present,
                            const std::function<void()>& columns) = 0;
};

// Adapters so the record keeps natural member types.
template <class Int>
void IntegerMember(RecordVisitor& v, const IntegerColumn& column, Int& value) {
  long long wide = static_cast<long long>(value);
  v.Integer(column, wide);
  value = static_cast<Int>(wide);
}

template <class Enum, std::size_t N>
void ChoiceMember(RecordVisitor& v, std::string_view name,
                  std::string_view meaning,
                  const std::array<std::string_view, N>& names, Enum& value,
                  bool written = true) {
  int index = static_cast<int>(value);
  v.Choice({name, meaning, std::span<const std::string_view>(names)}, index,
           written);
  value = static_cast<Enum>(index);
}

// The group's columns for each element of `items`.
template <class T, class Element>
void EachElement(RecordVisitor& v, RecordGroup group, std::vector<T>& items,
                 Element&& element) {
  v.Group(
      group, items.size(), [&items](std::size_t n) { items.resize(n); },
      [&](int j) { element(items[static_cast<std::size_t>(j)], j); });
}

// A group of fixed size (bands, sigma multiples, components).
template <class Element>
void EachIndex(RecordVisitor& v, RecordGroup group, int size,
               Element&& element) {
  v.Group(group, static_cast<std::size_t>(size), nullptr,
          [&](int j) { element(j); });
}

// Expands a column's name pattern for the elements of the enclosing
// groups, innermost last: {i}, {object}, {o}, {b}, {k}, {c}.
class ColumnNamer {
 public:
  void Enter(RecordGroup group, int index, int size) {
    scopes_.push_back({group, index, size});
  }
  void Leave() { scopes_.pop_back(); }
  std::string Expand(std::string_view pattern) const;

 private:
  struct Scope {
    RecordGroup group;
    int index;
    int size;
  };
  std::vector<Scope> scopes_;
};

// The base of the visitors that walk a record column by column: every
// element of every group in order, with each column's expanded name.
// GroupSize lets a reader or a filler size a group before its elements are
// visited.
class ColumnWalker : public RecordVisitor {
 public:
  void Group(RecordGroup group, std::size_t size,
             const std::function<void(std::size_t)>& resize,
             const std::function<void(int)>& element) override;

 protected:
  // The element count a resizable group is given; -1 keeps the record's.
  virtual long long GroupSize(RecordGroup /*group*/) { return -1; }
  std::string Name(std::string_view pattern) const {
    return namer_.Expand(pattern);
  }

 private:
  ColumnNamer namer_;
};

}  // namespace avoidlab
