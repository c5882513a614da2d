#include "avoidlab/database/study_database.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "avoidlab/study/manifest.h"

namespace avoidlab {
namespace {

using db::Value;

std::string_view SqlType(CellType type) {
  switch (type) {
    case CellType::kText:
      return "TEXT";
    case CellType::kInteger:
      return "INTEGER";
    case CellType::kReal:
      return "REAL";
  }
  return "";
}

// The clock ticks since boot at which process `pid` started (field 22 of
// /proc/PID/stat), or -1: with the pid it tells a process from a later
// one that reused its number.
long long ProcessStart(long long pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string text;
  if (!std::getline(in, text)) return -1;
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  for (int i = 3; i <= 22 && fields >> field; ++i) {
    if (i == 22) return std::stoll(field);
  }
  return -1;
}

nlohmann::json SchemaJson(const TableSchema& s) {
  nlohmann::json columns = nlohmann::json::array();
  for (const TableColumn& c : s.columns) {
    columns.push_back({{"name", c.name},
                       {"type", static_cast<int>(c.type)},
                       {"unit", c.unit},
                       {"meaning", c.meaning},
                       {"non_finite_is_empty", c.non_finite_is_empty},
                       {"empty_when", c.empty_when},
                       {"statistic", static_cast<int>(c.statistic)},
                       {"format", static_cast<int>(c.format)},
                       {"quoted", c.quoted}});
  }
  return {{"name", s.name},
          {"file", s.file},
          {"meaning", s.meaning},
          {"columns", columns}};
}

TableSchema SchemaOf(const nlohmann::json& j) {
  TableSchema s{
      j.value("name", ""), j.value("file", ""), j.value("meaning", ""), {}};
  for (const nlohmann::json& c : j.at("columns")) {
    TableColumn column;
    column.name = c.at("name");
    column.type = static_cast<CellType>(c.at("type").get<int>());
    column.unit = c.value("unit", "");
    column.meaning = c.value("meaning", "");
    column.non_finite_is_empty = c.value("non_finite_is_empty", true);
    column.empty_when = c.value("empty_when", "");
    column.statistic = static_cast<Statistic>(c.value("statistic", 0));
    column.format = static_cast<CellFormat>(c.value("format", 0));
    column.quoted = c.value("quoted", false);
    s.columns.push_back(std::move(column));
  }
  return s;
}

// A real that is not finite but was written (nan, inf): SQLite would turn
// a NaN into NULL, which is an empty cell, so it is kept as its text.
Value RealValue(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return std::string(std::signbit(v) ? "-nan" : "nan");
  return std::string(v > 0 ? "inf" : "-inf");
}

double RealOf(const Value& v) {
  if (const auto* x = std::get_if<double>(&v)) return *x;
  if (const auto* n = std::get_if<long long>(&v))
    return static_cast<double>(*n);
  const std::string& t = std::get<std::string>(v);
  if (t == "inf") return std::numeric_limits<double>::infinity();
  if (t == "-inf") return -std::numeric_limits<double>::infinity();
  if (t == "-nan") return -std::numeric_limits<double>::quiet_NaN();
  return std::numeric_limits<double>::quiet_NaN();
}

std::string SqlTableOf(const std::string& name) { return "t_" + name; }

std::string Lower(std::string text) {
  for (char& c : text) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return text;
}

}  // namespace

std::vector<std::string> SqlColumnNames(const TableSchema& schema) {
  std::vector<std::string> names;
  std::map<std::string, int> seen;  // lower-case name -> spellings so far
  for (const TableColumn& column : schema.columns) {
    const int n = ++seen[Lower(column.name)];
    names.push_back(n == 1 ? column.name
                           : fmt::format("{}__{}", column.name, n));
  }
  return names;
}

namespace {

// Runs `sql` with `values` on a fresh statement.
Status Run(db::Connection& c, std::string_view sql,
           const std::vector<Value>& values) {
  std::optional<db::Statement> s;
  if (Status st = c.Prepare(sql, s); !st.ok()) return st;
  return s->Run(values);
}

}  // namespace

std::string StudyDirectoryName(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::path absolute =
      std::filesystem::absolute(dir, ec).lexically_normal();
  if (absolute.filename().empty()) absolute = absolute.parent_path();
  return absolute.string();
}

std::string DefaultStudyDatabase(const std::string& out_dir) {
  std::filesystem::path dir(out_dir);
  if (dir.filename().empty()) dir = dir.parent_path();
  const std::filesystem::path parent = dir.parent_path();
  return (parent.empty() ? std::filesystem::path("avoidlab.sqlite")
                         : parent / "avoidlab.sqlite")
      .string();
}

std::string TextHash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

Status StudyDatabase::Open(const std::string& path, bool write,
                           std::unique_ptr<StudyDatabase>& database,
                           int busy_ms) {
  std::error_code ec;
  if (!write && !std::filesystem::exists(path, ec)) {
    return Status::Error(fmt::format(
        "{}: no study database there (commands record their studies in "
        "avoidlab.sqlite beside their --out; --db names another)",
        path));
  }
  if (std::filesystem::is_directory(path, ec)) {
    return Status::Error(fmt::format("{}: is a directory", path));
  }
  std::unique_ptr<db::Connection> c;
  if (Status s = db::Connection::Open(path,
                                      write ? db::Connection::Mode::kCreate
                                            : db::Connection::Mode::kReadOnly,
                                      busy_ms, c);
      !s.ok()) {
    return s;
  }
  std::unique_ptr<StudyDatabase> opened(new StudyDatabase(std::move(c)));
  if (write) {
    if (Status s = opened->connection_->UseWriteAheadLog(); !s.ok()) {
      return s;
    }
    if (Status s = opened->CreateSchema(); !s.ok()) return s;
  }
  if (Status s = opened->CheckSchema(); !s.ok()) return s;
  if (write) {
    if (Status s = opened->MarkDeadStudies(); !s.ok()) return s;
  }
  database = std::move(opened);
  return Status::Ok();
}

Status StudyDatabase::CreateSchema() {
  db::Connection& c = *connection_;
  if (Status s = c.Begin(); !s.ok()) return s;
  const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT OR IGNORE INTO meta VALUES ('tool', 'avoidlab');
INSERT OR IGNORE INTO meta VALUES ('schema', '1');
CREATE TABLE IF NOT EXISTS studies (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  command TEXT NOT NULL, label TEXT NOT NULL, directory TEXT NOT NULL,
  status TEXT NOT NULL, started_utc TEXT NOT NULL, finished_utc TEXT,
  wall_seconds REAL, config_hash TEXT NOT NULL, config_json TEXT NOT NULL,
  config_toml TEXT NOT NULL, git TEXT NOT NULL, git_dirty INTEGER NOT NULL,
  version TEXT NOT NULL, build_type TEXT NOT NULL, estimators TEXT NOT NULL,
  host TEXT NOT NULL, pid INTEGER NOT NULL, process_start INTEGER NOT NULL,
  threads INTEGER, ranks INTEGER, seed INTEGER, runs INTEGER,
  invocation TEXT NOT NULL, manifest TEXT NOT NULL, summary TEXT, note TEXT);
CREATE TABLE IF NOT EXISTS study_tables (
  study_id INTEGER NOT NULL REFERENCES studies(id), name TEXT NOT NULL,
  part TEXT NOT NULL, rows INTEGER NOT NULL, schema TEXT NOT NULL,
  PRIMARY KEY (study_id, name, part));
CREATE TABLE IF NOT EXISTS evaluations (
  study_id INTEGER NOT NULL REFERENCES studies(id), part TEXT NOT NULL,
  seq INTEGER NOT NULL, record TEXT NOT NULL, phase TEXT, label TEXT,
  idx INTEGER, objective REAL, wall_seconds REAL, cpu_us_per_track_step REAL,
  PRIMARY KEY (study_id, part, seq));
CREATE TABLE IF NOT EXISTS evaluation_losses (
  study_id INTEGER NOT NULL REFERENCES studies(id), part TEXT NOT NULL,
  seq INTEGER NOT NULL, run INTEGER NOT NULL, loss REAL,
  PRIMARY KEY (study_id, part, seq, run));
CREATE TABLE IF NOT EXISTS study_files (
  study_id INTEGER NOT NULL REFERENCES studies(id), name TEXT NOT NULL,
  content TEXT NOT NULL, PRIMARY KEY (study_id, name));
)sql";
  if (Status s = c.Exec(kSchema); !s.ok()) {
    c.Rollback();
    return s;
  }
  return c.Commit();
}

