// The study database: every declared table reads back as the CSV it was
// (empty cells, nan and inf, quoted texts, per-object columns); studies
// begin, finish, resume and are deleted; writers at once lose nothing; a
// study whose process died is marked interrupted; and every bad file is a
// clear error naming it that changes nothing.

#include "avoidlab/database/study_database.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "avoidlab/comparison/declared_tables.h"
#include "avoidlab/record/runs_csv.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

class StudyDatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("avoidlab_db_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }
  static std::string Bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  fs::path dir_;
};

nlohmann::json SomeManifest(long long seed) {
  return {{"tool", "avoidlab"},
          {"started_utc", "2026-12-24T08:00:00Z"},
          {"seed", seed},
          {"runs", 3},
          {"config", {{"monte_carlo", {{"seed", seed}}}}},
          {"config_toml", "[monte_carlo]\nseed = " + std::to_string(seed)},
          {"build", {{"git", "abc123-dirty"}, {"version", "0.1.0"}}}};
}

// Three rows of every kind of cell a column may hold.
Table SampleTable(const TableSchema& schema) {
  Table t(schema);
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  for (int r = 0; r < 3; ++r) {
    for (std::size_t k = 0; k < schema.columns.size(); ++k) {
      const TableColumn& c = schema.columns[k];
      const int pick = static_cast<int>((k + static_cast<std::size_t>(r)) % 4);
      if (c.type == CellType::kText) {
        const char* texts[] = {"ok", "", "a, \"quoted\" text", "x"};
        t.Text(texts[pick]);
      } else if (c.type == CellType::kInteger) {
        if (pick == 1) {
          t.Empty();
        } else {
          t.Integer(pick == 2 ? -7 : 40 + r);
        }
      } else {
        const double reals[] = {0.1 + r, kNan, -kInf, 1.0 / 3.0};
        if (pick == 3 && r == 2) {
          t.Empty();
        } else {
          t.Real(reals[pick]);
        }
      }
    }
  }
  return t;
}

std::vector<TableSchema> EveryTableSchema() {
  std::vector<TableSchema> schemas = {RunsSchema({2, true}),
                                      RunsSchema({1, false}), TimingSchema()};
  for (const TableSchema* s : DeclaredTables()) {
    schemas.push_back(ExpandedSchema(*s, 2));
  }
  return schemas;
}

TEST_F(StudyDatabaseTest, EveryDeclaredTableReadsBackAsItsCsv) {
  std::unique_ptr<StudyDatabase> db;
  ASSERT_TRUE(StudyDatabase::Open(Path("a.sqlite"), true, db).ok());
  long long id = 0;
  ASSERT_TRUE(db->Begin("mc", "a", "/x/a", SomeManifest(1), id).ok());
  StudyDatabase::Contents contents;
  contents.status = "complete";
  contents.manifest = SomeManifest(1);
  const std::vector<TableSchema> schemas = EveryTableSchema();
  for (std::size_t i = 0; i < schemas.size(); ++i) {
    contents.tables.push_back(
        {"part" + std::to_string(i), SampleTable(schemas[i])});
  }
  ASSERT_TRUE(db->Finish(id, contents).ok());

  std::vector<StoredTable> stored;
  ASSERT_TRUE(db->Tables(id, stored).ok());
  ASSERT_EQ(stored.size(), schemas.size());
  for (const auto& [part, table] : contents.tables) {
    std::optional<Table> back;
    ASSERT_TRUE(db->ReadTable(id, table.schema().name, part, back).ok());
    ASSERT_TRUE(back) << table.schema().name;
    EXPECT_EQ(TableCsv(*back), TableCsv(table)) << table.schema().name;
  }
  // A second study with another layout of runs adds its columns.
  long long id2 = 0;
  ASSERT_TRUE(db->Begin("mc", "b", "/x/b", SomeManifest(2), id2).ok());
  StudyDatabase::Contents more;
  more.status = "complete";
  more.tables.push_back({"", SampleTable(RunsSchema({3, true}))});
  ASSERT_TRUE(db->Finish(id2, more).ok());
  std::optional<Table> back;
  ASSERT_TRUE(db->ReadTable(id2, "runs", "", back).ok());
  ASSERT_TRUE(back);
  EXPECT_EQ(TableCsv(*back), TableCsv(more.tables[0].table));
}

