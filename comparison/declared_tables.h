#pragma once

// Every output table besides runs.csv and timing.csv (whose declaration is
// the run record's), declared once (record/table.h): trace.csv, the series,
// the comparison's tables. The docs' column tables and the study database's
// tables are made from this list.

#include <string>
#include <vector>

#include "avoidlab/record/table.h"

namespace avoidlab {

std::vector<const TableSchema*> DeclaredTables();

// What `avoidlab config --columns` prints (docs/outputs.md holds it): the
// run record's columns, then each declared table's.
std::string OutputColumnsMarkdown();

}  // namespace avoidlab
