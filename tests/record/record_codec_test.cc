#include "avoidlab/record/record_codec.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "avoidlab/record/runs_csv.h"

namespace avoidlab {
namespace {

std::string Encoded(const EpisodeResult& r) {
  std::string bytes;
  EncodeEpisodeResult(r, bytes);
  return bytes;
}

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// A result with every field set to something unusual: NaN with a payload,
// -0.0, infinities, text with NUL bytes, an empty track in the series.
EpisodeResult Unusual() {
  const double payload_nan = std::bit_cast<double>(0x7ff8'0000'dead'beefULL);
  EpisodeResult r;
  r.run = 0xffff'ffff'ffff'fff0ULL;
  r.status = RunStatus::kTimeout;
  r.reason = std::string("why\0not", 7);
  r.failure_code = FailureCode::kSolver;
  r.final_time = -0.0;
  r.steps = -3;
  r.obstacles = {{1.0, payload_nan, 2.5, -0.0, 1e-310},
                 {std::numeric_limits<double>::infinity(), 3, 4, 5, 6}};
  r.destination_miss = -std::numeric_limits<double>::infinity();
  r.tracks.resize(3);
  r.tracks[0].prerun_range_error = payload_nan;
  r.tracks[1].prerun_range_error = 0.125;
  r.saturated_steps = 7;
  r.track_failures = 2;
  r.track_failure_reason = "froze";
  r.arrival_time = 41.5;
  r.has_metrics = true;
  r.tracks[2].metrics.anees = payload_nan;
  r.tracks[1].metrics.within_sigma[2][2] = -0.0;
  auto series = std::make_shared<RunSeries>();
  TrackSample s;
  s.t = 0.02;
  s.closed_loop = true;
  s.sigma_ratio[2] = -0.0;
  s.range_by_reinitialization = payload_nan;
  series->samples = {{s, TrackSample{}}, {}};
  series->reference_time = {12.0, -1.0};
  r.series = series;
  r.run_cpu_seconds = 0.5;
  r.estimator_seconds = 0.25;
  r.track_steps = 99;
  return r;
}

TEST(EpisodeCodec, RoundTripIsBitExact) {
  const EpisodeResult r = Unusual();
  const std::string bytes = Encoded(r);
  std::string_view in = bytes;
  EpisodeResult back;
  ASSERT_TRUE(DecodeEpisodeResult(in, back));
  EXPECT_TRUE(in.empty());
  EXPECT_EQ(Encoded(back), bytes);  // every field, bit for bit
  EXPECT_EQ(back.run, r.run);
  EXPECT_EQ(back.reason, r.reason);
  EXPECT_EQ(back.status, RunStatus::kTimeout);
  EXPECT_EQ(back.failure_code, FailureCode::kSolver);
  EXPECT_EQ(Bits(back.final_time), Bits(-0.0));
  EXPECT_EQ(Bits(back.obstacles[0].closest_approach),
            Bits(r.obstacles[0].closest_approach));
  EXPECT_EQ(Bits(back.obstacles[0].range_error_at_closest), Bits(1e-310));
  EXPECT_EQ(Bits(back.tracks[0].prerun_range_error), 0x7ff8'0000'dead'beefULL);
  EXPECT_TRUE(back.has_metrics);
  EXPECT_EQ(Bits(back.tracks[2].metrics.anees), 0x7ff8'0000'dead'beefULL);
  EXPECT_EQ(Bits(back.tracks[1].metrics.within_sigma[2][2]), Bits(-0.0));
  EXPECT_EQ(back.arrival_time, 41.5);
  EXPECT_EQ(back.run_cpu_seconds, 0.5);
  ASSERT_NE(back.series, nullptr);
  ASSERT_EQ(back.series->samples.size(), 2u);
  EXPECT_TRUE(back.series->samples[0][0].closed_loop);
  EXPECT_FALSE(back.series->samples[0][1].closed_loop);
  EXPECT_TRUE(back.series->samples[1].empty());
  EXPECT_EQ(Bits(back.series->samples[0][0].sigma_ratio[2]), Bits(-0.0));
  EXPECT_EQ(Bits(back.series->samples[0][0].range_by_reinitialization),
            0x7ff8'0000'dead'beefULL);
  EXPECT_EQ(back.series->reference_time, r.series->reference_time);
  EXPECT_EQ(back.track_steps, 99);
}

TEST(EpisodeCodec, WithoutSeriesStaysWithout) {
  EpisodeResult r = Unusual();
  r.series.reset();
  const std::string bytes = Encoded(r);
  std::string_view in = bytes;
  EpisodeResult back;
  ASSERT_TRUE(DecodeEpisodeResult(in, back));
  EXPECT_EQ(back.series, nullptr);
  EXPECT_EQ(Encoded(back), bytes);
}

TEST(EpisodeCodec, WithoutMetricsStaysWithout) {
  EpisodeResult r = Unusual();
  r.has_metrics = false;
  const std::string bytes = Encoded(r);
  std::string_view in = bytes;
  EpisodeResult back;
  ASSERT_TRUE(DecodeEpisodeResult(in, back));
  EXPECT_FALSE(back.has_metrics);
  EXPECT_LT(bytes.size(), Encoded(Unusual()).size());
}

TEST(EpisodeCodec, ConsecutiveResultsDecodeInTurn) {
  EpisodeResult a = Unusual();
  EpisodeResult b;
  b.run = 5;
  std::string bytes = Encoded(a);
  EncodeEpisodeResult(b, bytes);
  std::string_view in = bytes;
  EpisodeResult x, y;
  ASSERT_TRUE(DecodeEpisodeResult(in, x));
  ASSERT_TRUE(DecodeEpisodeResult(in, y));
  EXPECT_TRUE(in.empty());
  EXPECT_EQ(x.run, a.run);
  EXPECT_EQ(y.run, 5u);
}

TEST(EpisodeCodec, TruncatedOrCorruptInputIsRefused) {
  const std::string bytes = Encoded(Unusual());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::string_view in(bytes.data(), n);
    EpisodeResult back;
    EXPECT_FALSE(DecodeEpisodeResult(in, back)) << "prefix of " << n;
  }
  std::string wrong_version = bytes;
  wrong_version[0] = static_cast<char>(wrong_version[0] + 1);
  std::string_view in = wrong_version;
  EpisodeResult back;
  EXPECT_FALSE(DecodeEpisodeResult(in, back));
  // A huge element count cannot allocate beyond the input: the obstacle
  // count, after the version, run, status, final time, steps and miss.
  std::string huge_count = Encoded(EpisodeResult{});
  const std::size_t obstacles_at = 4 + 8 + 4 + 8 + 8 + 8;
  for (std::size_t i = 0; i < 8; ++i) huge_count[obstacles_at + i] = '\xff';
  in = huge_count;
  EXPECT_FALSE(DecodeEpisodeResult(in, back));
}

}  // namespace
}  // namespace avoidlab
