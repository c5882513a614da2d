// Faults injected through the test seams (episode/estimator_fault_seam.h and
// SetWriteFaultForTesting): each is contained. A faulty estimator fails
// its own run with the reason and the study completes, every other run
// unchanged; a failed write ends the study cleanly, with whole rows in
// runs.partial.csv, no temporaries and no complete-looking file set; a
// stop request ends it with an interrupted summary, and resuming gives the
// runs.csv of an uninterrupted study byte for byte.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "avoidlab/episode/estimator_fault_seam.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/atomic_files.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/study/study.h"

namespace avoidlab {
namespace {

enum class Fault { kNaN, kThrow, kSolverFailure };

// Delegates to the real estimator; from its `at_update`-th update on it
// misbehaves as told.
class FaultyEstimator final : public Estimator {
 public:
  FaultyEstimator(std::unique_ptr<Estimator> inner, Fault fault, int at_update)
      : inner_(std::move(inner)), fault_(fault), at_update_(at_update) {}

  std::string_view name() const override { return inner_->name(); }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override {
    return inner_->Initialize(uav, first, range_guess);
  }
  Status Predict(const UavMotion& motion) override {
    return inner_->Predict(motion);
  }
  Status Update(const UavState& uav, const Bearing& measurement) override {
    if (++updates_ >= at_update_) {
      switch (fault_) {
        case Fault::kNaN:
          broken_ = true;  // says nothing, reports NaN from now on
          return Status::Ok();
        case Fault::kThrow:
          throw std::runtime_error("injected fault");
        case Fault::kSolverFailure:
          return Status::Error(FailureCode::kSolver, "injected solver failure");
      }
    }
    return inner_->Update(uav, measurement);
  }
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& point) override {
    return inner_->Reinitialize(uav, point);
  }
  Eigen::Vector3d InertialPosition(const UavState& uav) const override {
    return broken_ ? Eigen::Vector3d::Constant(kNaN)
                   : inner_->InertialPosition(uav);
  }
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override {
    return broken_ ? Eigen::Matrix3d::Constant(kNaN)
                   : inner_->InertialCovariance(uav);
  }
  NativeEstimate Native() const override {
    NativeEstimate n = inner_->Native();
    if (broken_) n.x.setConstant(kNaN);
    return n;
  }
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override {
    return inner_->NativeOf(uav, object);
  }
  const Innovation& LastInnovation() const override {
    return inner_->LastInnovation();
  }

