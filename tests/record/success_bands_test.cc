#include "avoidlab/record/success_bands.h"

#include <gtest/gtest.h>

#include "avoidlab/record/run_record.h"

namespace avoidlab {
namespace {

TEST(SuccessBands, Table1Predicates) {
  const double d = 20.0;
  // Exactly on the sphere: every band.
  for (int b = 1; b <= 5; ++b) EXPECT_TRUE(InSuccessBand(b, 20.0, d, 0.0));
  // 15 % intrusion: not S-1, but S-2..S-5.
  EXPECT_FALSE(InSuccessBand(1, 17.0, d, 1.0));
  EXPECT_TRUE(InSuccessBand(2, 17.0, d, 1.0));
  // 45 % divergence: only S-5.
  EXPECT_FALSE(InSuccessBand(4, 29.0, d, 1.0));
  EXPECT_TRUE(InSuccessBand(5, 29.0, d, 1.0));
  // Band edges are inclusive: 0.9 d and 1.1 d are S-1.
  EXPECT_TRUE(InSuccessBand(1, 18.0, d, 1.0));
  EXPECT_TRUE(InSuccessBand(1, 22.0, d, 1.0));
  EXPECT_FALSE(InSuccessBand(1, 22.0001, d, 1.0));
  // Destination miss must be below 10 m, strictly.
  EXPECT_FALSE(InSuccessBand(5, 20.0, d, 10.0));
  EXPECT_TRUE(InSuccessBand(5, 20.0, d, 9.99));
}

TEST(SuccessBands, AllObstaclesAndFailedRuns) {
  EpisodeResult r;
  r.destination_miss = 2.0;
  r.obstacles = {{20.0, 19.0, 0, 0, 0}, {20.0, 25.0, 0, 0, 0}};
  EXPECT_TRUE(BandSuccess(r, 1, 0));
  EXPECT_FALSE(BandSuccess(r, 1, 1));  // 25 % divergence
  EXPECT_FALSE(BandSuccess(r, 1, -1));
  EXPECT_TRUE(BandSuccess(r, 3, -1));
  r.status = RunStatus::kFailed;
  EXPECT_FALSE(BandSuccess(r, 3, 0));
  EXPECT_FALSE(BandSuccess(r, 3, -1));
}

}  // namespace
}  // namespace avoidlab
