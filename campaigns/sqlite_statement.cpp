#include "campaigns/sqlite_statement.h"

#include <sqlite3.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "outputs/buffered_file.h"

namespace railcosim::campaigns::sqlite {
namespace {

// A write SQLite could not do (a full disk, the file size limit, an I/O error on write) is the
// machine's, as for every file railcosim writes: an outputs::WriteError "cannot write PATH:
// REASON", which the campaign turns into its "the campaign stopped ... the same command resumes
// it" message. The reason: the system's error if SQLite kept one, else errno as the failed call
// left it when it is a write error (SQLite 3.40 keeps none for a write to the -wal and says "disk
// I/O error" for EFBIG), else SQLite's message. `error` is errno on entry to the failing call's
// handler, before anything else can change it.
void throw_if_write_failure(sqlite3* db, const std::string& path, int error) {
  // A read-only connection (report, merge's inputs) writes nothing; a lock, fstat or shm error is
  // not a write either (and no resume would help).
  if (db == nullptr || sqlite3_db_readonly(db, "main") == 1) return;
  const int code = sqlite3_extended_errcode(db);
  const bool write = code == SQLITE_FULL || code == SQLITE_IOERR_WRITE || code == SQLITE_IOERR_FSYNC ||
                     code == SQLITE_IOERR_DIR_FSYNC || code == SQLITE_IOERR_TRUNCATE;
  if (!write) return;
  if (const int system = sqlite3_system_errno(db); system != 0) error = system;
  const bool write_errno = error == ENOSPC || error == EFBIG || error == EIO || error == EDQUOT || error == EROFS;
  throw outputs::WriteError("cannot write " + path + ": " + (write_errno ? std::strerror(error) : sqlite3_errmsg(db)));
}

}  // namespace

Statement::Statement(Statement&& other) noexcept
    : stmt_(std::exchange(other.stmt_, nullptr)), path_(std::move(other.path_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    stmt_ = std::exchange(other.stmt_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::fail(const std::string& what) const {
  throw_if_write_failure(sqlite3_db_handle(stmt_), path_, errno);
  throw std::runtime_error(path_ + ": \"" + sqlite3_sql(stmt_) + "\": " + what);
}

void Statement::check_bind(int rc) const {
  if (rc != SQLITE_OK) fail(sqlite3_errmsg(sqlite3_db_handle(stmt_)));
}

Statement& Statement::bind_null(int index) {
  check_bind(sqlite3_bind_null(stmt_, index));
  return *this;
}

Statement& Statement::bind_int(int index, std::int64_t value) {
  check_bind(sqlite3_bind_int64(stmt_, index, value));
  return *this;
}

Statement& Statement::bind_u64(int index, std::uint64_t value) {
  if (value <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    return bind_int(index, static_cast<std::int64_t>(value));
  return bind_text(index, std::to_string(value));
}

Statement& Statement::bind_real(int index, double value) {
  if (!std::isfinite(value)) return bind_null(index);
  check_bind(sqlite3_bind_double(stmt_, index, value));
  return *this;
}

Statement& Statement::bind_text(int index, std::string_view value) {
  // SQLITE_TRANSIENT: SQLite copies, so the caller's string may go away before step().
  check_bind(sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}

Statement& Statement::bind_optional_text(int index, const std::optional<std::string>& value) {
  return value ? bind_text(index, *value) : bind_null(index);
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(sqlite3_errmsg(sqlite3_db_handle(stmt_)));
}

void Statement::run() {
  reset();
  struct ResetAfter {
    Statement* s;
    ~ResetAfter() { s->reset(); }
  } reset_after{this};
  while (step()) {
  }
}

void Statement::reset() {
  // sqlite3_reset repeats the last step's error, which step() has reported already.
  sqlite3_reset(stmt_);
}

bool Statement::column_is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

int Statement::column_type(int column) const { return sqlite3_column_type(stmt_, column); }

std::int64_t Statement::column_int(int column) const { return sqlite3_column_int64(stmt_, column); }

std::uint64_t Statement::column_u64(int column) const {
  if (column_type(column) == SQLITE_TEXT) {
    const std::string text = column_text(column);
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size()) fail("column " + std::to_string(column) + " holds '" + text + "', not an integer");
    return v;
  }
  return static_cast<std::uint64_t>(column_int(column));
}

double Statement::column_real(int column) const {
  if (column_is_null(column)) return std::numeric_limits<double>::quiet_NaN();
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  const int bytes = sqlite3_column_bytes(stmt_, column);  // after column_text: the text's length
  return text ? std::string(text, static_cast<std::size_t>(bytes)) : std::string();
}

Connection::Connection(const std::string& path, int flags, const std::string& uri) : path_(path) {
  const int rc = sqlite3_open_v2(uri.empty() ? path.c_str() : uri.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw std::runtime_error(path + ": cannot open: " + message);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Connection::Connection(Connection&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

// close_v2: closes once the last statement is finalised, whatever the order of destruction.
Connection::~Connection() { sqlite3_close_v2(db_); }

Statement Connection::prepare(std::string_view sql) const {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt,
                                    nullptr);
  if (rc != SQLITE_OK) fail("preparing \"" + std::string(sql) + "\"");
  return Statement(stmt, path_);
}

void Connection::exec(const std::string& sql) const {
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail("\"" + sql + "\"");
}

std::optional<std::string> Connection::query_text(const std::string& sql) const {
  Statement s = prepare(sql);
  if (!s.step()) return std::nullopt;
  return s.column_text(0);
}

bool Connection::in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }

void Connection::fail(const std::string& what) const {
  throw_if_write_failure(db_, path_, errno);
  throw std::runtime_error(path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

std::string quote_identifier(std::string_view name) {
  std::string quoted = "\"";
  for (char c : name) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

}  // namespace railcosim::campaigns::sqlite
