#pragma once

// Per-step trace of one episode (`avoidlab run`, trace.csv), declared once
// (record/table.h, TraceSchema): the true and estimated positions of every
// object, the native covariance diagonal, the command and the aiming
// decision. A value that does not exist (no estimate yet, no decision in
// the pre-run, no collision cone, no truth of an object in a replayed log)
// is an empty cell.

#include <string>

#include "avoidlab/episode/episode_step.h"
#include "avoidlab/record/table.h"

namespace avoidlab {

// Its per-object columns are patterns ({o}: ob1..obN, dest).
const TableSchema& TraceSchema();

class TraceWriter final : public EpisodeObserver {
 public:
  void OnStart(const Scenario& scenario) override;  // the table's columns
  void OnStep(const EpisodeStep& step) override;
  // The table (empty before OnStart) and its text.
  const Table& table() const { return table_; }
  std::string csv() const { return TableCsv(table_); }

 private:
  void Vector(const Eigen::Vector3d& v);
  void Empty(int cells);
  Table table_{TableSchema{}};
};

}  // namespace avoidlab
