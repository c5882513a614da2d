#pragma once

// The values summary.json describes, column by column, as the record's
// declaration says (RealColumn::statistic): each column over the runs its
// statistic covers, in declaration order.

#include <string>
#include <vector>

#include "avoidlab/record/run_record.h"

namespace avoidlab {

struct ColumnValues {
  std::string name;            // the runs.csv column
  std::vector<double> values;  // one per covered run, in the order given
};

// Every column with a statistic of runs shaped like the first result (its
// obstacle count; the metric columns when any result has metrics).
std::vector<ColumnValues> SummarizedColumnValues(
    const std::vector<EpisodeResult>& results);

}  // namespace avoidlab
