#pragma once

// A thin wrapper over SQLite (Debian's libsqlite3): a connection, prepared
// statements with bound values, transactions; every failure a Status that
// names the file and SQLite's message. Nothing else of avoidlab sees
// sqlite3.h.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "avoidlab/common/status.h"

struct sqlite3;
struct sqlite3_stmt;

namespace avoidlab::db {

// A value of a cell: NULL, an integer, a real or a text.
using Value = std::variant<std::monostate, long long, double, std::string>;

class Statement {
 public:
  Statement(Statement&&) noexcept;
  Statement& operator=(Statement&&) noexcept;
  ~Statement();

  // Binds the parameters in order (1-based in SQL: ?1, ?2, ... or ?).
  Status Bind(const std::vector<Value>& values);
  // Steps once: true with a row to read, false when done.
  Status Step(bool& row);
  // Runs to the end (an INSERT or UPDATE), then resets for new values.
  Status Run(const std::vector<Value>& values);
  Status Reset();

  int columns() const;
  std::string ColumnName(int i) const;
  Value Column(int i) const;
  long long Integer(int i) const;
  double Real(int i) const;
  std::string Text(int i) const;
  bool IsNull(int i) const;

 private:
  friend class Connection;
  Statement(sqlite3_stmt* statement, std::string file);
  sqlite3_stmt* statement_ = nullptr;
  std::string file_;
};

class Connection {
 public:
  enum class Mode { kReadOnly, kReadWrite, kCreate };
  // Opens `path` (":memory:" for a database in memory). A file that is not
  // SQLite, cannot be opened in the mode, or stays locked longer than
  // `busy_timeout_ms` gives an error naming it.
  static Status Open(const std::string& path, Mode mode, int busy_timeout_ms,
                     std::unique_ptr<Connection>& connection);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  Status Exec(std::string_view sql);
  Status Prepare(std::string_view sql, std::optional<Statement>& statement);
  // BEGIN IMMEDIATE (takes the write lock now, waiting up to the busy
  // timeout), COMMIT, ROLLBACK.
  Status Begin();
  // journal_mode=WAL (readers go on while one writes), waiting for the
  // lock as long as the busy timeout. A read-only file keeps its mode.
  Status UseWriteAheadLog();
  Status Commit();
  void Rollback();
  long long LastInsertId() const;
  const std::string& path() const { return path_; }

 private:
  Connection(sqlite3* db, std::string path);
  Status Error(std::string_view what) const;
  sqlite3* db_ = nullptr;
  std::string path_;
  int busy_timeout_ms_ = 0;
};

// "name" quoted as an SQL identifier.
std::string Quoted(std::string_view name);

}  // namespace avoidlab::db