Status StudyDatabase::CheckSchema() {
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          "SELECT value FROM meta WHERE key = 'schema'", s);
      !st.ok()) {
    return Status::Error(fmt::format(
        "{}: not an avoidlab study database (it has no meta table)", path()));
  }
  bool row = false;
  if (Status st = s->Step(row); !st.ok()) return st;
  if (!row) {
    return Status::Error(
        fmt::format("{}: not an avoidlab study database", path()));
  }
  const int version = std::stoi(s->Text(0));
  if (version > kStudyDatabaseSchema) {
    return Status::Error(fmt::format(
        "{}: schema version {} is newer than this build's {}; open it with "
        "the avoidlab that wrote it",
        path(), version, kStudyDatabaseSchema));
  }
  return Status::Ok();
}

Status StudyDatabase::MarkDeadStudies() {
  const std::string host = BuildAndHostInfo().value("host", "");
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          "SELECT id, pid, process_start FROM studies WHERE status = "
          "'running' AND host = ?",
          s);
      !st.ok()) {
    return st;
  }
  if (Status st = s->Bind({host}); !st.ok()) return st;
  std::vector<long long> dead;
  for (bool row = false; s->Step(row).ok() && row;) {
    const long long pid = s->Integer(1);
    const bool alive =
        (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) &&
        ProcessStart(pid) == s->Integer(2);
    if (!alive) dead.push_back(s->Integer(0));
  }
  for (long long id : dead) {
    if (Status st = SetStatus(
            id, "interrupted",
            "its process ended before the study finished (killed or crashed)");
        !st.ok()) {
      return st;
    }
  }
  return Status::Ok();
}

