// The bearing log parser (docs/replay.md): a well-formed log becomes the
// steps of the time grid; every structural error rejects the log naming
// the right line; rows with a non-finite bearing or sigma are skipped and
// counted.

#include "avoidlab/episode/bearing_log.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "avoidlab/common/fields.h"

namespace avoidlab {
namespace {

constexpr const char* kHeader =
    "t,object,azimuth,elevation,sigma,uav_x,uav_y,uav_z,uav_vx,uav_vy,uav_vz,"
    "range_guess\n";

// A row at time `t` with UAV state (t, 0, 0; 1, 0, 0).
std::string Row(const std::string& t, const std::string& object,
                const std::string& azimuth = "0.1",
                const std::string& sigma = "0.01",
                const std::string& range_guess = "300") {
  return fmt::format("{},{},{},0.2,{},{},0,0,1,0,0,{}\n", t, object, azimuth,
                     sigma, t, range_guess);
}

Status Parse(const std::string& text, BearingLog& log,
             double default_range_guess = std::nan("")) {
  BearingLogOptions options;
  options.dt = 0.02;
  options.obstacles = 2;
  options.default_range_guess = default_range_guess;
  return ParseBearingLog(text, "log.csv", options, log);
}

// The log is rejected with "log.csv:LINE: ..." containing `what`.
void ExpectRejected(const std::string& text, int line,
                    const std::string& what) {
  BearingLog log;
  const Status s = Parse(text, log);
  ASSERT_FALSE(s.ok()) << text;
  EXPECT_EQ(s.reason().rfind(fmt::format("log.csv:{}: ", line), 0), 0u)
      << s.reason();
  EXPECT_NE(s.reason().find(what), std::string::npos) << s.reason();
}

TEST(BearingLog, AWellFormedLogBecomesGridSteps) {
  // Comments and blank lines count as lines; columns in any order.
  const std::string text =
      "# a comment\n"
      "\n"
      "object,t,azimuth,elevation,uav_vz,uav_vy,uav_vx,uav_z,uav_y,uav_x,"
      "range_guess,truth_x,truth_y,truth_z\n"
      "obstacle1,0,0.5,-0.25,0,0,2,0,0,0,350,100,50,-5\n"
      "destination,0,0.1,0.0,0,0,2,0,0,0,600,,,\n"
      ",0.04,,,0,0,2,0,0,0.08,,,,\n"
      "obstacle2,0.06,0.3,0.1,0,0,2,0,0,0.12,250,,,\n"
      "obstacle1,0.06,0.45,-0.2,0,0,2,0,0,0.12,,100,50,-5\n";
  BearingLog log;
  ASSERT_TRUE(Parse(text, log).ok());
  ASSERT_EQ(log.steps.size(), 3u);
  EXPECT_EQ(log.steps[0].k, 0);
  EXPECT_EQ(log.steps[0].line, 4);
  EXPECT_EQ(log.steps[1].k, 2);
  EXPECT_EQ(log.steps[2].k, 3);
  EXPECT_FALSE(log.has_acceleration);
  EXPECT_FALSE(log.steps[0].acceleration.has_value());
  EXPECT_EQ(log.steps[2].uav.position.x(), 0.12);
  EXPECT_EQ(log.steps[2].uav.velocity.x(), 2.0);
  ASSERT_TRUE(log.steps[0].sightings[0].has_value());
  EXPECT_EQ(log.steps[0].sightings[0]->bearing.azimuth, 0.5);
  EXPECT_EQ(log.steps[0].sightings[0]->bearing.elevation, -0.25);
  EXPECT_TRUE(std::isnan(log.steps[0].sightings[0]->sigma));  // no column
  EXPECT_FALSE(log.steps[0].sightings[1].has_value());
  EXPECT_TRUE(log.steps[0].sightings[2].has_value());  // the destination
  for (const auto& slot : log.steps[1].sightings) EXPECT_FALSE(slot);
  EXPECT_TRUE(log.steps[2].sightings[1].has_value());
  EXPECT_EQ(log.range_guesses, (std::vector<double>{350.0, 250.0, 600.0}));
  ASSERT_TRUE(log.truth[0].has_value());
  EXPECT_EQ(*log.truth[0], Eigen::Vector3d(100, 50, -5));
  EXPECT_FALSE(log.truth[1].has_value());
  EXPECT_FALSE(log.truth[2].has_value());
  EXPECT_EQ(log.skipped.total(), 0);
}

TEST(BearingLog, NumbersReadBackBitForBit) {
  const double azimuth = 0.1 + 0.2;  // 0.30000000000000004
  BearingLog log;
  ASSERT_TRUE(
      Parse(std::string(kHeader) + Row("0", "obstacle1", FormatReal(azimuth)),
            log)
          .ok());
  EXPECT_EQ(log.steps[0].sightings[0]->bearing.azimuth, azimuth);
}

TEST(BearingLog, TheAccelerationColumnsAreAllOrNone) {
  BearingLog log;
  const std::string with =
      "t,object,azimuth,elevation,uav_x,uav_y,uav_z,uav_vx,uav_vy,uav_vz,"
      "uav_ax,uav_ay,uav_az,range_guess\n"
      "0,obstacle1,0.1,0.2,0,0,0,1,0,0,0,1.5,-2,300\n";
  ASSERT_TRUE(Parse(with, log).ok());
  ASSERT_TRUE(log.has_acceleration);
  EXPECT_EQ(*log.steps[0].acceleration, Eigen::Vector3d(0, 1.5, -2));
  ExpectRejected(
      "t,object,azimuth,elevation,uav_x,uav_y,uav_z,uav_vx,uav_vy,uav_vz,"
      "uav_ax\n",
      1, "give all of uav_ax, uav_ay, uav_az or none");
}

TEST(BearingLog, MissingUnknownAndRepeatedColumnsAreRejected) {
  ExpectRejected(
      "# c\nt,object,azimuth,elevation,uav_x,uav_y,uav_z,uav_vx,"
      "uav_vy\n",
      2, "missing required column 'uav_vz'");
  ExpectRejected(
      "t,object,azimuth,elevation,uav_x,uav_y,uav_z,uav_vx,uav_vy,"
      "uav_vz,sigm\n",
      1, "unknown column 'sigm'");
  ExpectRejected("t,t,object\n", 1, "column 't' appears twice");
}

TEST(BearingLog, StructuralErrorsNameTheirLine) {
  const std::string h = kHeader;  // line 1
  const std::string ok = Row("0", "obstacle1");
  ExpectRejected(h + ok + "0.02,obstacle1\n", 3, "2 cells; the header has 12");
  ExpectRejected(h + ok + Row("0.02", "obstacle1", "0.1x"), 3,
                 "azimuth: '0.1x' is not a number");
  ExpectRejected(h + ok + Row("0.02", "obstacle1", ""), 3, "azimuth is empty");
  ExpectRejected(h + ok + Row("0.04", "obstacle1") + Row("0.02", "obstacle2"),
                 4,
                 "time goes backwards: t = 0.02 s after t = 0.04 s (line 3)");
  ExpectRejected(h + ok + Row("0.03", "obstacle1"), 3,
                 "off the time grid of sim.dt = 0.02 s");
  ExpectRejected(h + ok + Row("-0.02", "obstacle1"), 3, "not a finite time");
  ExpectRejected(h + ok + Row("0.02", "obstacle3"), 3,
                 "unknown object 'obstacle3'; expected obstacle1..obstacle2 or "
                 "destination");
  ExpectRejected(h + ok + Row("0", "obstacle2") + Row("0", "obstacle1"), 4,
                 "obstacle1 appears twice at t = 0 s (lines 2 and 4)");
  ExpectRejected(h + ok + "0.02,obstacle2,0.1,0.2,0.01,nan,0,0,1,0,0,300\n", 3,
                 "the UAV state is not finite");
  ExpectRejected(h + ok + "0,obstacle2,0.1,0.2,0.01,0,0,0,1.5,0,0,300\n", 3,
                 "the UAV state differs from line 2 of the same step");
  ExpectRejected(h + ok + Row("0.02", "obstacle1", "0.1", "-0.5"), 3,
                 "sigma = -0.5 is negative");
  ExpectRejected(h + ok + Row("0.02", "obstacle2", "0.1", "0.01", "-1"), 3,
                 "range_guess = -1 is not a positive");
  ExpectRejected(h + ok + Row("0.02", "", "0.1", "", ""), 3,
                 "a row without an object has a value in column azimuth");
  ExpectRejected(h + ok + Row("20002", "obstacle2"), 3,
                 "beyond the 1000000 steps");
}

TEST(BearingLog, TheTruthOfAnObjectIsTheSameOnEveryRow) {
  const std::string h =
      "t,object,azimuth,elevation,uav_x,uav_y,uav_z,uav_vx,uav_vy,uav_vz,"
      "range_guess,truth_x,truth_y,truth_z\n";
  ExpectRejected(h + "0,obstacle1,0.1,0.2,0,0,0,1,0,0,300,1,2,3\n" +
                     "0.02,obstacle1,0.1,0.2,0,0,0,1,0,0,,1,2,4\n",
                 3, "the true position of obstacle1 differs from line 2");
  ExpectRejected(h + "0,obstacle1,0.1,0.2,0,0,0,1,0,0,300,1,,3\n", 2,
                 "give all of truth_x, truth_y, truth_z or none");
  ExpectRejected(h + "0,obstacle1,0.1,0.2,0,0,0,1,0,0,300,1,inf,3\n", 2,
                 "the true position of obstacle1 is not finite");
}

TEST(BearingLog, AFirstSightingNeedsARangeGuessOrTheDefault) {
  const std::string text = std::string(kHeader) + Row("0", "obstacle1") +
                           Row("0", "obstacle2", "0.1", "0.01", "");
  ExpectRejected(text, 3, "the first sighting of obstacle2 has no range_guess");
  BearingLog log;
  ASSERT_TRUE(Parse(text, log, 420.0).ok());
  EXPECT_EQ(log.range_guesses[0], 300.0);
  EXPECT_EQ(log.range_guesses[1], 420.0);
  EXPECT_TRUE(std::isnan(log.range_guesses[2]));  // never sighted
}

TEST(BearingLog, NonFiniteBearingsAndSigmasAreSkippedAndCounted) {
  const std::string text = std::string(kHeader) +             // line 1
                           Row("0", "obstacle1", "nan") +     // 2: skipped
                           Row("0", "obstacle2") +            // 3
                           Row("0.02", "obstacle1", "inf") +  // 4: skipped
                           Row("0.02", "obstacle2", "0.1", "nan") +     // 5
                           Row("0.04", "obstacle1", "0.3", "", "500");  // 6
  BearingLog log;
  ASSERT_TRUE(Parse(text, log).ok());
  EXPECT_EQ(log.skipped.bearing_not_finite, 2);
  EXPECT_EQ(log.skipped.first_bearing_line, 2);
  EXPECT_EQ(log.skipped.sigma_not_finite, 1);
  EXPECT_EQ(log.skipped.first_sigma_line, 5);
  EXPECT_EQ(log.skipped.total(), 3);
  // The skipped rows' steps stay (their UAV state is good), without them.
  ASSERT_EQ(log.steps.size(), 3u);
  EXPECT_FALSE(log.steps[0].sightings[0].has_value());
  EXPECT_TRUE(log.steps[0].sightings[1].has_value());
  EXPECT_FALSE(log.steps[1].sightings[0].has_value());
  EXPECT_FALSE(log.steps[1].sightings[1].has_value());
  ASSERT_TRUE(log.steps[2].sightings[0].has_value());
  // obstacle1's range guess is the one of its first sighting used.
  EXPECT_EQ(log.range_guesses[0], 500.0);
}

TEST(BearingLog, AnEmptyLogIsRejected) {
  BearingLog log;
  Status s = Parse("# only a comment\n", log);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(), "log.csv: no header line");
  s = Parse(kHeader, log);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(), "log.csv: no data rows");
}

