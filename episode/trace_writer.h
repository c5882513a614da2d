#pragma once

// Per-step trace of one episode (`avoidlab run`): the true and estimated
// positions of every object, the native covariance diagonal, the command
// and the aiming decision. A value that does not exist (no estimate yet, no
// decision in the pre-run, no collision cone, no truth of an object in a
// replayed log) is an empty cell. Each cell is made once and kept two ways:
// as trace.csv's text, and typed (the numeric columns as doubles, NaN where
// the file has an empty cell; the text column as strings) for programs
// that read the trace in memory (the Python package).

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/episode/episode_step.h"

namespace avoidlab {

class TraceWriter final : public EpisodeObserver {
 public:
  void OnStart(const Scenario& scenario) override;  // the header
  void OnStep(const EpisodeStep& step) override;
  const std::string& csv() const { return csv_; }

  // trace.csv's columns, in order, and which of them are numeric (the
  // others hold text: phase).
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<bool>& numeric() const { return numeric_; }
  std::size_t steps() const { return steps_; }
  // Row-major, steps() x the numeric columns.
  const std::vector<double>& values() const { return values_; }
  // One list per text column, in column order, steps() each.
  const std::vector<std::vector<std::string>>& texts() const { return texts_; }

 private:
  void Column(std::string name, bool numeric = true);
  void Real(double value);
  void Vector(const Eigen::Vector3d& v);
  void Empty(int cells);
  void Integer(long long value);
  void Text(std::string_view value);
  void Separator();

  std::string csv_;
  std::vector<std::string> columns_;
  std::vector<bool> numeric_;
  std::vector<double> values_;
  std::vector<std::vector<std::string>> texts_;
  std::size_t steps_ = 0;
  std::size_t cell_ = 0;  // the next cell's column in this step
  std::size_t text_ = 0;  // the next text column's index in texts_
};

}  // namespace avoidlab
