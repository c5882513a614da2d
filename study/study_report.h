#pragma once

// Text reports of study summaries for the terminal (and tables.txt).

#include <string>
#include <vector>

#include "avoidlab/study/paper_studies.h"
#include "avoidlab/study/study.h"

namespace avoidlab {

// Band table of one study: per obstacle and all obstacles, with intervals.
std::string StudyReport(const std::string& title, const StudyOutcome& outcome);

// "2 threads", or under MPI "3 ranks x 2 threads".
std::string ThreadsText(int threads);

// One of the paper's tables, published next to measured, for the studies
// of that table (Table 2: DGG and NGG; Tables 3 and 4: one law each).
std::string PaperTableReport(int table,
                             const std::vector<const PaperStudy*>& studies,
                             const std::vector<const StudyOutcome*>& outcomes);

}  // namespace avoidlab