TEST_F(StudyDatabaseTest, ColumnsThatDifferOnlyInCaseGetDistinctNames) {
  const std::vector<std::string> names = SqlColumnNames(RunsSchema({1, false}));
  EXPECT_NE(std::find(names.begin(), names.end(), "D1_m"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "d1_m__2"), names.end());
}

TEST_F(StudyDatabaseTest, StudiesListFilterAndGet) {
  std::unique_ptr<StudyDatabase> db;
  ASSERT_TRUE(StudyDatabase::Open(Path("a.sqlite"), true, db).ok());
  long long a = 0, b = 0;
  ASSERT_TRUE(db->Begin("mc", "a", "/r/a", SomeManifest(1), a).ok());
  ASSERT_TRUE(db->Begin("tune", "b", "/r/b", SomeManifest(5), b).ok());
  StudyDatabase::Contents done;
  done.status = "complete";
  done.manifest = SomeManifest(1);
  ASSERT_TRUE(db->Finish(a, done).ok());

  std::vector<StudyRow> rows;
  ASSERT_TRUE(db->List({}, rows).ok());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, "complete");
  EXPECT_EQ(rows[1].status, "running");
  EXPECT_EQ(rows[0].git, "abc123");
  EXPECT_TRUE(rows[0].git_dirty);
  EXPECT_EQ(rows[0].config_hash, TextHash("[monte_carlo]\nseed = 1"));
  ASSERT_TRUE(db->List({"tune", "", "", 0, {}}, rows).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].id, b);
  ASSERT_TRUE(
      db->List({"", "", "", 0, {{"monte_carlo.seed", "5"}}}, rows).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].id, b);
  ASSERT_TRUE(db->List({"", "", "", 1, {}}, rows).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].id, b);

  StudyRow row;
  const Status missing = db->Get(99, row);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.reason().find(Path("a.sqlite") + ": no study 99"),
            std::string::npos)
      << missing.reason();
}

TEST_F(StudyDatabaseTest, ResumeReusesTheStudyAndFinishReplacesItsTables) {
  std::unique_ptr<StudyDatabase> db;
  ASSERT_TRUE(StudyDatabase::Open(Path("a.sqlite"), true, db).ok());
  long long id = 0;
  ASSERT_TRUE(db->Begin("mc", "a", "/r/a", SomeManifest(1), id).ok());
  StudyDatabase::Contents first;
  first.status = "interrupted";
  first.tables.push_back({"", SampleTable(TimingSchema())});
  first.files.emplace_back("report.md", "old");
  ASSERT_TRUE(db->Finish(id, first).ok());

  long long again = 0;
  StudyRow before;
  ASSERT_TRUE(db->Resume("mc", "/r/a", SomeManifest(1), again, before).ok());
  EXPECT_EQ(again, id);
  EXPECT_EQ(before.status, "interrupted");
  StudyDatabase::Contents second;
  second.status = "complete";
  second.files.emplace_back("report.md", "new");
  ASSERT_TRUE(db->Finish(id, second).ok());
  std::vector<StoredTable> tables;
  ASSERT_TRUE(db->Tables(id, tables).ok());
  EXPECT_TRUE(tables.empty());
  std::vector<std::pair<std::string, std::string>> files;
  ASSERT_TRUE(db->Files(id, files).ok());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].second, "new");

  long long fresh = 0;
  ASSERT_TRUE(
      db->Resume("mc", "/r/other", SomeManifest(1), fresh, before).ok());
  EXPECT_NE(fresh, id);
  EXPECT_EQ(before.id, 0);
  ASSERT_TRUE(db->Delete(fresh).ok());
  std::vector<StudyRow> rows;
  ASSERT_TRUE(db->List({}, rows).ok());
  EXPECT_EQ(rows.size(), 1u);
}