Status StudyDatabase::Begin(const std::string& command,
                            const std::string& label,
                            const std::string& directory,
                            const nlohmann::json& given, long long& id) {
  const nlohmann::json manifest =
      given.is_object() ? given : nlohmann::json::object();
  const nlohmann::json build =
      manifest.value("build", nlohmann::json::object());
  std::string git = build.value("git", "unknown");
  const bool dirty = git.ends_with("-dirty");
  if (dirty) git.resize(git.size() - 6);
  const std::string toml = manifest.value("config_toml", "");
  const long long pid = getpid();
  db::Connection& c = *connection_;
  if (Status s = c.Begin(); !s.ok()) return s;
  Status s = Run(
      c,
      "INSERT INTO studies (command, label, directory, status, started_utc, "
      "config_hash, config_json, config_toml, git, git_dirty, version, "
      "build_type, estimators, host, pid, process_start, threads, ranks, "
      "seed, runs, invocation, manifest) VALUES (?, ?, ?, 'running', ?, ?, ?, "
      "?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
      {command,
       label,
       directory,
       manifest.value("started_utc",
                      UtcTimestamp(std::chrono::system_clock::now())),
       TextHash(toml),
       manifest.value("config", nlohmann::json()).dump(),
       toml,
       git,
       static_cast<long long>(dirty),
       build.value("version", ""),
       build.value("build_type", ""),
       build.value("estimators", nlohmann::json::array()).dump(),
       build.value("host", BuildAndHostInfo().value("host", "")),
       pid,
       ProcessStart(pid),
       manifest.value("threads", 0LL),
       manifest.value("ranks", 1LL),
       manifest.value("seed", 0LL),
       manifest.value("runs", 0LL),
       manifest.value("invocation", nlohmann::json::array()).dump(),
       manifest.dump()});
  if (!s.ok()) {
    c.Rollback();
    return s;
  }
  id = c.LastInsertId();
  return c.Commit();
}

Status StudyDatabase::Resume(const std::string& command,
                             const std::string& directory,
                             const nlohmann::json& manifest, long long& id,
                             StudyRow& before) {
  before = StudyRow{};
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          "SELECT id FROM studies WHERE command = ? AND directory = ? ORDER "
          "BY id DESC LIMIT 1",
          s);
      !st.ok()) {
    return st;
  }
  if (Status st = s->Bind({command, directory}); !st.ok()) return st;
  bool found = false;
  if (Status st = s->Step(found); !st.ok()) return st;
  if (!found) return Begin(command, directory, directory, manifest, id);
  id = s->Integer(0);
  if (Status st = Get(id, before); !st.ok()) return st;
  const long long pid = getpid();
  return Run(*connection_,
             "UPDATE studies SET status = 'running', note = NULL, pid = ?, "
             "process_start = ?, manifest = ? WHERE id = ?",
             {pid, ProcessStart(pid), manifest.dump(), id});
}

