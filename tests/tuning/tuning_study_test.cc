// A whole tuning study on a small problem, raced or not: killed and
// resumed, interrupted and resumed, and on 1 or 2 threads, it writes the
// same journal and the same tuned.toml as an uninterrupted run.

#include "avoidlab/tuning/tuning_study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "avoidlab/config/config_io.h"
#include "tests/tuning/test_support.h"

namespace avoidlab {
namespace {

using testing::JournalWithoutTiming;
using testing::ReadFile;

class TuningStudyTest : public ::testing::Test {
 protected:
  void SetUp() override { root_ = testing::FreshDirectory("study"); }
  void TearDown() override { std::filesystem::remove_all(root_); }

  static Config SmallConfig(int threads = 2) {
    Config c;
    c.monte_carlo.runs = 6;
    c.monte_carlo.threads = threads;
    c.tuning.max_evaluations = 8;
    c.tuning.validation_runs = 6;
    c.tuning.validation_seed = 99;
    // Fast: 0.05 s steps and RK4 everywhere; the search flies 1 sub-step,
    // the config as is 2, so the final_train phase runs too.
    c.sim.dt = 0.05;
    c.camera.rate_hz = 20;
    c.estimator.propagator = PropagatorKind::kRk4;
    c.estimator.rk4_substeps = 2;
    c.tuning.search_settings = {"estimator.rk4_substeps=1"};
    return c;
  }

  // A race on the same problem: stages of 4 and 12 runs at the loosest
  // level allowed, so that candidates stop on so few runs.
  static Config RacedConfig(int threads = 2) {
    Config c = SmallConfig(threads);
    c.monte_carlo.runs = 12;
    c.tuning.stages = {4, 12};
    c.tuning.race_alpha = 0.45;
    return c;
  }

  Status Study(const Config& config, const std::string& dir, bool resume,
               TuneCallbacks callbacks, TuneOutcome& outcome) {
    TuneRequest request;
    if (Status s = PlanTuning(config, request.plan); !s.ok()) return s;
    request.out_dir = root_ / dir;
    request.resume = resume;
    request.callbacks = std::move(callbacks);
    request.clock = testing::FakeClock(0.25);
    TuningStudy study(std::move(request));
    bool bad_input = false;
    if (Status s = study.Prepare(bad_input); !s.ok()) return s;
    return study.Run(outcome);
  }

