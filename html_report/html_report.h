#pragma once

// The HTML report of a study (`avoidlab report`, docs/report.md): one
// self-contained page that works offline. The study's numbers are in the
// page as JSON (its declared tables column by column, exactly as stored),
// and the page's own script draws them with the vendored Chart.js
// (third_party/chartjs): the bands with their intervals, the paired
// differences, error / sqrt(CRLB) and NEES coverage against time to go,
// the trajectories, the tuning history, the Pareto front and a parallel-
// coordinates view of the evaluations, and the configuration with what
// differs from the default. Sections without data are left out.

#include <string>

#include "avoidlab/database/study_database.h"

namespace avoidlab {

struct ReportStudy {
  std::string command, label, directory, status;
  long long id = 0;  // its id in the study database; 0: read from a folder
  StudyDatabase::Contents contents;
};

// The page. `generated_utc` is written into it (the time it was made).
std::string HtmlReport(const ReportStudy& study,
                       const std::string& generated_utc);

}  // namespace avoidlab
