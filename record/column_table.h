#pragma once

// The reference table of the run record's columns (docs/outputs.md),
// printed by `avoidlab config --columns` from the record's declaration, so
// the documented columns are the written ones (a test compares them).

#include <string>

namespace avoidlab {

// Markdown: the placeholders, then one table for runs.csv and one for
// timing.csv, one row per declared column in file order.
std::string RunColumnsMarkdown();

}  // namespace avoidlab