 private:
  std::unique_ptr<Estimator> inner_;
  Fault fault_;
  int at_update_;
  int updates_ = 0;
  bool broken_ = false;
};

constexpr std::uint64_t kFaultyRun = 3;

// Obstacle 1 of run 3 fails at its 600th update (after the pre-run).
class FaultInjection : public ::testing::TestWithParam<Fault> {
 protected:
  void SetUp() override {
    SetEstimatorWrapperForTesting(
        [fault = GetParam()](std::unique_ptr<Estimator> inner,
                             std::uint64_t run,
                             int object) -> std::unique_ptr<Estimator> {
          if (run != kFaultyRun || object != 0) return inner;
          return std::make_unique<FaultyEstimator>(std::move(inner), fault,
                                                   600);
        });
  }
  void TearDown() override { SetEstimatorWrapperForTesting({}); }
};

TEST_P(FaultInjection, OnlyThatRunFailsWithItsReasonAndTheStudyCompletes) {
  Config config;
  config.monte_carlo.runs = 6;
  config.monte_carlo.seed = 11;
  const std::vector<EpisodeResult> faulty = RunMonteCarlo(config, 2, {});
  SetEstimatorWrapperForTesting({});
  const std::vector<EpisodeResult> clean = RunMonteCarlo(config, 2, {});
  ASSERT_EQ(faulty.size(), 6u);
  for (std::size_t i = 0; i < faulty.size(); ++i) {
    if (i == kFaultyRun) continue;
    EXPECT_EQ(RunsCsvRow(faulty[i], {1, false}),
              RunsCsvRow(clean[i], {1, false}))
        << "run " << i;
  }
  const EpisodeResult& r = faulty[kFaultyRun];
  EXPECT_EQ(r.status, RunStatus::kFailed);
  switch (GetParam()) {
    case Fault::kNaN:
      EXPECT_EQ(r.failure_code, FailureCode::kNonFinite) << r.reason;
      EXPECT_NE(r.reason.find("not finite"), std::string::npos) << r.reason;
      break;
    case Fault::kThrow:
      EXPECT_EQ(r.failure_code, FailureCode::kException);
      EXPECT_NE(r.reason.find("injected fault"), std::string::npos);
      break;
    case Fault::kSolverFailure:
      EXPECT_EQ(r.failure_code, FailureCode::kSolver);
      EXPECT_NE(r.reason.find("obstacle 1"), std::string::npos) << r.reason;
      break;
  }
  // The summary counts it.
  EXPECT_EQ(Summarize(faulty).failed, Summarize(clean).failed + 1);
}

TEST_P(FaultInjection, FreezeTrackKeepsTheRunFlying) {
  if (GetParam() == Fault::kThrow) GTEST_SKIP() << "an exception ends a run";
  Config config;
  config.monte_carlo.runs = 6;
  config.monte_carlo.seed = 11;
  config.sim.on_track_failure = TrackFailurePolicy::kFreezeTrack;
  const std::vector<EpisodeResult> results = RunMonteCarlo(config, 2, {});
  // The track freezes on its last good estimate (a NaN estimate is caught
  // before guidance sees it) and the flight goes on.
  const EpisodeResult& r = results[kFaultyRun];
  EXPECT_NE(r.status, RunStatus::kFailed) << r.reason;
  EXPECT_EQ(r.track_failures, 1);
  EXPECT_NE(r.track_failure_reason.find("obstacle 1"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Faults, FaultInjection,
                         ::testing::Values(Fault::kNaN, Fault::kThrow,
                                           Fault::kSolverFailure),
                         [](const auto& info) {
                           switch (info.param) {
                             case Fault::kNaN:
                               return std::string("NaN");
                             case Fault::kThrow:
                               return std::string("Throw");
                             case Fault::kSolverFailure:
                               return std::string("SolverFailure");
                           }
                           return std::string("unknown");
                         });

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

bool HasTemporaries(const std::filesystem::path& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".tmp") return true;
  }
  return false;
}

class StudyDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("avoidlab_fault_" +
         std::string(
             ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    config_.monte_carlo.runs = 6;
    config_.monte_carlo.seed = 4;
    // Fast: what is tested is the files, not the propagator.
    config_.estimator.propagator = PropagatorKind::kRk4;
  }
  void TearDown() override {
    SetWriteFaultForTesting(0);
    std::filesystem::remove_all(dir_);
  }
  StudyRequest Request(const std::filesystem::path& dir) const {
    StudyRequest r;
    r.config = config_;
    r.label = "test";
    r.out_dir = dir;
    r.quiet = true;
    r.invocation = nlohmann::json::array({"avoidlab", "mc"});
    return r;
  }
  std::filesystem::path dir_;
  Config config_;
};

// Write k fails, for every k a study makes: 1 manifest (running), 1 header,
// 6 rows, then runs.csv, summary.json, manifest.json.
TEST_F(StudyDirectory, AFailedWriteEndsTheStudyCleanlyWhereverItHappens) {
  const std::filesystem::path reference = dir_ / "reference";
  StudyOutcome outcome;
  ASSERT_TRUE(RunStudy(Request(reference), outcome).ok());
  const std::string expected = ReadFile(reference / "runs.csv");
  for (long long k = 1; k <= 11; ++k) {
    SCOPED_TRACE("write " + std::to_string(k) + " fails");
    const std::filesystem::path dir = dir_ / std::to_string(k);
    SetWriteFaultForTesting(k);
    StudyOutcome failed;
    EXPECT_FALSE(RunStudy(Request(dir), failed).ok());
    SetWriteFaultForTesting(0);
    if (!std::filesystem::exists(dir)) continue;
    EXPECT_FALSE(HasTemporaries(dir));
    // Never the final set without the study being complete.
    EXPECT_FALSE(std::filesystem::exists(dir / "runs.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
    // Whole rows only: every row of the partial file is a row of the
    // complete study's runs.csv.
    const std::string partial = ReadFile(dir / "runs.partial.csv");
    std::istringstream lines(partial);
    std::string line;
    while (std::getline(lines, line)) {
      EXPECT_NE(expected.find(line + "\n"), std::string::npos) << line;
    }
    EXPECT_TRUE(partial.empty() || partial.back() == '\n');
    // And the study resumes from there to the same runs.csv.
    if (std::filesystem::exists(dir / "manifest.json")) {
      StudyRequest resume = Request(dir);
      resume.resume = true;
      StudyOutcome resumed;
      ASSERT_TRUE(RunStudy(resume, resumed).ok());
      EXPECT_EQ(ReadFile(dir / "runs.csv"), expected);
      EXPECT_FALSE(std::filesystem::exists(dir / "runs.partial.csv"));
    }
  }
}

TEST_F(StudyDirectory, AStopWritesAnInterruptedSummaryAndResumesBitIdentical) {
  const std::filesystem::path reference = dir_ / "reference";
  StudyOutcome outcome;
  ASSERT_TRUE(RunStudy(Request(reference), outcome).ok());

  const std::filesystem::path dir = dir_ / "stopped";
  StudyRequest request = Request(dir);
  std::atomic<int> asked{0};
  request.stop_requested = [&asked] { return ++asked > 3; };
  StudyOutcome stopped;
  ASSERT_TRUE(RunStudy(request, stopped).ok());
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_LT(stopped.results.size(), 6u);
  EXPECT_FALSE(std::filesystem::exists(dir / "runs.csv"));
  const nlohmann::json summary =
      nlohmann::json::parse(ReadFile(dir / "summary.json"));
  const nlohmann::json manifest =
      nlohmann::json::parse(ReadFile(dir / "manifest.json"));
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_EQ(manifest["status"], "interrupted");
  EXPECT_EQ(manifest["runs_completed"].get<long long>(),
            static_cast<long long>(stopped.results.size()));

  StudyRequest resume = Request(dir);
  resume.resume = true;
  StudyOutcome resumed;
  ASSERT_TRUE(RunStudy(resume, resumed).ok());
  EXPECT_EQ(resumed.resumed_runs,
            static_cast<long long>(stopped.results.size()));
  EXPECT_EQ(ReadFile(dir / "runs.csv"), ReadFile(reference / "runs.csv"));
  // The summary counts the same runs the same way.
  nlohmann::json a = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  nlohmann::json b =
      nlohmann::json::parse(ReadFile(reference / "summary.json"));
  for (const char* key : {"wall_seconds", "threads"}) {
    a.erase(key);
    b.erase(key);
  }
  EXPECT_EQ(a, b);
}

TEST_F(StudyDirectory, ResumeRefusesAnotherConfigNamingTheKey) {
  const std::filesystem::path dir = dir_ / "study";
  StudyRequest request = Request(dir);
  std::atomic<int> asked{0};
  request.stop_requested = [&asked] { return ++asked > 3; };
  StudyOutcome stopped;
  ASSERT_TRUE(RunStudy(request, stopped).ok());
  StudyRequest resume = Request(dir);
  resume.resume = true;
  resume.config.guidance.law = GuidanceLawKind::kNgg;
  StudyOutcome outcome;
  bool bad_input = false;
  const Status s = RunStudy(resume, outcome, &bad_input);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(bad_input);
  EXPECT_NE(s.reason().find("guidance.law"), std::string::npos) << s.reason();
}

}  // namespace
}  // namespace avoidlab
