#pragma once

// The comparison's own tables, declared once (record/table.h): bands.csv,
// paired.csv and estimation.csv, each built from the CompareTables rows.

#include "avoidlab/comparison/compare_report.h"
#include "avoidlab/record/table.h"

namespace avoidlab {

const TableSchema& BandsSchema();
const TableSchema& PairedSchema();
const TableSchema& EstimationSchema();

Table BandsTable(const CompareTables& tables);
Table PairedTable(const CompareTables& tables);
Table EstimationTable(const CompareTables& tables);

}  // namespace avoidlab