Status StudyDatabase::SetStatus(long long id, const std::string& status,
                                const std::string& note) {
  return Run(*connection_,
             "UPDATE studies SET status = ?, note = ? WHERE id = ?",
             {status, note, id});
}

Status StudyDatabase::EnsureTable(const std::string& sql_table,
                                  const TableSchema& schema) {
  db::Connection& c = *connection_;
  if (Status s = c.Exec(fmt::format(
          "CREATE TABLE IF NOT EXISTS {} (study_id INTEGER NOT NULL, part "
          "TEXT NOT NULL, row INTEGER NOT NULL, PRIMARY KEY (study_id, part, "
          "row))",
          db::Quoted(sql_table)));
      !s.ok()) {
    return s;
  }
  std::optional<db::Statement> info;
  if (Status s = c.Prepare(
          fmt::format("PRAGMA table_info({})", db::Quoted(sql_table)), info);
      !s.ok()) {
    return s;
  }
  std::set<std::string> have;  // lower case: SQLite ignores case in names
  for (bool row = false; info->Step(row).ok() && row;) {
    have.insert(Lower(info->Text(1)));
  }
  // A study with other columns (more obstacles, metrics) adds its own.
  const std::vector<std::string> names = SqlColumnNames(schema);
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (have.contains(Lower(names[k]))) continue;
    if (Status s = c.Exec(fmt::format(
            "ALTER TABLE {} ADD COLUMN {} {}", db::Quoted(sql_table),
            db::Quoted(names[k]), SqlType(schema.columns[k].type)));
        !s.ok()) {
      return s;
    }
  }
  return Status::Ok();
}

Status StudyDatabase::PutTable(long long id, const std::string& part,
                               const Table& table) {
  const TableSchema& schema = table.schema();
  const std::string sql_table = SqlTableOf(schema.name);
  if (Status s = EnsureTable(sql_table, schema); !s.ok()) return s;
  db::Connection& c = *connection_;
  if (Status s =
          Run(c,
              "INSERT OR REPLACE INTO study_tables VALUES (?, ?, ?, ?, "
              "?)",
              {id, schema.name, part, static_cast<long long>(table.rows()),
               SchemaJson(schema).dump()});
      !s.ok()) {
    return s;
  }
  std::string names = "study_id, part, row", marks = "?, ?, ?";
  for (const std::string& name : SqlColumnNames(schema)) {
    names += ", " + db::Quoted(name);
    marks += ", ?";
  }
  std::optional<db::Statement> insert;
  if (Status s = c.Prepare(fmt::format("INSERT INTO {} ({}) VALUES ({})",
                                       db::Quoted(sql_table), names, marks),
                           insert);
      !s.ok()) {
    return s;
  }
  std::vector<Value> values;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    values = {id, part, static_cast<long long>(r)};
    for (std::size_t k = 0; k < schema.columns.size(); ++k) {
      const CellType type = schema.columns[k].type;
      if (type == CellType::kText) {
        values.emplace_back(table.TextOf(r, k));
      } else if (table.IsEmpty(r, k)) {
        values.emplace_back(std::monostate{});
      } else if (type == CellType::kInteger) {
        values.emplace_back(std::llround(table.Number(r, k)));
      } else {
        values.push_back(RealValue(table.Number(r, k)));
      }
    }
    if (Status s = insert->Run(values); !s.ok()) return s;
  }
  return Status::Ok();
}

Status StudyDatabase::DeleteTables(long long id) {
  std::vector<StoredTable> stored;
  if (Status s = Tables(id, stored); !s.ok()) return s;
  std::set<std::string> names;
  for (const StoredTable& t : stored) names.insert(t.name);
  for (const std::string& name : names) {
    if (Status s = Run(*connection_,
                       fmt::format("DELETE FROM {} WHERE study_id = ?",
                                   db::Quoted(SqlTableOf(name))),
                       {id});
        !s.ok()) {
      return s;
    }
  }
  return Run(*connection_, "DELETE FROM study_tables WHERE study_id = ?", {id});
}

