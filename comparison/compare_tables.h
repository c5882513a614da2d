#pragma once

// The comparison's own tables, declared once (record/table.h): bands.csv,
// paired.csv, gap.csv and estimation.csv, each built from the
// CompareTables rows (daa.csv: comparison/compare_daa.h).

#include "avoidlab/comparison/compare_report.h"
#include "avoidlab/record/table.h"

namespace avoidlab {

const TableSchema& BandsSchema();
const TableSchema& PairedSchema();
const TableSchema& GapSchema();
const TableSchema& EstimationSchema();

Table BandsTable(const CompareTables& tables);
Table PairedTable(const CompareTables& tables);
Table GapTable(const CompareTables& tables);
Table EstimationTable(const CompareTables& tables);

}  // namespace avoidlab
