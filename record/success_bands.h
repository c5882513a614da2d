#pragma once

// Success bands S-1..S-5 of paper Table 1 (docs/NOTES.md §4): band k holds when
// the closest approach D to an obstacle satisfies (1 - p_k) d <= D <= (1 + p_k)
// d with p_k = 0.1 k, and the destination miss distance M is below 10 m.

namespace avoidlab {

inline constexpr int kBandCount = 5;
inline constexpr double kDestinationMissLimit = 10.0;  // m, Table 1

inline bool InSuccessBand(int band, double closest_approach,
                          double safety_radius, double destination_miss) {
  const double p = 0.1 * band;
  return destination_miss < kDestinationMissLimit &&
         closest_approach >= (1.0 - p) * safety_radius &&
         closest_approach <= (1.0 + p) * safety_radius;
}

}  // namespace avoidlab
