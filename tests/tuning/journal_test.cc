// The journal and the replay: a search killed after k evaluations and
// resumed from its journal writes the same journal, byte for byte, and ends
// at the same point as an uninterrupted one.

#include "tuning/journal.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tuning/search.h"

namespace avoidlab {
namespace {

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("avoidlab_journal_test_" + name + "_" +
                    std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ParameterSpace Space() {
  Parameter x;
  x.key = "x";
  x.lo = -2.0;
  x.hi = 2.0;
  x.start = -1.2;
  Parameter y = x;
  y.key = "y";
  y.lo = -1.0;
  y.hi = 3.0;
  y.start = 1.0;
  Parameter q = x;
  q.key = "q";
  q.lo = 1e-6;
  q.hi = 1.0;
  q.scale = SearchScale::kLog;
  q.start = 1e-2;
  return ParameterSpace::FromParameters({x, y, q});
}

// Rosenbrock plus a log-scale bowl, with terms and details like a study's.
Evaluation Objective(const std::vector<double>& p) {
  const double r = (1 - p[0]) * (1 - p[0]) +
                   100 * (p[1] - p[0] * p[0]) * (p[1] - p[0] * p[0]);
  const double l = std::log10(p[2]) + 3.0;
  Evaluation e;
  e.objective = r + l * l;
  e.terms = {{"rosenbrock", r}, {"bowl", l * l}};
  e.details = {{"runs", 7}, {"note", "synthetic"}};
  return e;
}

SearchOptions Options(const std::string& algorithm) {
  SearchOptions o;
  o.nlopt.algorithm = algorithm;
  o.nlopt.max_evaluations = 40;
  o.nlopt.random_seed = 7;
  EXPECT_TRUE(CheckNloptSettings(o.nlopt, 3, o.kind).ok());
  return o;
}

// A fake clock: every evaluation takes 0.25 s.
Clock FakeClock() {
  auto now = std::make_shared<double>(0.0);
  return [now] { return *now += 0.125; };
}

std::string Uninterrupted(const std::filesystem::path& dir,
                          const std::string& algorithm, SearchResult& result) {
  Journal journal;
  EXPECT_TRUE(journal.Create(dir / "journal.jsonl", {{"type", "header"}}).ok());
  EvaluationLog log(&journal, {}, FakeClock());
  log.Fixed("baseline", "untuned", Space().StartPhysical(), Objective);
  result = RunSearch(Space(), Options(algorithm), Objective, log, {});
  log.Fixed("validation", "tuned",
            result.evaluations[static_cast<std::size_t>(result.best)].physical,
            Objective);
  return Read(dir / "journal.jsonl");
}

class ResumeAfterKill : public ::testing::TestWithParam<const char*> {};

TEST_P(ResumeAfterKill, GivesTheSameJournalAndResult) {
  const std::string algorithm = GetParam();
  const auto dir_a = TempDir("a");
  const auto dir_b = TempDir("b");
  SearchResult a;
  const std::string journal_a = Uninterrupted(dir_a, algorithm, a);

  for (int k : {0, 1, 17, 40}) {
    // Killed during search evaluation k + 1: the process dies mid-write,
    // leaving half a line.
    {
      std::filesystem::remove(dir_b / "journal.jsonl");
      Journal journal;
      ASSERT_TRUE(journal.Create(dir_b / "journal.jsonl", {{"type", "header"}}).ok());
      EvaluationLog log(&journal, {}, FakeClock());
      log.Fixed("baseline", "untuned", Space().StartPhysical(), Objective);
      int n = 0;
      const Evaluator dies = [&](const std::vector<double>& p) {
        if (++n > k) throw std::runtime_error("killed");
        return Objective(p);
      };
      if (k < 40) {
        EXPECT_THROW(RunSearch(Space(), Options(algorithm), dies, log, {}),
                     std::runtime_error);
      } else {  // the whole search is recorded; killed during validation
        RunSearch(Space(), Options(algorithm), dies, log, {});
      }
    }
    std::ofstream(dir_b / "journal.jsonl", std::ios::app) << R"({"type":"evaluation","pha)";

    Journal journal;
    nlohmann::json header;
    std::vector<EvaluationRecord> records;
    ASSERT_TRUE(journal.Open(dir_b / "journal.jsonl", header, records).ok());
    EXPECT_EQ(records.size(), static_cast<std::size_t>(k + 1));
    EvaluationLog log(&journal, records, FakeClock());
    log.Fixed("baseline", "untuned", Space().StartPhysical(), Objective);
    int fresh = 0;
    const Evaluator counted = [&](const std::vector<double>& p) {
      ++fresh;
      return Objective(p);
    };
    const SearchResult b = RunSearch(Space(), Options(algorithm), counted, log, {});
    log.Fixed("validation", "tuned",
              b.evaluations[static_cast<std::size_t>(b.best)].physical, Objective);
    EXPECT_EQ(b.replayed, k);
    EXPECT_EQ(fresh, 40 - k) << "finished evaluations are not re-run";
    EXPECT_EQ(Read(dir_b / "journal.jsonl"), journal_a) << "k = " << k;
    EXPECT_EQ(b.best, a.best);
    EXPECT_EQ(b.stop_reason, a.stop_reason);
  }
  std::filesystem::remove_all(dir_a);
  std::filesystem::remove_all(dir_b);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, ResumeAfterKill,
                         ::testing::Values("LN_BOBYQA", "LN_SBPLX",
                                           "GN_CRS2_LM", "GN_DIRECT_L"));

TEST(Journal, ReplayOfAnotherSearchIsRefused) {
  const auto dir = TempDir("mismatch");
  SearchResult a;
  Uninterrupted(dir, "LN_BOBYQA", a);
  Journal journal;
  nlohmann::json header;
  std::vector<EvaluationRecord> records;
  ASSERT_TRUE(journal.Open(dir / "journal.jsonl", header, records).ok());
  EvaluationLog log(&journal, records, FakeClock());
  EXPECT_THROW(RunSearch(Space(), Options("LN_SBPLX"), Objective, log, {}),
               JournalMismatch);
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
  ASSERT_TRUE(EvaluationRecord::FromJson(
                  nlohmann::json::parse(r.ToJson().dump()), back)
                  .ok());
  EXPECT_EQ(back.unit, r.unit);
  EXPECT_EQ(back.physical, r.physical);
  EXPECT_EQ(back.objective, r.objective);
  EXPECT_EQ(back.ToJson().dump(), r.ToJson().dump());
}

TEST(Journal, OpenRejectsWhatIsNotAJournal) {
  const auto dir = TempDir("bad");
  std::ofstream(dir / "empty.jsonl") << "";
  std::ofstream(dir / "noheader.jsonl") << R"({"type":"evaluation"})" << "\n";
  std::ofstream(dir / "garbage.jsonl") << R"({"type":"header"})" << "\nnot json\n";
  for (const char* name : {"empty.jsonl", "noheader.jsonl", "garbage.jsonl",
                           "missing.jsonl"}) {
    Journal journal;
    nlohmann::json header;
    std::vector<EvaluationRecord> records;
    EXPECT_FALSE(journal.Open(dir / name, header, records).ok()) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace avoidlab