TEST_F(StudyDatabaseTest, EvaluationsKeepTheirPerRunLosses) {
  std::unique_ptr<StudyDatabase> db;
  ASSERT_TRUE(StudyDatabase::Open(Path("a.sqlite"), true, db).ok());
  long long id = 0;
  ASSERT_TRUE(db->Begin("tune", "t", "/r/t", SomeManifest(1), id).ok());
  StudyDatabase::Contents contents;
  contents.status = "complete";
  EvaluationRecord r;
  r.phase = "search";
  r.index = 3;
  r.physical = {0.5, 2.0};
  r.objective = 0.25;
  r.cpu_us_per_track_step = 1.5;
  r.details["run_losses"] = {0.0, 0.5, 0.25};
  contents.evaluations.push_back({"", {r, r}});
  ASSERT_TRUE(db->Finish(id, contents).ok());
  std::vector<EvaluationRecord> back;
  ASSERT_TRUE(db->Evaluations(id, "", back).ok());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].ToJson(), r.ToJson());
}

TEST_F(StudyDatabaseTest, WritersAtOnceLoseNothing) {
  const std::string path = Path("shared.sqlite");
  constexpr int kWriters = 4, kStudies = 6;
  std::vector<std::thread> writers;
  std::vector<std::string> errors(kWriters);
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      std::unique_ptr<StudyDatabase> db;
      if (Status s = StudyDatabase::Open(path, true, db); !s.ok()) {
        errors[w] = s.reason();
        return;
      }
      for (int i = 0; i < kStudies; ++i) {
        long long id = 0;
        StudyDatabase::Contents c;
        c.status = "complete";
        c.tables.push_back({"", SampleTable(RunsSchema({1, false}))});
        Status s =
            db->Begin("mc", "w", "/w" + std::to_string(w), SomeManifest(w), id);
        if (s.ok()) s = db->Finish(id, c);
        if (!s.ok()) errors[w] = s.reason();
      }
    });
  }
  for (std::thread& t : writers) t.join();
  for (const std::string& e : errors) EXPECT_EQ(e, "");
  std::unique_ptr<StudyDatabase> db;
  ASSERT_TRUE(StudyDatabase::Open(path, false, db).ok());
  std::vector<StudyRow> rows;
  ASSERT_TRUE(db->List({"", "complete", "", 0, {}}, rows).ok());
  EXPECT_EQ(rows.size(), static_cast<std::size_t>(kWriters * kStudies));
  for (const StudyRow& row : rows) {
    std::optional<Table> runs;
    ASSERT_TRUE(db->ReadTable(row.id, "runs", "", runs).ok());
    ASSERT_TRUE(runs);
    EXPECT_EQ(runs->rows(), 3u);
  }
}

TEST_F(StudyDatabaseTest, AStudyWhoseProcessDiedIsMarkedInterrupted) {
  const std::string path = Path("a.sqlite");
  {
    std::unique_ptr<StudyDatabase> db;
    ASSERT_TRUE(StudyDatabase::Open(path, true, db).ok());
  }
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::unique_ptr<StudyDatabase> db;
    long long id = 0;
    const bool ok = StudyDatabase::Open(path, true, db).ok() &&
                    db->Begin("mc", "k", "/r/k", SomeManifest(1), id).ok();
    _exit(ok ? 0 : 1);  // gone without finishing its study
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::unique_ptr<StudyDatabase> reader;
  ASSERT_TRUE(StudyDatabase::Open(path, false, reader).ok());
  std::vector<StudyRow> rows;
  ASSERT_TRUE(reader->List({}, rows).ok());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, "running");  // a reader changes nothing
  std::unique_ptr<StudyDatabase> writer;
  ASSERT_TRUE(StudyDatabase::Open(path, true, writer).ok());
  ASSERT_TRUE(writer->List({}, rows).ok());
  EXPECT_EQ(rows[0].status, "interrupted");
  EXPECT_NE(rows[0].note.find("process ended"), std::string::npos);
}

