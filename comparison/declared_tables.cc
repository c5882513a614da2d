#include "avoidlab/comparison/declared_tables.h"

#include <fmt/format.h>

#include "avoidlab/comparison/compare_daa.h"
#include "avoidlab/comparison/compare_tables.h"
#include "avoidlab/episode/bearing_log.h"
#include "avoidlab/episode/trace_writer.h"
#include "avoidlab/metrics/series_table.h"
#include "avoidlab/record/column_table.h"

namespace avoidlab {

std::vector<const TableSchema*> DeclaredTables() {
  return {&TraceSchema(),      &SeriesSchema(false), &SeriesSchema(true),
          &BandsSchema(),      &PairedSchema(),      &GapSchema(),
          &EstimationSchema(), &DaaSchema()};
}

std::string OutputColumnsMarkdown() {
  std::string md = RunColumnsMarkdown();
  md +=
      "\nThe other tables are declared the same way (record/table.h), each "
      "once: its writer, the Python package's DataFrames and this table are "
      "made from the declaration. `{o}` stands for ob1..obN, then dest.\n";
  for (const TableSchema* schema : DeclaredTables()) {
    md += fmt::format("\n`{}`: {}.\n\n{}", schema->file, schema->meaning,
                      TableColumnsMarkdown(*schema));
  }
  return md;
}

}  // namespace avoidlab
