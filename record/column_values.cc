#include "avoidlab/record/column_values.h"

#include <unordered_map>

namespace avoidlab {
namespace {

// Calls `take(name, value, statistic)` for every column with a statistic.
template <class Take>
class StatisticWalker final : public ColumnWalker {
 public:
  explicit StatisticWalker(Take take) : take_(std::move(take)) {}
  void Integer(const IntegerColumn&, long long&) override {}
  void Real(const RealColumn& c, double& v) override { Take_(c, v); }
  void Text(const TextColumn&, std::string&) override {}
  void Choice(const ChoiceColumn&, int&, bool) override {}
  void DerivedReal(const RealColumn& c, double v) override { Take_(c, v); }
  void DerivedFlag(const FlagColumn&, bool) override {}
  void WithOptional(OptionalColumns, bool& present,
                    const std::function<void()>& columns) override {
    if (present) columns();
  }

 private:
  void Take_(const RealColumn& c, double v) {
    if (c.statistic != Statistic::kNone) {
      take_(Name(c.name), v, c.statistic);
    }
  }
  Take take_;
};

template <class Take>
void Walk(const EpisodeResult& result, Take take) {
  EpisodeResult copy = result;  // DescribeColumns visits mutable members
  StatisticWalker<Take> walker(std::move(take));
  copy.DescribeColumns(walker);
}

}  // namespace

std::vector<ColumnValues> SummarizedColumnValues(
    const std::vector<EpisodeResult>& results) {
  std::vector<ColumnValues> columns;
  if (results.empty()) return columns;
  EpisodeResult shape;
  shape.obstacles.resize(results.front().obstacles.size());
  shape.tracks.resize(results.front().obstacles.size() + 1);
  for (const EpisodeResult& r : results) shape.has_metrics |= r.has_metrics;
  std::unordered_map<std::string, std::size_t> index;
  Walk(shape, [&](std::string name, double, Statistic) {
    index.emplace(name, columns.size());
    columns.push_back({std::move(name), {}});
  });
  for (const EpisodeResult& r : results) {
    const bool failed = r.status == RunStatus::kFailed;
    Walk(r, [&](const std::string& name, double v, Statistic statistic) {
      if (statistic == Statistic::kFlights && failed) return;
      const auto it = index.find(name);
      if (it != index.end()) columns[it->second].values.push_back(v);
    });
  }
  return columns;
}

}  // namespace avoidlab