  std::filesystem::path root_;
};

TEST_F(TuningStudyTest, ResumedAfterAKillWritesTheSameJournalAndOverlay) {
  TuneOutcome a;
  ASSERT_TRUE(Study(SmallConfig(), "a", false, {}, a).ok());
  ASSERT_FALSE(a.interrupted);
  EXPECT_EQ(a.evaluations, 8);
  for (const char* file :
       {"journal.jsonl", "tuned.toml", "report.md", "summary.json",
        "manifest.json", "validation/tuned/runs.csv",
        "validation/untuned/runs.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(root_ / "a" / file)) << file;
  }

  // "Killed" after the 3rd search evaluation has been journaled.
  TuneCallbacks dies;
  dies.on_evaluation = [](const EvaluationRecord& r, const SearchProgress&) {
    if (r.index == 3) throw std::runtime_error("killed");
  };
  TuneOutcome b;
  const Status killed = Study(SmallConfig(), "b", false, dies, b);
  ASSERT_FALSE(killed.ok());
  EXPECT_EQ(killed.reason(), "killed");
  TuneOutcome resumed;
  ASSERT_TRUE(Study(SmallConfig(), "b", true, {}, resumed).ok());
  EXPECT_EQ(resumed.replayed, 3);
  EXPECT_EQ(JournalWithoutTiming(root_ / "b" / "journal.jsonl"),
            JournalWithoutTiming(root_ / "a" / "journal.jsonl"));
  EXPECT_EQ(ReadFile(root_ / "b" / "tuned.toml"),
            ReadFile(root_ / "a" / "tuned.toml"));
  EXPECT_EQ(ReadFile(root_ / "b" / "validation/tuned/runs.csv"),
            ReadFile(root_ / "a" / "validation/tuned/runs.csv"));
}

TEST_F(TuningStudyTest, InterruptedStudyKeepsItsJournalAndResumes) {
  TuneOutcome a;
  ASSERT_TRUE(Study(SmallConfig(), "a", false, {}, a).ok());

  int asked = 0;
  TuneCallbacks ctrl_c;
  ctrl_c.stop_requested = [&asked] { return ++asked > 4; };
  TuneOutcome b;
  ASSERT_TRUE(Study(SmallConfig(), "b", false, ctrl_c, b).ok());
  EXPECT_TRUE(b.interrupted);
  EXPECT_EQ(b.evaluations, 4);
  EXPECT_NE(b.report.find("Interrupted"), std::string::npos);
  EXPECT_NE(ReadFile(root_ / "b" / "tuned.toml").find("INTERRUPTED"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(root_ / "b" / "validation"));

  TuneOutcome resumed;
  ASSERT_TRUE(Study(SmallConfig(), "b", true, {}, resumed).ok());
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(resumed.replayed, 4);
  EXPECT_EQ(JournalWithoutTiming(root_ / "b" / "journal.jsonl"),
            JournalWithoutTiming(root_ / "a" / "journal.jsonl"));
  EXPECT_EQ(ReadFile(root_ / "b" / "tuned.toml"),
            ReadFile(root_ / "a" / "tuned.toml"));
}

// The journal after its header (which records the thread count).
std::string Evaluations(const std::filesystem::path& journal) {
  const std::string text = JournalWithoutTiming(journal);
  return text.substr(text.find('\n') + 1);
}

TEST_F(TuningStudyTest, CtrlCDuringTheValidationStopsThereAndResumes) {
  TuneOutcome a;
  ASSERT_TRUE(Study(SmallConfig(), "a", false, {}, a).ok());
  // Asked before each of the 8 search evaluations, then before each fixed
  // evaluation after the search: stop before the second validation one.
  int asked = 0;
  TuneCallbacks ctrl_c;
  ctrl_c.stop_requested = [&asked] { return ++asked > 8 + 3; };
  TuneOutcome b;
  ASSERT_TRUE(Study(SmallConfig(), "b", false, ctrl_c, b).ok());
  EXPECT_TRUE(b.interrupted);
  EXPECT_EQ(b.evaluations, 8);
  EXPECT_NE(b.report.find("Interrupted"), std::string::npos);
  const std::string partial =
      JournalWithoutTiming(root_ / "b" / "journal.jsonl");
  EXPECT_NE(partial.find(R"("label":"untuned","objective")"),
            std::string::npos);
  TuneOutcome resumed;
  ASSERT_TRUE(Study(SmallConfig(), "b", true, {}, resumed).ok());
  EXPECT_FALSE(resumed.interrupted);
  EXPECT_EQ(JournalWithoutTiming(root_ / "b" / "journal.jsonl"),
            JournalWithoutTiming(root_ / "a" / "journal.jsonl"));
  EXPECT_EQ(ReadFile(root_ / "b" / "tuned.toml"),
            ReadFile(root_ / "a" / "tuned.toml"));
}

TEST_F(TuningStudyTest, OneAndTwoThreadsWriteTheSameJournal) {
  for (const bool raced : {false, true}) {
    SCOPED_TRACE(raced ? "raced" : "not raced");
    const std::string one = raced ? "raced_one" : "one";
    const std::string two = raced ? "raced_two" : "two";
    TuneOutcome a, b;
    ASSERT_TRUE(
        Study(raced ? RacedConfig(1) : SmallConfig(1), one, false, {}, a).ok());
    ASSERT_TRUE(
        Study(raced ? RacedConfig(2) : SmallConfig(2), two, false, {}, b).ok());
    const std::string evaluations = Evaluations(root_ / one / "journal.jsonl");
    EXPECT_GT(std::count(evaluations.begin(), evaluations.end(), '\n'), 10);
    EXPECT_EQ(evaluations, Evaluations(root_ / two / "journal.jsonl"));
    EXPECT_EQ(ReadFile(root_ / one / "tuned.toml"),
              ReadFile(root_ / two / "tuned.toml"));
  }
}

TEST_F(TuningStudyTest, ARaceStopsCandidatesAndResumesToTheSameJournal) {
  TuneOutcome a;
  ASSERT_TRUE(Study(RacedConfig(), "a", false, {}, a).ok());
  const std::string journal =
      JournalWithoutTiming(root_ / "a" / "journal.jsonl");
  EXPECT_NE(journal.find(R"("stopped":true)"), std::string::npos);
  const nlohmann::json summary =
      nlohmann::json::parse(ReadFile(root_ / "a" / "summary.json"));
  const long long flown = summary["training_episodes"]["flown"];
  const long long full = summary["training_episodes"]["without_racing"];
  EXPECT_LT(flown, full);
  // Baseline + 8 search evaluations (one may reuse the baseline) + the two
  // final_train flights: what each flew adds up.
  long long stopped = 0;
  for (long long n : summary["race"]["stopped_after_stage"]) stopped += n;
  EXPECT_GE(stopped, 1);
  EXPECT_EQ(full - flown, stopped * (12 - 4));
  EXPECT_NE(a.report.find("## Racing"), std::string::npos);
  EXPECT_NE(a.report.find("Paired t-test on the validation runs"),
            std::string::npos);

  TuneCallbacks dies;
  dies.on_evaluation = [](const EvaluationRecord& r, const SearchProgress&) {
    if (r.index == 4) throw std::runtime_error("killed");
  };
  TuneOutcome b;
  ASSERT_FALSE(Study(RacedConfig(), "b", false, dies, b).ok());
  TuneOutcome resumed;
  ASSERT_TRUE(Study(RacedConfig(), "b", true, {}, resumed).ok());
  EXPECT_EQ(resumed.replayed, 4);
  EXPECT_EQ(JournalWithoutTiming(root_ / "b" / "journal.jsonl"), journal);
  EXPECT_EQ(ReadFile(root_ / "b" / "tuned.toml"),
            ReadFile(root_ / "a" / "tuned.toml"));
}

TEST_F(TuningStudyTest, ResumeRefusesAnotherConfigAndFreshRunsRefuseAJournal) {
  TuneOutcome a;
  ASSERT_TRUE(Study(SmallConfig(), "a", false, {}, a).ok());
  const std::string journal =
      JournalWithoutTiming(root_ / "a" / "journal.jsonl");

  Config other = SmallConfig();
  other.estimator.q_range = 0.3;
  TuneOutcome b;
  Status s = Study(other, "a", true, {}, b);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("estimator.q_range was 0.2 and is now 0.3"),
            std::string::npos)
      << s.reason();

  s = Study(SmallConfig(), "a", false, {}, b);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("--resume"), std::string::npos) << s.reason();

  // Threads and a larger budget may change on resume: the search goes on
  // from where it ended, the journal keeps what it had.
  Config more = SmallConfig(1);
  more.tuning.max_evaluations = 10;
  const Status extended = Study(more, "a", true, {}, b);
  ASSERT_TRUE(extended.ok()) << extended.reason();
  EXPECT_EQ(b.replayed, 8);
  EXPECT_EQ(b.evaluations, 10);
  EXPECT_EQ(JournalWithoutTiming(root_ / "a" / "journal.jsonl")
                .substr(0, journal.size()),
            journal);

  Config fewer = SmallConfig();
  fewer.tuning.max_evaluations = 5;
  s = Study(fewer, "a", true, {}, b);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("tuning.max_evaluations = 5 is below"),
            std::string::npos);
}

}  // namespace
}  // namespace avoidlab