Status StudyDatabase::Delete(long long id) {
  db::Connection& c = *connection_;
  if (Status s = c.Begin(); !s.ok()) return s;
  Status s = DeleteTables(id);
  for (const char* table :
       {"evaluations", "evaluation_losses", "study_files", "studies"}) {
    if (!s.ok()) break;
    s = Run(
        c,
        fmt::format("DELETE FROM {} WHERE {} = ?", table,
                    std::string_view(table) == "studies" ? "id" : "study_id"),
        {id});
  }
  if (!s.ok()) {
    c.Rollback();
    return s;
  }
  return c.Commit();
}

Status StudyDatabase::Finish(long long id, const Contents& contents) {
  db::Connection& c = *connection_;
  if (Status s = c.Begin(); !s.ok()) return s;
  auto fail = [&c](Status s) {
    c.Rollback();
    return s;
  };
  // A resumed study's earlier contents are replaced.
  for (const char* table :
       {"evaluations", "evaluation_losses", "study_files"}) {
    if (Status s = Run(
            c, fmt::format("DELETE FROM {} WHERE study_id = ?", table), {id});
        !s.ok()) {
      return fail(s);
    }
  }
  if (Status s = DeleteTables(id); !s.ok()) return fail(s);
  const nlohmann::json m = contents.manifest.is_object()
                               ? contents.manifest
                               : nlohmann::json::object();
  // The runs recorded: the study's own runs table (one for `run`, the
  // finished ones of an interrupted `mc`), else the manifest's.
  long long runs = m.value("runs", 0LL);
  for (const Contents::PartTable& t : contents.tables) {
    if (t.part.empty() && t.table.schema().name == "runs") {
      runs = static_cast<long long>(t.table.rows());
    }
  }
  if (Status s =
          Run(c,
              "UPDATE studies SET status = ?, note = ?, started_utc = "
              "coalesce(?, started_utc), finished_utc = ?, wall_seconds = ?, "
              "threads = ?, runs = ?, manifest = ?, summary = ? WHERE id = ?",
              {contents.status, contents.note,
               m.contains("started_utc") && m["started_utc"].is_string()
                   ? Value(m["started_utc"].get<std::string>())
                   : Value(std::monostate{}),
               m.value("finished_utc",
                       UtcTimestamp(std::chrono::system_clock::now())),
               m.value("wall_seconds", 0.0), m.value("threads", 0LL), runs,
               m.dump(),
               contents.summary.is_null() ? Value(std::monostate{})
                                          : Value(contents.summary.dump()),
               id});
      !s.ok()) {
    return fail(s);
  }
  for (const Contents::PartTable& t : contents.tables) {
    if (Status s = PutTable(id, t.part, t.table); !s.ok()) return fail(s);
  }
  for (const Contents::PartEvaluations& e : contents.evaluations) {
    for (std::size_t seq = 0; seq < e.records.size(); ++seq) {
      const EvaluationRecord& r = e.records[seq];
      const auto n = static_cast<long long>(seq);
      if (Status s = Run(c,
                         "INSERT INTO evaluations VALUES (?, ?, ?, ?, ?, ?, ?, "
                         "?, ?, ?)",
                         {id, e.part, n, r.ToJson().dump(), r.phase, r.label,
                          r.index, RealValue(r.objective), r.wall_seconds,
                          RealValue(r.cpu_us_per_track_step)});
          !s.ok()) {
        return fail(s);
      }
      const auto losses = r.details.find("run_losses");
      if (losses == r.details.end() || !losses->is_array()) continue;
      for (std::size_t run = 0; run < losses->size(); ++run) {
        const nlohmann::json& loss = (*losses)[run];
        if (Status s = Run(c,
                           "INSERT INTO evaluation_losses VALUES (?, ?, ?, ?, "
                           "?)",
                           {id, e.part, n, static_cast<long long>(run),
                            loss.is_number() ? Value(loss.get<double>())
                                             : Value(std::monostate{})});
            !s.ok()) {
          return fail(s);
        }
      }
    }
  }
  for (const auto& [name, content] : contents.files) {
    if (Status s = Run(c, "INSERT OR REPLACE INTO study_files VALUES (?, ?, ?)",
                       {id, name, content});
        !s.ok()) {
      return fail(s);
    }
  }
  return c.Commit();
}

