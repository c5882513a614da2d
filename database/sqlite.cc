#include "avoidlab/database/sqlite.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <chrono>
#include <thread>

namespace avoidlab::db {

Statement::Statement(sqlite3_stmt* statement, std::string file)
    : statement_(statement), file_(std::move(file)) {}

Statement::Statement(Statement&& other) noexcept
    : statement_(other.statement_), file_(std::move(other.file_)) {
  other.statement_ = nullptr;
}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    if (statement_) sqlite3_finalize(statement_);
    statement_ = other.statement_;
    file_ = std::move(other.file_);
    other.statement_ = nullptr;
  }
  return *this;
}

Statement::~Statement() {
  if (statement_) sqlite3_finalize(statement_);
}

namespace {

Status StatementError(sqlite3_stmt* s, const std::string& file,
                      std::string_view what) {
  sqlite3* db = sqlite3_db_handle(s);
  return Status::Error(
      fmt::format("{}: {}: {}", file, what, db ? sqlite3_errmsg(db) : "?"));
}

}  // namespace

Status Statement::Bind(const std::vector<Value>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int at = static_cast<int>(i) + 1;
    int rc = SQLITE_OK;
    if (std::holds_alternative<std::monostate>(values[i])) {
      rc = sqlite3_bind_null(statement_, at);
    } else if (const auto* n = std::get_if<long long>(&values[i])) {
      rc = sqlite3_bind_int64(statement_, at, *n);
    } else if (const auto* x = std::get_if<double>(&values[i])) {
      rc = sqlite3_bind_double(statement_, at, *x);
    } else {
      const std::string& t = std::get<std::string>(values[i]);
      rc = sqlite3_bind_text(statement_, at, t.data(),
                             static_cast<int>(t.size()), SQLITE_TRANSIENT);
    }
    if (rc != SQLITE_OK) return StatementError(statement_, file_, "bind");
  }
  return Status::Ok();
}

Status Statement::Step(bool& row) {
  const int rc = sqlite3_step(statement_);
  row = rc == SQLITE_ROW;
  if (rc == SQLITE_ROW || rc == SQLITE_DONE) return Status::Ok();
  return StatementError(statement_, file_, "step");
}

Status Statement::Run(const std::vector<Value>& values) {
  if (Status s = Bind(values); !s.ok()) return s;
  bool row = false;
  do {
    if (Status s = Step(row); !s.ok()) {
      sqlite3_reset(statement_);
      return s;
    }
  } while (row);
  return Reset();
}

Status Statement::Reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
  return Status::Ok();
}

int Statement::columns() const { return sqlite3_column_count(statement_); }

std::string Statement::ColumnName(int i) const {
  const char* name = sqlite3_column_name(statement_, i);
  return name ? name : "";
}

Value Statement::Column(int i) const {
  switch (sqlite3_column_type(statement_, i)) {
    case SQLITE_INTEGER:
      return static_cast<long long>(sqlite3_column_int64(statement_, i));
    case SQLITE_FLOAT:
      return sqlite3_column_double(statement_, i);
    case SQLITE_NULL:
      return std::monostate{};
    default:
      return Text(i);
  }
}

long long Statement::Integer(int i) const {
  return static_cast<long long>(sqlite3_column_int64(statement_, i));
}

double Statement::Real(int i) const {
  return sqlite3_column_double(statement_, i);
}

std::string Statement::Text(int i) const {
  const unsigned char* text = sqlite3_column_text(statement_, i);
  const int n = sqlite3_column_bytes(statement_, i);
  return text ? std::string(reinterpret_cast<const char*>(text),
                            static_cast<std::size_t>(n))
              : std::string();
}

bool Statement::IsNull(int i) const {
  return sqlite3_column_type(statement_, i) == SQLITE_NULL;
}

Connection::Connection(sqlite3* db, std::string path)
    : db_(db), path_(std::move(path)) {}

Connection::~Connection() {
  if (db_) sqlite3_close_v2(db_);
}

Status Connection::Open(const std::string& path, Mode mode, int busy_timeout_ms,
                        std::unique_ptr<Connection>& connection) {
  int flags = SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case Mode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case Mode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case Mode::kCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
  }
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    if (db) sqlite3_close_v2(db);
    return Status::Error(fmt::format("{}: cannot open: {}", path, message));
  }
  std::unique_ptr<Connection> c(new Connection(db, path));
  c->busy_timeout_ms_ = busy_timeout_ms;
  sqlite3_busy_timeout(db, busy_timeout_ms);
  // Reading the schema is the first read: a file that is not a database
  // fails here ("file is not a database").
  if (Status s = c->Exec("SELECT count(*) FROM sqlite_master"); !s.ok()) {
    return s;
  }
  connection = std::move(c);
  return Status::Ok();
}

Status Connection::Error(std::string_view what) const {
  return Status::Error(
      fmt::format("{}: {}: {}", path_, what, sqlite3_errmsg(db_)));
}

Status Connection::Exec(std::string_view sql) {
  char* message = nullptr;
  const int rc =
      sqlite3_exec(db_, std::string(sql).c_str(), nullptr, nullptr, &message);
  if (rc == SQLITE_OK) return Status::Ok();
  const std::string text = message ? message : sqlite3_errstr(rc);
  sqlite3_free(message);
  return Status::Error(fmt::format(
      "{}: {}{}", path_, text,
      rc == SQLITE_BUSY ? " (locked by another writer past the timeout)" : ""));
}

Status Connection::Prepare(std::string_view sql,
                           std::optional<Statement>& statement) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &s,
                         nullptr) != SQLITE_OK) {
    return Error(fmt::format("cannot prepare \"{}\"", sql.substr(0, 80)));
  }
  statement.emplace(Statement(s, path_));
  return Status::Ok();
}

Status Connection::UseWriteAheadLog() {
  // Switching a new file to WAL takes an exclusive lock without SQLite's
  // busy handler: two processes creating the file at once would fail at
  // once, so this waits as the handler would.
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    sqlite3_stmt* s = nullptr;
    int rc =
        sqlite3_prepare_v2(db_, "PRAGMA journal_mode=WAL", -1, &s, nullptr);
    if (rc == SQLITE_OK) rc = sqlite3_step(s);
    const bool wal =
        rc == SQLITE_ROW && std::string_view(reinterpret_cast<const char*>(
                                sqlite3_column_text(s, 0))) == "wal";
    sqlite3_finalize(s);
    if (wal) return Status::Ok();
    if (rc != SQLITE_BUSY && rc != SQLITE_LOCKED && rc != SQLITE_ROW) {
      return Error("cannot use a write-ahead log");
    }
    if (std::chrono::steady_clock::now() - start >
        std::chrono::milliseconds(busy_timeout_ms_)) {
      return Status::Error(fmt::format(
          "{}: database is locked (locked by another writer past the "
          "timeout)",
          path_));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

Status Connection::Begin() { return Exec("BEGIN IMMEDIATE"); }
Status Connection::Commit() { return Exec("COMMIT"); }
void Connection::Rollback() {
  sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

long long Connection::LastInsertId() const {
  return static_cast<long long>(sqlite3_last_insert_rowid(db_));
}

std::string Quoted(std::string_view name) {
  std::string out = "\"";
  for (char c : name) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace avoidlab::db
