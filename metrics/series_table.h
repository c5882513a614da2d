#pragma once

// series_time.csv and series_tgo.csv, declared once (record/table.h): the
// per-step aggregates over the runs of each variant and object, by time
// since the start of the run or by time-to-go bin.

#include <string>

#include "avoidlab/metrics/series_aggregate.h"
#include "avoidlab/record/table.h"

namespace avoidlab {

const TableSchema& SeriesSchema(bool by_tgo);

// Appends the rows of `variant`'s aggregate: every object, by time every
// `time_stride` steps or by time-to-go bin, the cells that hold a run.
void AppendSeriesRows(Table& table, const std::string& variant,
                      const SeriesAggregate& aggregate, bool by_tgo,
                      int time_stride);

}  // namespace avoidlab
