// The journal and the replay: a search killed after k evaluations and
// resumed from its journal writes the same journal, byte for byte, and ends
// at the same point as an uninterrupted one.

#include "avoidlab/tuning/journal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "avoidlab/tuning/search.h"
#include "tests/tuning/test_support.h"

namespace avoidlab {
namespace {

using testing::FakeClock;
using testing::FreshDirectory;
using testing::MakeParameter;
using testing::ReadFile;

ParameterSpace Space() {
  return ParameterSpace::FromParameters(
      {MakeParameter("x", -2.0, 2.0, SearchScale::kLinear, -1.2),
       MakeParameter("y", -1.0, 3.0, SearchScale::kLinear, 1.0),
       MakeParameter("q", 1e-6, 1.0, SearchScale::kLog, 1e-2)});
}

// Rosenbrock plus a log-scale bowl, with terms and details like a study's.
Evaluation QuadraticObjective(const std::vector<double>& p) {
  const double r = (1 - p[0]) * (1 - p[0]) +
                   100 * (p[1] - p[0] * p[0]) * (p[1] - p[0] * p[0]);
  const double l = std::log10(p[2]) + 3.0;
  Evaluation e;
  e.objective = r + l * l;
  e.terms = {{"rosenbrock", r}, {"bowl", l * l}};
  e.details = {{"runs", 7}, {"note", "synthetic"}};
  return e;
}

// "ALGORITHM" or "ALGORITHM*k" for k local searches.
SearchOptions Options(const std::string& spec) {
  SearchOptions o;
  const std::size_t star = spec.find('*');
  o.nlopt.algorithm = spec.substr(0, star);
  o.starts = star == std::string::npos ? 1 : std::stoi(spec.substr(star + 1));
  o.nlopt.max_evaluations = 40;
  o.nlopt.random_seed = 7;
  EXPECT_TRUE(CheckSearchOptions(o, 3).ok());
  return o;
}

std::string Uninterrupted(const std::filesystem::path& dir,
                          const std::string& algorithm, SearchResult& result) {
  Journal journal;
  EXPECT_TRUE(journal.Create(dir / "journal.jsonl", {{"type", "header"}}).ok());
  EvaluationLog log(&journal, {}, FakeClock(0.125));
  log.Fixed("baseline", "untuned", Space().StartPhysical(), QuadraticObjective);
  result = RunSearch(Space(), Options(algorithm), QuadraticObjective, log, {});
  log.Fixed("validation", "tuned",
            result.evaluations[static_cast<std::size_t>(result.best)].physical,
            QuadraticObjective);
  return ReadFile(dir / "journal.jsonl");
}

class ResumeAfterKill : public ::testing::TestWithParam<const char*> {};

TEST_P(ResumeAfterKill, GivesTheSameJournalAndResult) {
  const std::string algorithm = GetParam();
  const auto dir_a = FreshDirectory("a");
  const auto dir_b = FreshDirectory("b");
  SearchResult a;
  const std::string journal_a = Uninterrupted(dir_a, algorithm, a);

  for (int k : {0, 1, 17, 40}) {
    // Killed during search evaluation k + 1: the process dies mid-write,
    // leaving half a line.
    {
      std::filesystem::remove(dir_b / "journal.jsonl");
      Journal journal;
      ASSERT_TRUE(
          journal.Create(dir_b / "journal.jsonl", {{"type", "header"}}).ok());
      EvaluationLog log(&journal, {}, FakeClock(0.125));
      log.Fixed("baseline", "untuned", Space().StartPhysical(),
                QuadraticObjective);
      int n = 0;
      const Evaluator dies = [&](const std::vector<double>& p) {
        if (++n > k) throw std::runtime_error("killed");
        return QuadraticObjective(p);
      };
      if (k < 40) {
        EXPECT_THROW(RunSearch(Space(), Options(algorithm), dies, log, {}),
                     std::runtime_error);
      } else {  // the whole search is recorded; killed during validation
        RunSearch(Space(), Options(algorithm), dies, log, {});
      }
    }
    std::ofstream(dir_b / "journal.jsonl", std::ios::app)
        << R"({"type":"evaluation","pha)";

    Journal journal;
    nlohmann::json header;
    std::vector<EvaluationRecord> records;
    ASSERT_TRUE(journal.Open(dir_b / "journal.jsonl", header, records).ok());
    ASSERT_TRUE(journal.PrepareAppend().ok());
    EXPECT_EQ(records.size(), static_cast<std::size_t>(k + 1));
    EvaluationLog log(&journal, records, FakeClock(0.125));
    log.Fixed("baseline", "untuned", Space().StartPhysical(),
              QuadraticObjective);
    int fresh = 0;
    const Evaluator counted = [&](const std::vector<double>& p) {
      ++fresh;
      return QuadraticObjective(p);
    };
    const SearchResult b =
        RunSearch(Space(), Options(algorithm), counted, log, {});
    log.Fixed("validation", "tuned",
              b.evaluations[static_cast<std::size_t>(b.best)].physical,
              QuadraticObjective);
    EXPECT_EQ(b.replayed, k);
    EXPECT_EQ(fresh, 40 - k) << "finished evaluations are not re-run";
    EXPECT_EQ(ReadFile(dir_b / "journal.jsonl"), journal_a) << "k = " << k;
    EXPECT_EQ(b.best, a.best);
    EXPECT_EQ(b.stop_reason, a.stop_reason);
  }
  std::filesystem::remove_all(dir_a);
  std::filesystem::remove_all(dir_b);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, ResumeAfterKill,
                         ::testing::Values("LN_BOBYQA", "LN_SBPLX",
                                           "LN_NELDERMEAD*3", "GN_CRS2_LM",
                                           "GN_DIRECT_L", "TPE"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name) {
                             if (c == '*') c = '_';
                           }
                           return name;
                         });