namespace {

StudyRow RowOf(const db::Statement& s) {
  StudyRow r;
  r.id = s.Integer(0);
  r.command = s.Text(1);
  r.label = s.Text(2);
  r.directory = s.Text(3);
  r.status = s.Text(4);
  r.started_utc = s.Text(5);
  r.finished_utc = s.Text(6);
  r.wall_seconds = s.Real(7);
  r.config_hash = s.Text(8);
  r.git = s.Text(9);
  r.git_dirty = s.Integer(10) != 0;
  r.version = s.Text(11);
  r.host = s.Text(12);
  r.pid = s.Integer(13);
  r.seed = s.Integer(14);
  r.runs = s.Integer(15);
  r.threads = s.Integer(16);
  r.manifest = nlohmann::json::parse(s.Text(17), nullptr, false);
  r.summary = s.IsNull(18) ? nlohmann::json()
                           : nlohmann::json::parse(s.Text(18), nullptr, false);
  r.note = s.Text(19);
  return r;
}

constexpr const char* kStudyColumns =
    "id, command, label, directory, status, started_utc, finished_utc, "
    "wall_seconds, config_hash, git, git_dirty, version, host, pid, seed, "
    "runs, threads, manifest, summary, note";

}  // namespace

Status StudyDatabase::List(const StudyFilter& filter,
                           std::vector<StudyRow>& rows) {
  rows.clear();
  std::string sql =
      fmt::format("SELECT {} FROM studies WHERE 1 = 1", kStudyColumns);
  std::vector<Value> values;
  if (!filter.command.empty()) {
    sql += " AND command = ?";
    values.emplace_back(filter.command);
  }
  if (!filter.status.empty()) {
    sql += " AND status = ?";
    values.emplace_back(filter.status);
  }
  if (!filter.text.empty()) {
    sql +=
        " AND (instr(label, ?) > 0 OR instr(directory, ?) > 0 OR "
        "instr(invocation, ?) > 0)";
    values.insert(values.end(), 3, filter.text);
  }
  for (const auto& [key, value] : filter.where) {
    // A number compares as a number (20 = 20.0), true and false as JSON's.
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (value == "true" || value == "false") {
      sql += " AND json_type(config_json, ?) = ?";
      values.emplace_back("$." + key);
      values.emplace_back(value);
    } else if (!value.empty() && end == value.c_str() + value.size()) {
      sql += " AND json_extract(config_json, ?) = ?";
      values.emplace_back("$." + key);
      values.emplace_back(number);
    } else {
      sql += " AND json_extract(config_json, ?) = ?";
      values.emplace_back("$." + key);
      values.emplace_back(value);
    }
  }
  sql += " ORDER BY id";
  if (filter.limit > 0) {
    sql = fmt::format("SELECT * FROM ({} DESC LIMIT {}) ORDER BY id", sql,
                      filter.limit);
  }
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(sql, s); !st.ok()) return st;
  if (Status st = s->Bind(values); !st.ok()) return st;
  for (bool row = false;;) {
    if (Status st = s->Step(row); !st.ok()) return st;
    if (!row) break;
    rows.push_back(RowOf(*s));
  }
  return Status::Ok();
}

Status StudyDatabase::Get(long long id, StudyRow& row) {
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          fmt::format("SELECT {} FROM studies WHERE id = ?", kStudyColumns), s);
      !st.ok()) {
    return st;
  }
  if (Status st = s->Bind({id}); !st.ok()) return st;
  bool found = false;
  if (Status st = s->Step(found); !st.ok()) return st;
  if (!found) {
    return Status::Error(fmt::format(
        "{}: no study {} (`avoidlab studies` lists them)", path(), id));
  }
  row = RowOf(*s);
  return Status::Ok();
}

Status StudyDatabase::Tables(long long id, std::vector<StoredTable>& tables) {
  tables.clear();
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          "SELECT name, part, rows FROM study_tables WHERE study_id = ? "
          "ORDER BY rowid",
          s);
      !st.ok()) {
    return st;
  }
  if (Status st = s->Bind({id}); !st.ok()) return st;
  for (bool row = false; s->Step(row).ok() && row;) {
    tables.push_back({s->Text(0), s->Text(1), s->Integer(2)});
  }
  return Status::Ok();
}

