#pragma once

// The paper's Monte Carlo studies (Tables 2-4, 1000 runs each) and their
// published success percentages, for `avoidlab reproduce`.

#include <array>
#include <span>
#include <string_view>

#include "avoidlab/config/config.h"

namespace avoidlab {

using BandPercents = std::array<double, 5>;  // S-1..S-5

struct PaperStudy {
  std::string_view id;  // output sub-directory, e.g. "table2_dgg"
  int table;            // 2, 3 or 4
  int obstacles;        // scenario.obstacles
  GuidanceLawKind law;  // guidance.law
  // Published percentages: per obstacle, then "both" (two-obstacle tables).
  std::array<BandPercents, 3> published;
  int published_columns;  // 1 (Table 2) or 3 (obstacle 1, obstacle 2, both)
};

inline constexpr std::array<PaperStudy, 4> kPaperStudies = {{
    {"table2_dgg",
     2,
     1,
     GuidanceLawKind::kDgg,
     {{{51.3, 73.8, 84.1, 90.5, 95.2}, {}, {}}},
     1},
    {"table2_ngg",
     2,
     1,
     GuidanceLawKind::kNgg,
     {{{50.1, 72.5, 84.1, 91.2, 93.4}, {}, {}}},
     1},
    {"table3_dgg",
     3,
     2,
     GuidanceLawKind::kDgg,
     {{{48.6, 68.8, 82.5, 88.5, 91.4},
       {51.9, 75.0, 88.5, 95.6, 96.7},
       {27.6, 57.5, 73.9, 84.7, 87.8}}},
     3},
    {"table4_ngg",
     4,
     2,
     GuidanceLawKind::kNgg,
     {{{46.8, 70.0, 80.4, 87.8, 90.1},
       {55.3, 79.3, 90.5, 96.4, 97.4},
       {31.4, 54.6, 74.3, 84.3, 88.1}}},
     3},
}};

// The study's config: `base` with the table's scenario and guidance law.
inline Config PaperStudyConfig(const Config& base, const PaperStudy& study) {
  Config c = base;
  c.scenario.obstacles = study.obstacles;
  c.guidance.law = study.law;
  return c;
}

}  // namespace avoidlab
