#pragma once

// The Wilson score interval of a success proportion: the bands' 95 %
// intervals in every report, and the margins of Newcombe's paired interval
// (stats/paired_statistics.h).

namespace avoidlab {

inline constexpr double kZ95 = 1.959963984540054;  // two-sided 95 %

// Wilson score interval of k successes in n > 0 trials, as fractions
// clamped to [0, 1].
struct ScoreInterval {
  double lo = 0.0;
  double hi = 0.0;
};
ScoreInterval WilsonInterval(long long successes, long long trials,
                             double z = kZ95);

// k successes in n trials as a percentage with its 95 % Wilson interval
// (all zero when n = 0).
struct Proportion {
  long long successes = 0;
  long long trials = 0;
  double percent = 0.0;
  double lo = 0.0;  // percent
  double hi = 0.0;
};
Proportion WilsonProportion(long long successes, long long trials);

}  // namespace avoidlab