// Replays the uninterrupted BOBYQA journal into another search: refused.
void ExpectReplayRefused(const std::string& name, const SearchOptions& other) {
  const auto dir = FreshDirectory(name);
  SearchResult a;
  Uninterrupted(dir, "LN_BOBYQA", a);
  Journal journal;
  nlohmann::json header;
  std::vector<EvaluationRecord> records;
  ASSERT_TRUE(journal.Open(dir / "journal.jsonl", header, records).ok());
  EvaluationLog log(&journal, records, FakeClock(0.125));
  EXPECT_THROW(RunSearch(Space(), other, QuadraticObjective, log, {}),
               JournalMismatch);
  std::filesystem::remove_all(dir);
}

TEST(Journal, ReplayOfAnotherSearchIsRefused) {
  ExpectReplayRefused("mismatch", Options("LN_SBPLX"));
}

TEST(Journal, AJournalWithMoreSearchEvaluationsIsRefused) {
  SearchOptions shorter = Options("LN_BOBYQA");
  shorter.nlopt.max_evaluations = 30;
  ExpectReplayRefused("longer", shorter);
}

TEST(Journal, OpenDoesNotChangeTheFileAndLocksIt) {
  const auto dir = FreshDirectory("lock");
  SearchResult a;
  const std::string text = Uninterrupted(dir, "LN_BOBYQA", a) + "{\"torn";
  std::ofstream(dir / "journal.jsonl", std::ios::app) << "{\"torn";
  {
    Journal journal;
    nlohmann::json header;
    std::vector<EvaluationRecord> records;
    ASSERT_TRUE(journal.Open(dir / "journal.jsonl", header, records).ok());
    EXPECT_EQ(ReadFile(dir / "journal.jsonl"), text)
        << "a refused resume changes nothing";
    Journal second;
    const Status busy = second.Open(dir / "journal.jsonl", header, records);
    EXPECT_FALSE(busy.ok());
    EXPECT_NE(busy.reason().find("in use"), std::string::npos) << busy.reason();
    ASSERT_TRUE(journal.PrepareAppend().ok());
    EXPECT_EQ(ReadFile(dir / "journal.jsonl") + "{\"torn", text);
  }
  Journal fresh;
  EXPECT_FALSE(fresh.Create(dir / "journal.jsonl", {{"type", "header"}}).ok())
      << "Create never overwrites";
  std::filesystem::remove_all(dir);
}

TEST(Journal, RecordsRoundTripExactly) {
  EvaluationRecord r;
  r.phase = "search";
  r.index = 3;
  r.start = 1;
  r.unit = {0.1, 1.0 / 3.0};
  r.physical = {5e-324, 0.025000000000000057};
  r.objective = 2.0 / 3.0;
  r.terms = {{"s1", 0.9}};
  r.details = {{"runs", 100}};
  r.wall_seconds = 1.5;
  EvaluationRecord back;
  ASSERT_TRUE(
      EvaluationRecord::FromJson(nlohmann::json::parse(r.ToJson().dump()), back)
          .ok());
  EXPECT_EQ(back.unit, r.unit);
  EXPECT_EQ(back.physical, r.physical);
  EXPECT_EQ(back.objective, r.objective);
  EXPECT_EQ(back.ToJson().dump(), r.ToJson().dump());
}

TEST(Journal, OpenRejectsWhatIsNotAJournal) {
  const auto dir = FreshDirectory("bad");
  std::ofstream(dir / "empty.jsonl") << "";
  std::ofstream(dir / "noheader.jsonl") << R"({"type":"evaluation"})"
                                        << "\n";
  std::ofstream(dir / "garbage.jsonl") << R"({"type":"header"})"
                                       << "\nnot json\n";
  for (const char* name :
       {"empty.jsonl", "noheader.jsonl", "garbage.jsonl", "missing.jsonl"}) {
    Journal journal;
    nlohmann::json header;
    std::vector<EvaluationRecord> records;
    EXPECT_FALSE(journal.Open(dir / name, header, records).ok()) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace avoidlab
