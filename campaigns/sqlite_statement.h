#pragma once
// Thin RAII over SQLite's C API for the results database (campaigns/results_db.cpp): a
// connection and its prepared statements, every failure a std::runtime_error with SQLite's
// message and the file's path. Not thread-safe (ResultsDb serialises its callers).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

struct sqlite3;
struct sqlite3_stmt;

namespace railcosim::campaigns::sqlite {

class Connection;

class Statement {
 public:
  Statement() = default;
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Binding: 1-based parameter index, as SQLite counts.
  Statement& bind_null(int index);
  Statement& bind_int(int index, std::int64_t value);
  // Integers up to INT64_MAX as SQLite integers, larger ones as their decimal text, so that a
  // seed reads the same in SQL as in the program (column_u64 reads both back).
  Statement& bind_u64(int index, std::uint64_t value);
  // NaN and ±inf as NULL (summary.json writes them as null too); column_real reads NULL as NaN.
  Statement& bind_real(int index, double value);
  Statement& bind_text(int index, std::string_view value);
  Statement& bind_optional_text(int index, const std::optional<std::string>& value);

  // One step: true while it yields a row, false when done. Throws on error.
  bool step();
  // Runs a statement that yields no rows (reset first and after).
  void run();
  // Ready for new bindings; a query left mid-way releases its read snapshot.
  void reset();

  // Reading the current row: 0-based column index.
  bool column_is_null(int column) const;
  int column_type(int column) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, ...
  std::int64_t column_int(int column) const;
  std::uint64_t column_u64(int column) const;
  double column_real(int column) const;
  std::string column_text(int column) const;

 private:
  friend class Connection;
  Statement(sqlite3_stmt* stmt, std::string path) : stmt_(stmt), path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& what) const;
  void check_bind(int rc) const;
  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;  // for messages (a copy: the statement does not point into its Connection)
};

class Connection {
 public:
  // flags: SQLITE_OPEN_* as for sqlite3_open_v2. `uri` (with SQLITE_OPEN_URI), if given, is what
  // is opened: a file: URI of `path` with parameters; messages name `path`.
  Connection(const std::string& path, int flags, const std::string& uri = {});
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  // Kept prepared (SQLITE_PREPARE_PERSISTENT): the statements a ResultsDb caches.
  Statement prepare(std::string_view sql) const;
  // One or more statements without results.
  void exec(const std::string& sql) const;
  // The first column of the first row as text (PRAGMA answers), nullopt when no row.
  std::optional<std::string> query_text(const std::string& sql) const;
  bool in_transaction() const;

  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  // "<path>: <what>: <SQLite's message>"
  [[noreturn]] void fail(const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// "name" with any " doubled: an SQL identifier for any text (a key path like attacks[0].end).
std::string quote_identifier(std::string_view name);

}  // namespace railcosim::campaigns::sqlite