Status StudyDatabase::ReadTable(long long id, const std::string& name,
                                const std::string& part,
                                std::optional<Table>& table) {
  table.reset();
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          "SELECT schema FROM study_tables WHERE study_id = ? AND name = ? "
          "AND part = ?",
          s);
      !st.ok()) {
    return st;
  }
  if (Status st = s->Bind({id, name, part}); !st.ok()) return st;
  bool found = false;
  if (Status st = s->Step(found); !st.ok()) return st;
  if (!found) return Status::Ok();
  const TableSchema schema = SchemaOf(nlohmann::json::parse(s->Text(0)));
  std::string names;
  for (const std::string& name : SqlColumnNames(schema)) {
    names += (names.empty() ? "" : ", ") + db::Quoted(name);
  }
  std::optional<db::Statement> rows;
  if (Status st = connection_->Prepare(
          fmt::format("SELECT {} FROM {} WHERE study_id = ? AND part = ? "
                      "ORDER BY row",
                      names, db::Quoted(SqlTableOf(name))),
          rows);
      !st.ok()) {
    return st;
  }
  if (Status st = rows->Bind({id, part}); !st.ok()) return st;
  Table read(schema);
  for (bool row = false;;) {
    if (Status st = rows->Step(row); !st.ok()) return st;
    if (!row) break;
    for (int k = 0; k < static_cast<int>(schema.columns.size()); ++k) {
      const CellType type = schema.columns[static_cast<std::size_t>(k)].type;
      if (type == CellType::kText) {
        read.Text(rows->Text(k));
      } else if (rows->IsNull(k)) {
        read.Empty();
      } else if (type == CellType::kInteger) {
        read.Integer(rows->Integer(k));
      } else {
        read.Real(RealOf(rows->Column(k)));
      }
    }
  }
  table = std::move(read);
  return Status::Ok();
}

Status StudyDatabase::Files(
    long long id, std::vector<std::pair<std::string, std::string>>& files) {
  files.clear();
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          "SELECT name, content FROM study_files WHERE study_id = ? ORDER BY "
          "name",
          s);
      !st.ok()) {
    return st;
  }
  if (Status st = s->Bind({id}); !st.ok()) return st;
  for (bool row = false; s->Step(row).ok() && row;) {
    files.emplace_back(s->Text(0), s->Text(1));
  }
  return Status::Ok();
}

Status StudyDatabase::Load(long long id, StudyRow& row, Contents& contents) {
  contents = Contents{};
  if (Status s = Get(id, row); !s.ok()) return s;
  contents.manifest = row.manifest;
  contents.summary = row.summary;
  contents.status = row.status;
  contents.note = row.note;
  std::vector<StoredTable> tables;
  if (Status s = Tables(id, tables); !s.ok()) return s;
  for (const StoredTable& t : tables) {
    std::optional<Table> table;
    if (Status s = ReadTable(id, t.name, t.part, table); !s.ok()) return s;
    if (table) contents.tables.push_back({t.part, std::move(*table)});
  }
  std::optional<db::Statement> parts;
  if (Status s = connection_->Prepare(
          "SELECT DISTINCT part FROM evaluations WHERE study_id = ? ORDER BY "
          "part",
          parts);
      !s.ok()) {
    return s;
  }
  if (Status s = parts->Bind({id}); !s.ok()) return s;
  std::vector<std::string> names;
  for (bool more = false; parts->Step(more).ok() && more;) {
    names.push_back(parts->Text(0));
  }
  for (const std::string& part : names) {
    Contents::PartEvaluations e{part, {}};
    if (Status s = Evaluations(id, part, e.records); !s.ok()) return s;
    contents.evaluations.push_back(std::move(e));
  }
  return Files(id, contents.files);
}

Status StudyDatabase::Evaluations(long long id, const std::string& part,
                                  std::vector<EvaluationRecord>& records) {
  records.clear();
  std::optional<db::Statement> s;
  if (Status st = connection_->Prepare(
          "SELECT record FROM evaluations WHERE study_id = ? AND part = ? "
          "ORDER BY seq",
          s);
      !st.ok()) {
    return st;
  }
  if (Status st = s->Bind({id, part}); !st.ok()) return st;
  for (bool row = false; s->Step(row).ok() && row;) {
    EvaluationRecord r;
    if (Status st =
            EvaluationRecord::FromJson(nlohmann::json::parse(s->Text(0)), r);
        !st.ok()) {
      return st;
    }
    records.push_back(std::move(r));
  }
  return Status::Ok();
}

}  // namespace avoidlab