TEST(BearingLog, TheRecordersHeaderLineReadsBack) {
  BearingLogHeader header;
  const std::string text = BearingLogHeaderLine(2, 0.01) + "\n" + kHeader;
  ASSERT_TRUE(ParseBearingLogHeader(text, "log.csv", header).ok());
  EXPECT_EQ(header.obstacles, 2);
  EXPECT_EQ(header.dt, 0.01);
  // Any other first line is no header: the config decides.
  ASSERT_TRUE(ParseBearingLogHeader("# two obstacles\n" + std::string(kHeader),
                                    "log.csv", header)
                  .ok());
  EXPECT_FALSE(header.obstacles.has_value());
  EXPECT_FALSE(header.dt.has_value());
  ASSERT_TRUE(ParseBearingLogHeader(kHeader, "log.csv", header).ok());
  EXPECT_FALSE(header.obstacles.has_value());
}

TEST(BearingLog, AMalformedAvoidlabHeaderIsRejectedAtLineOne) {
  BearingLogHeader header;
  for (const char* line :
       {"# avoidlab bearing log: scenario.obstacles = -1, sim.dt = 0.02",
        "# avoidlab bearing log: scenario.obstacles = 2x, sim.dt = 0.02",
        "# avoidlab bearing log: scenario.obstacles = 2, sim.dt = 0",
        "# avoidlab bearing log: scenario.obstacles = 2, sim.dt = nan"}) {
    const Status s = ParseBearingLogHeader(line, "log.csv", header);
    EXPECT_FALSE(s.ok()) << line;
    EXPECT_TRUE(s.reason().starts_with("log.csv:1: the avoidlab log header's"))
        << s.reason();
  }
}

}  // namespace
}  // namespace avoidlab