TEST_F(StudyDatabaseTest, BadFilesAreClearErrorsThatChangeNothing) {
  std::unique_ptr<StudyDatabase> db;
  {
    std::ofstream(Path("text.sqlite")) << "not a database at all\n";
    const Status s = StudyDatabase::Open(Path("text.sqlite"), true, db);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.reason().find(Path("text.sqlite")), std::string::npos);
    EXPECT_EQ(Bytes(Path("text.sqlite")), "not a database at all\n");
  }
  {
    const Status s = StudyDatabase::Open(Path("none.sqlite"), false, db);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.reason().find("no study database there"), std::string::npos);
    EXPECT_FALSE(fs::exists(Path("none.sqlite")));
  }
  {
    fs::create_directories(Path("folder.sqlite"));
    const Status s = StudyDatabase::Open(Path("folder.sqlite"), true, db);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.reason().find("is a directory"), std::string::npos);
  }
  {
    // Another SQLite file, not a study database.
    std::unique_ptr<db::Connection> c;
    ASSERT_TRUE(db::Connection::Open(Path("other.sqlite"),
                                     db::Connection::Mode::kCreate, 100, c)
                    .ok());
    ASSERT_TRUE(c->Exec("CREATE TABLE x (y)").ok());
    c.reset();
    const Status s = StudyDatabase::Open(Path("other.sqlite"), false, db);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.reason().find("not an avoidlab study database"),
              std::string::npos);
  }
  {
    ASSERT_TRUE(StudyDatabase::Open(Path("newer.sqlite"), true, db).ok());
    db.reset();
    std::unique_ptr<db::Connection> c;
    ASSERT_TRUE(db::Connection::Open(Path("newer.sqlite"),
                                     db::Connection::Mode::kReadWrite, 100, c)
                    .ok());
    ASSERT_TRUE(
        c->Exec("UPDATE meta SET value = '2' WHERE key = 'schema'").ok());
    c.reset();
    for (bool write : {false, true}) {
      const Status s = StudyDatabase::Open(Path("newer.sqlite"), write, db);
      ASSERT_FALSE(s.ok());
      EXPECT_NE(
          s.reason().find(Path("newer.sqlite") + ": schema version 2 is newer"),
          std::string::npos)
          << s.reason();
    }
  }
}

TEST_F(StudyDatabaseTest, ALockHeldPastTheTimeoutIsAnErrorNamingTheFile) {
  const std::string path = Path("a.sqlite");
  std::unique_ptr<StudyDatabase> db;
  ASSERT_TRUE(StudyDatabase::Open(path, true, db, /*busy_ms=*/300).ok());
  std::unique_ptr<db::Connection> holder;
  ASSERT_TRUE(
      db::Connection::Open(path, db::Connection::Mode::kReadWrite, 100, holder)
          .ok());
  ASSERT_TRUE(holder->Begin().ok());  // the write lock, kept
  long long id = 0;
  const Status s = db->Begin("mc", "a", "/r/a", SomeManifest(1), id);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find(path), std::string::npos);
  EXPECT_NE(s.reason().find("locked"), std::string::npos) << s.reason();
  holder->Rollback();
  std::vector<StudyRow> rows;
  ASSERT_TRUE(db->List({}, rows).ok());
  EXPECT_TRUE(rows.empty());
}

TEST_F(StudyDatabaseTest, TheDefaultDatabaseSitsBesideTheResults) {
  EXPECT_EQ(DefaultStudyDatabase("results/mc"), "results/avoidlab.sqlite");
  EXPECT_EQ(DefaultStudyDatabase("results/mc/"), "results/avoidlab.sqlite");
  EXPECT_EQ(DefaultStudyDatabase("mc"), "avoidlab.sqlite");
  EXPECT_EQ(StudyDirectoryName("/a/b/../c/"), "/a/c");
}

}  // namespace
}  // namespace avoidlab
