// `studies diff`: only the settings that differ, bands from the runs
// tables, and paired tests only on common runs.

#include "avoidlab/database/study_diff.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "avoidlab/record/runs_csv.h"

namespace avoidlab {
namespace {

TEST(StudyDiff, OnlyTheSettingsThatDiffer) {
  const nlohmann::json a = {
      {"guidance", {{"law", "dgg"}, {"k", 5}}}, {"seed", 1}, {"only_a", true}};
  const nlohmann::json b = {{"guidance", {{"law", "ngg"}, {"k", 5}}},
                            {"seed", 1}};
  const std::vector<SettingDifference> d = DifferingSettings(a, b);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].key, "guidance.law");
  EXPECT_EQ(d[0].a, "dgg");
  EXPECT_EQ(d[0].b, "ngg");
  EXPECT_EQ(d[1].key, "only_a");
  EXPECT_EQ(d[1].b, "(none)");
  EXPECT_TRUE(DifferingSettings(a, a).empty());
}

// A runs table of `n` runs starting at run `first`, inside S-1 when
// inside(i).
template <typename Inside>
Table Runs(long long first, long long n, Inside inside) {
  const TableSchema schema = RunsSchema({1, false});
  Table t(schema);
  for (long long i = first; i < first + n; ++i) {
    for (const TableColumn& c : schema.columns) {
      if (c.name == "run") {
        t.Integer(i);
      } else if (c.name == "status") {
        t.Text(inside(i) ? "ok" : "failed");
      } else if (c.name.starts_with("S") && c.name.ends_with("_all")) {
        t.Integer(inside(i) ? 1 : 0);
      } else if (c.type == CellType::kText) {
        t.Text("");
      } else {
        t.Empty();
      }
    }
  }
  return t;
}

TEST(StudyDiff, BandsAndPairedTestsFromTheRunsTables) {
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("avoidlab_diff_" + std::to_string(getpid()) + ".sqlite"))
          .string();
  std::filesystem::remove(path);
  std::unique_ptr<StudyDatabase> db;
  ASSERT_TRUE(StudyDatabase::Open(path, true, db).ok());
  auto study = [&](Table runs) {
    long long id = 0;
    EXPECT_TRUE(db->Begin("mc", "s", "/s", {}, id).ok());
    StudyDatabase::Contents c;
    c.status = "complete";
    c.tables.push_back({"", std::move(runs)});
    EXPECT_TRUE(db->Finish(id, c).ok());
    return id;
  };
  // A: every even run inside; B: every run inside; B flies runs 10..49.
  const long long a =
      study(Runs(0, 40, [](long long i) { return i % 2 == 0; }));
  const long long b = study(Runs(10, 40, [](long long) { return true; }));
  std::vector<PartBands> ba, bb;
  ASSERT_TRUE(ReadStudyBands(*db, a, ba).ok());
  ASSERT_TRUE(ReadStudyBands(*db, b, bb).ok());
  ASSERT_EQ(ba.size(), 1u);
  EXPECT_EQ(ba[0].runs, 40);
  EXPECT_EQ(ba[0].failed, 20);
  EXPECT_DOUBLE_EQ(ba[0].bands[0].percent, 50.0);
  EXPECT_DOUBLE_EQ(bb[0].bands[4].percent, 100.0);

  ASSERT_EQ(MatchParts(ba, bb).size(), 1u);
  const PairedBands p = PairBands(ba[0], bb[0]);
  EXPECT_EQ(p.common, 30);  // runs 10..39
  EXPECT_EQ(p.counts[0].only_variant, 15);
  EXPECT_EQ(p.counts[0].both, 15);
  EXPECT_DOUBLE_EQ(p.difference[0].difference, 0.5);
  EXPECT_LT(p.p_value[0], 1e-3);
  db.reset();  // closed first, so that SQLite takes its -wal and -shm along
  std::filesystem::remove(path);
}

TEST(StudyDiff, RunsAreCommonOnlyWithTheSameSeedAndScenario) {
  StudyRow a, b;
  a.seed = b.seed = 3;
  a.manifest = {{"config", {{"scenario", {{"obstacles", 1}}}}}};
  b.manifest = a.manifest;
  EXPECT_EQ(CommonRunsReason(a, b), "");
  b.seed = 4;
  EXPECT_EQ(CommonRunsReason(a, b), "the seeds differ (3, 4)");
  b.seed = 3;
  b.manifest["config"]["scenario"]["obstacles"] = 2;
  EXPECT_NE(CommonRunsReason(a, b).find("scenarios differ"), std::string::npos);
}

}  // namespace
}  // namespace avoidlab
