#include "campaigns/results_db.h"
#include "campaigns/train_fields.h"

#include <sqlite3.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <type_traits>

#include "campaigns/sqlite_statement.h"
#include "outputs/buffered_file.h"

namespace railcosim::campaigns {
namespace {

using sqlite::Connection;
using sqlite::Statement;
using sqlite::quote_identifier;

constexpr int kSchemaVersion = 1;
constexpr int kBusyTimeoutMs = 60'000;  // another process (a report, a merge) may hold the lock a while

std::string shortest(double v) { return shortest_decimal(v); }


template <class T>
using Plain = std::remove_cvref_t<T>;

template <class T>
const char* sql_type() {
  if constexpr (std::is_same_v<Plain<T>, double>) return "REAL";
  // No declared type, like seeds: INTEGER affinity would turn a count above INT64_MAX (bound as
  // text) into an inexact REAL.
  else if constexpr (std::is_same_v<Plain<T>, std::uint64_t>) return "NOT NULL";
  else return "TEXT NOT NULL";  // detection_delays_s: a JSON array
}

// A list of doubles as JSON text; NaN/inf as null (summary.json's rule), read back as NaN.
std::string reals_json(const std::vector<double>& values) {
  nlohmann::json a = nlohmann::json::array();
  for (double v : values) a.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
  return a.dump();
}

std::vector<double> reals_from_json(const std::string& text, const std::string& path) {
  std::vector<double> values;
  const auto a = nlohmann::json::parse(text, nullptr, false);
  if (!a.is_array()) throw std::runtime_error(path + ": detection_delays_s holds '" + text + "', not a JSON array");
  for (const auto& v : a) values.push_back(v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>());
  return values;
}

std::vector<std::string> train_field_names() {
  std::vector<std::string> names;
  outputs::TrainNumbers t;
  for_each_train_field(t, [&](const char* name, auto&) { names.emplace_back(name); });
  return names;
}

// The runs columns before and after the swept values (results_db.h).
const std::vector<std::string> kRunHead = {"run_id", "point", "sample", "seed"};
const std::vector<std::string> kRunTail = {"status",    "error",     "outcome", "severe_reason", "golden_id",
                                           "position_deviation_m", "velocity_deviation_mps", "wall_time_s"};

std::string join_identifiers(const std::vector<std::string>& names, const std::string& prefix = "") {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + prefix + quote_identifier(n);
  return s;
}

std::vector<std::string> run_columns(const std::vector<std::string>& swept) {
  std::vector<std::string> all = kRunHead;
  all.insert(all.end(), swept.begin(), swept.end());
  all.insert(all.end(), kRunTail.begin(), kRunTail.end());
  return all;
}

std::vector<std::string> train_columns() {
  std::vector<std::string> all = {"run_id", "train"};
  for (auto& n : train_field_names()) all.push_back(std::move(n));
  return all;
}

const std::vector<std::string> kAttackColumns = {"run_id", "idx",     "target",  "start_s",        "end_s",
                                                 "classification", "cause", "cut_off", "packets_dropped"};
const std::vector<std::string> kPacketColumns = {"run_id", "sender", "kind", "cause", "link", "count"};
const std::vector<std::string> kGoldenColumns = {"golden_id", "seed", "status", "error", "min_spacing_m",
                                                 "peak_abs_position_error_m", "wall_time_s"};

std::string placeholders(std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) s += i ? ", ?" : "?";
  return s;
}

bool same_identifier(std::string_view a, std::string_view b) {
  // SQLite compares identifiers ignoring ASCII case.
  return a.size() == b.size() && sqlite3_strnicmp(a.data(), b.data(), static_cast<int>(a.size())) == 0;
}

std::string schema_sql(const std::vector<std::string>& swept) {
  for (const auto& c : swept)
    for (const auto& fixed : run_columns({}))
      if (same_identifier(c, fixed))
        throw std::invalid_argument("swept key path '" + c + "' has the name of a runs column; it cannot be swept");
  // Swept values, seeds and counts have no declared type (no affinity): each value keeps the
  // storage class it was bound with (an integer, a real, a text; a number above INT64_MAX as
  // its decimal text). run_id is the rowid: at most INT64_MAX.
  std::string runs = "CREATE TABLE runs(run_id INTEGER PRIMARY KEY, point INTEGER NOT NULL, sample INTEGER NOT NULL, "
                     "seed NOT NULL";
  for (const auto& c : swept) runs += ", " + quote_identifier(c) + " NOT NULL";
  runs += ", status TEXT NOT NULL, error TEXT NOT NULL, outcome TEXT, severe_reason TEXT NOT NULL, "
          "golden_id TEXT NOT NULL, position_deviation_m REAL, velocity_deviation_mps REAL, wall_time_s REAL);\n";
  std::string trains = "CREATE TABLE trains(run_id INTEGER NOT NULL, train INTEGER NOT NULL";
  outputs::TrainNumbers t;
  for_each_train_field(t, [&](const char* name, auto& v) {
    trains += std::string(", ") + name + " " + sql_type<decltype(v)>();
  });
  trains += ", PRIMARY KEY(run_id, train));\n";
  return "CREATE TABLE meta(key TEXT PRIMARY KEY, value);\n" + runs + trains +
         "CREATE TABLE attacks(run_id INTEGER NOT NULL, idx INTEGER NOT NULL, target TEXT NOT NULL, start_s REAL, "
         "end_s REAL, classification TEXT NOT NULL, cause TEXT NOT NULL, cut_off TEXT NOT NULL, "
         "packets_dropped NOT NULL, PRIMARY KEY(run_id, idx));\n"
         "CREATE TABLE packets(run_id INTEGER NOT NULL, sender INTEGER, kind TEXT NOT NULL, cause TEXT NOT NULL, "
         "link TEXT NOT NULL, count NOT NULL);\n"
         "CREATE INDEX packets_by_run ON packets(run_id);\n"
         "CREATE TABLE goldens(golden_id TEXT PRIMARY KEY, seed NOT NULL, status TEXT NOT NULL, error TEXT NOT NULL, "
         "min_spacing_m REAL, peak_abs_position_error_m REAL, wall_time_s REAL);\n";
}

// A swept value as its kind says (campaign_results.h SweptValue): the text of a number is its
// canonical form, so it reads back exactly.
void bind_swept(Statement& s, int index, const SweptValue& v, const std::string& run_name) {
  const char* first = v.text.data();
  const char* last = first + v.text.size();
  switch (v.kind) {
    case SweptValue::Kind::integer: {
      std::int64_t i = 0;
      const auto [end, ec] = std::from_chars(first, last, i);
      if (ec != std::errc() || end != last || std::to_string(i) != v.text)
        throw std::logic_error(run_name + ": swept integer '" + v.text + "' is not in its canonical form");
      s.bind_int(index, i);
      return;
    }
    case SweptValue::Kind::real: {
      double d = 0.0;
      const auto [end, ec] = std::from_chars(first, last, d);
      if (ec != std::errc() || end != last || !std::isfinite(d) || shortest(d) != v.text)
        throw std::logic_error(run_name + ": swept real '" + v.text + "' is not in its shortest form");
      s.bind_real(index, d);
      return;
    }
    case SweptValue::Kind::text: s.bind_text(index, v.text); return;
  }
}

SweptValue column_swept(const Statement& s, int column) {
  switch (s.column_type(column)) {
    case SQLITE_INTEGER: return {SweptValue::Kind::integer, std::to_string(s.column_int(column))};
    case SQLITE_FLOAT: return {SweptValue::Kind::real, shortest(s.column_real(column))};
    default: return {SweptValue::Kind::text, s.column_text(column)};
  }
}

const char* form_name(ValueForm form) {
  switch (form) {
    case ValueForm::flow_yaml: return "";  // no meta value_text
    case ValueForm::scalar_text: return "scalar";
    case ValueForm::typed: return "typed";
  }
  return "";
}

RunStatus parse_status(const std::string& text, const std::string& path) {
  for (RunStatus s : {RunStatus::completed, RunStatus::diverged, RunStatus::failed})
    if (text == to_string(s)) return s;
  throw std::runtime_error(path + ": unknown run status '" + text + "'");
}

OutcomeClass parse_outcome(const std::string& text, const std::string& path) {
  for (OutcomeClass o : kOutcomeClasses)
    if (text == to_string(o)) return o;
  throw std::runtime_error(path + ": unknown outcome class '" + text + "'");
}

std::string parent_dir(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

std::string short_sha(const std::string& sha) { return sha.size() > 12 ? sha.substr(0, 12) + "…" : sha; }

std::string list_text(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}

void configure(const Connection& db, bool read_only) {
  sqlite3_busy_timeout(db.handle(), kBusyTimeoutMs);
  if (read_only) return;
  // WAL: one writer and any number of readers (a report while the campaign runs), and a commit
  // is one append to the log, so a killed process leaves every committed run and nothing of the
  // one it was writing.
  const auto mode = db.query_text("PRAGMA journal_mode=WAL");
  if (mode.value_or("") != "wal")
    throw std::runtime_error(db.path() + ": cannot use a WAL journal here (journal mode '" + mode.value_or("") +
                             "'): put the campaign folder on a local file system");
  // NORMAL under WAL: no fsync per commit. A killed process loses nothing committed (the log is
  // in the kernel's page cache); a power cut may lose the last commits but never leaves a
  // half-written run. Re-running lost runs is what a resume does anyway.
  db.exec("PRAGMA synchronous=NORMAL");
}

[[noreturn]] void not_a_campaign_database(const std::string& path, const std::string& why) {
  throw NotACampaignDatabaseError(path + ": error: not a campaign database, or a damaged one (" + why + ")");
}

// Runs `body` on `db`; a failure SQLite blames on the file (not a database, corrupt) becomes a
// NotACampaignDatabaseError. Other failures (locked, I/O, out of memory) pass unchanged.
template <class Body>
auto blaming_the_file(const Connection& db, Body body) -> decltype(body()) {
  try {
    return body();
  } catch (const NotACampaignDatabaseError&) {
    throw;
  } catch (const std::runtime_error& e) {
    const int code = sqlite3_errcode(db.handle()) & 0xff;
    if (code == SQLITE_NOTADB || code == SQLITE_CORRUPT) not_a_campaign_database(db.path(), sqlite3_errstr(code));
    throw;
  }
}

// The size of the database file now (once SQLite has read it: a hot -journal rolled back).
std::uintmax_t file_bytes(const Connection& db) {
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(db.path(), ec);
  return ec ? std::uintmax_t{1} : bytes;  // not known: not taken for empty
}

// Why a database without any table is not a campaign's. Railcosim's own holds the meta table
// from its first commit on; before it (a campaign killed as it started) the file has 0 bytes (a
// killed first commit's -journal rolls it back to that). A table-less file of some bytes
// (`sqlite3 f 'pragma user_version=1'`, an emptied database VACUUMed) is someone's.
std::string why_no_table(const Connection& db) {
  const std::uintmax_t bytes = file_bytes(db);
  if (bytes == 0)
    return "it is empty: no table at all; a campaign killed as it started leaves such a file, and the same "
           "railcosim campaign command starts it again";
  return "it is an SQLite database of " + std::to_string(bytes) + " bytes without any table, which railcosim never "
         "writes: a campaign's holds its meta table, and one killed as it started leaves an empty file (0 bytes)";
}

// The campaign's identity from meta, or a NotACampaignDatabaseError saying why this is not a
// campaign database this build can read.
CampaignIdentity read_identity(const Connection& db) {
  const std::string& path = db.path();
  if (!db.query_text("SELECT name FROM sqlite_master")) not_a_campaign_database(path, why_no_table(db));
  if (!db.query_text("SELECT name FROM sqlite_master WHERE type = 'table' AND name = 'meta'"))
    not_a_campaign_database(path, "it has no meta table");
  std::map<std::string, std::string> meta;
  Statement s = db.prepare("SELECT key, value FROM meta");
  while (s.step()) meta[s.column_text(0)] = s.column_text(1);
  auto get = [&](const char* key) -> const std::string& {
    const auto it = meta.find(key);
    if (it == meta.end()) not_a_campaign_database(path, std::string("meta has no ") + key);
    return it->second;
  };
  if (get("schema_version") != std::to_string(kSchemaVersion))
    not_a_campaign_database(path, "schema version " + get("schema_version") + "; this railcosim reads version " +
                                      std::to_string(kSchemaVersion));
  CampaignIdentity id;
  id.sha256 = get("sha256");
  id.campaign_file = get("campaign_file");
  id.name = get("name");
  id.description = get("description");
  const auto columns = nlohmann::json::parse(get("columns"), nullptr, false);
  if (!columns.is_array()) throw std::runtime_error(path + ": meta columns is not a JSON array");
  for (const auto& c : columns) {
    if (!c.is_string()) throw std::runtime_error(path + ": meta columns holds " + c.dump() + ", not a key path");
    id.columns.push_back(c.get<std::string>());
  }
  if (const auto it = meta.find("point_columns"); it != meta.end()) {
    const auto pc = nlohmann::json::parse(it->second, nullptr, false);
    if (!pc.is_array()) throw std::runtime_error(path + ": meta point_columns is not a JSON array");
    id.point_columns.emplace();
    for (const auto& c : pc) {
      if (!c.is_string()) throw std::runtime_error(path + ": meta point_columns holds " + c.dump() + ", not a key path");
      id.point_columns->push_back(c.get<std::string>());
    }
  }
  if (const auto it = meta.find("value_text"); it == meta.end()) {
    id.value_form = ValueForm::flow_yaml;  // an older railcosim's folder: flow YAML, quotes included
  } else if (it->second == form_name(ValueForm::scalar_text)) {
    id.value_form = ValueForm::scalar_text;
  } else if (it->second == form_name(ValueForm::typed)) {
    id.value_form = ValueForm::typed;
  } else {
    not_a_campaign_database(path, "meta value_text '" + it->second + "'; this railcosim knows 'scalar' and 'typed'");
  }
  const std::string& planned = get("planned_runs");
  const auto [end, ec] = std::from_chars(planned.data(), planned.data() + planned.size(), id.planned_runs);
  if (ec != std::errc() || end != planned.data() + planned.size())
    throw std::runtime_error(path + ": meta planned_runs is '" + planned + "', not a count");
  return id;
}

// file: URI of a path for reading it and creating nothing beside it ('%', '?', '#' escaped).
// mode=ro; and immutable=1 when the file alone is the database (no -wal, no -journal beside it):
// then SQLite takes no lock and makes no -shm or -wal, which a read-only connection to a WAL
// database otherwise creates and leaves behind. Right only while no writer starts meanwhile:
// the callers hold DIR/.lock (report exclusively, merge shared; a campaign holds its own).
std::string read_only_uri(const std::string& path) {
  std::string uri = "file:";
  for (char c : std::filesystem::absolute(path).string()) {
    if (c == '%') uri += "%25";
    else if (c == '?') uri += "%3f";
    else if (c == '#') uri += "%23";
    else uri += c;
  }
  std::error_code ec;
  const bool beside = std::filesystem::exists(std::filesystem::symlink_status(path + "-wal", ec)) ||
                      std::filesystem::exists(std::filesystem::symlink_status(path + "-journal", ec));
  return uri + (beside ? "?mode=ro" : "?mode=ro&immutable=1");
}

// ROLLBACK if a transaction is open; for the error paths (the first error is the one to report).
void rollback_quietly(const Connection& db) {
  if (db.in_transaction()) sqlite3_exec(db.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

}  // namespace

struct ResultsDb::Impl {
  Connection db;
  CampaignIdentity identity;
  bool read_only = false;
  std::mutex mutex;  // record() and the readers may be called from several threads

  // Prepared once, on the first record().
  struct Writes {
    Statement begin, commit, run_exists, run, train, attack, packet, golden;
  };
  std::optional<Writes> writes;

  Impl(Connection c, CampaignIdentity i, bool ro) : db(std::move(c)), identity(std::move(i)), read_only(ro) {}

  Writes& prepared_writes() {
    if (!writes) {
      auto insert = [&](const char* verb, const char* table, const std::vector<std::string>& columns) {
        return db.prepare(std::string(verb) + " INTO " + table + "(" + join_identifiers(columns) + ") VALUES (" +
                          placeholders(columns.size()) + ")");
      };
      writes = Writes{db.prepare("BEGIN IMMEDIATE"),
                      db.prepare("COMMIT"),
                      db.prepare("SELECT 1 FROM runs WHERE run_id = ?"),
                      insert("INSERT", "runs", run_columns(identity.columns)),
                      insert("INSERT", "trains", train_columns()),
                      insert("INSERT", "attacks", kAttackColumns),
                      insert("INSERT", "packets", kPacketColumns),
                      insert("INSERT OR IGNORE", "goldens", kGoldenColumns)};
    }
    return *writes;
  }
};

ResultsDb::ResultsDb(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ResultsDb::ResultsDb(ResultsDb&&) noexcept = default;
ResultsDb& ResultsDb::operator=(ResultsDb&&) noexcept = default;
ResultsDb::~ResultsDb() = default;

ResultsDb ResultsDb::create_or_open(const std::string& path, const CampaignIdentity& identity) {
  Connection db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  sqlite3_busy_timeout(db.handle(), kBusyTimeoutMs);
  CampaignIdentity stored;
  try {
    blaming_the_file(db, [&] {
      // IMMEDIATE: two processes opening one new file cannot both create the schema.
      db.exec("BEGIN IMMEDIATE");
      if (!db.query_text("SELECT name FROM sqlite_master")) {
        // A new database only in a file of 0 bytes (the new one, or one a killed start left).
        if (file_bytes(db) != 0) not_a_campaign_database(path, why_no_table(db));
        db.exec(schema_sql(identity.columns));
        Statement meta = db.prepare("INSERT INTO meta(key, value) VALUES (?, ?)");
        auto put_text = [&](const char* key, const std::string& value) {
          meta.bind_text(1, key).bind_text(2, value).run();
        };
        put_text("sha256", identity.sha256);
        put_text("campaign_file", identity.campaign_file);
        put_text("name", identity.name);
        put_text("description", identity.description);
        put_text("columns", nlohmann::json(identity.columns).dump());
        if (identity.point_columns) put_text("point_columns", nlohmann::json(*identity.point_columns).dump());
        meta.bind_text(1, "planned_runs").bind_u64(2, identity.planned_runs).run();
        meta.bind_text(1, "schema_version").bind_int(2, kSchemaVersion).run();
        put_text("railcosim_version", outputs::railcosim_version());
        if (identity.value_form != ValueForm::flow_yaml) put_text("value_text", form_name(identity.value_form));
        stored = identity;
      } else {
        stored = read_identity(db);
        if (stored.sha256 != identity.sha256)
          throw CampaignMismatchError(path + " holds results of campaign '" + stored.name + "' (sha256 " +
                                      short_sha(stored.sha256) + ") but " + identity.campaign_file + " is now " +
                                      short_sha(identity.sha256) +
                                      ": the campaign file (or its base scenario) changed; use another --out, or "
                                      "delete " + parent_dir(path) + " to start again");
        if (stored.columns != identity.columns)
          throw CampaignMismatchError(path + " holds results of campaign '" + stored.name + "' swept over " +
                                      list_text(stored.columns) + " but " + identity.campaign_file + " now sweeps " +
                                      list_text(identity.columns) + "; use another --out, or delete " +
                                      parent_dir(path) + " to start again");
        if (stored.value_form != ValueForm::typed && identity.value_form == ValueForm::typed) {
          if (stored.value_form == ValueForm::flow_yaml && identity.quoted_values_in_plan)
            throw CampaignMismatchError(
                path + " was written by an older railcosim, which stored swept text values with their YAML quotes "
                "(\"radio:1\"); this one stores the text (radio:1), and a resume would mix the two in one column: "
                "use another --out, or delete " + parent_dir(path) + " to start again (docs/campaigns.md \"Resume\")");
          if (!identity.typed_difference.empty())
            throw CampaignMismatchError(
                path + " was written by an older railcosim, which stored a swept number as a text unless it was "
                "written in its shortest form (34.0, 3.5e1) and a quoted number (\"34\") as a number; this one "
                "stores what the run read, and a resume would mix the two in one column (" + identity.typed_difference +
                "): use another --out, or delete " + parent_dir(path) + " to start again (docs/campaigns.md \"Resume\")");
          // Every value of this campaign is stored the same in both forms: the rows are the same; say so.
          db.exec("INSERT OR REPLACE INTO meta(key, value) VALUES ('value_text', 'typed')");
          stored.value_form = ValueForm::typed;
        }
        stored.quoted_values_in_plan = identity.quoted_values_in_plan;
        stored.typed_difference = identity.typed_difference;
        if (stored.planned_runs != identity.planned_runs) {
          Statement update = db.prepare("UPDATE meta SET value = ? WHERE key = 'planned_runs'");
          update.bind_u64(1, identity.planned_runs).run();
          stored.planned_runs = identity.planned_runs;
        }
      }
      db.exec("COMMIT");
    });
  } catch (...) {
    rollback_quietly(db);
    throw;
  }
  // After the checks: a file that is not a campaign database is left as it was.
  configure(db, false);
  return ResultsDb(std::make_unique<Impl>(std::move(db), std::move(stored), false));
}

// Through read_only_uri: a folder whose writer has exited (and removed -wal and -shm) is left
// without them; one with a -wal (a writer open, or killed) is read through it.
ResultsDb ResultsDb::open_read_only(const std::string& path) {
  Connection db(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, read_only_uri(path));
  configure(db, true);
  CampaignIdentity identity = blaming_the_file(db, [&] { return read_identity(db); });
  return ResultsDb(std::make_unique<Impl>(std::move(db), std::move(identity), true));
}

const CampaignIdentity& ResultsDb::identity() const { return impl_->identity; }

std::set<std::uint64_t> ResultsDb::recorded_run_ids() const {
  std::lock_guard lock(impl_->mutex);
  std::set<std::uint64_t> ids;
  Statement s = impl_->db.prepare("SELECT run_id FROM runs");
  while (s.step()) ids.insert(s.column_u64(0));
  return ids;
}

std::set<std::uint64_t> ResultsDb::failed_run_ids() const {
  std::lock_guard lock(impl_->mutex);
  std::set<std::uint64_t> ids;
  Statement s = impl_->db.prepare("SELECT run_id FROM runs WHERE status = 'failed'");
  while (s.step()) ids.insert(s.column_u64(0));
  return ids;
}

std::set<std::string> ResultsDb::recorded_golden_ids() const {
  std::lock_guard lock(impl_->mutex);
  std::set<std::string> ids;
  Statement s = impl_->db.prepare("SELECT golden_id FROM goldens");
  while (s.step()) ids.insert(s.column_text(0));
  return ids;
}

void ResultsDb::record(const RunResult& result) {
  Impl& m = *impl_;
  const RunRow& run = result.run;
  const std::string& path = m.db.path();
  const std::string run_name = "run " + std::to_string(run.run_id);
  if (m.read_only) throw std::logic_error(path + " is open read-only: cannot record " + run_name);
  if (run.values.size() != m.identity.columns.size())
    throw std::logic_error(run_name + " has " + std::to_string(run.values.size()) + " swept values for " +
                           std::to_string(m.identity.columns.size()) + " columns");
  auto check_id = [&](std::uint64_t id, const char* what) {
    if (id != run.run_id) throw std::logic_error(run_name + "'s result holds a " + std::string(what) +
                                                 " row of run " + std::to_string(id));
  };
  for (const auto& t : result.trains) check_id(t.run_id, "trains");
  for (const auto& a : result.attacks) check_id(a.run_id, "attacks");
  for (const auto& p : result.packets) check_id(p.run_id, "packets");

  std::lock_guard lock(m.mutex);
  Impl::Writes& w = m.prepared_writes();
  w.begin.run();
  try {
    // Inside the transaction: another process writing the same file cannot slip the run in.
    w.run_exists.reset();
    w.run_exists.bind_u64(1, run.run_id);
    const bool exists = w.run_exists.step();
    w.run_exists.reset();
    if (exists) throw std::logic_error(run_name + " is already recorded in " + path + ": a run is never recorded twice");

    Statement& r = w.run;
    r.bind_u64(1, run.run_id).bind_int(2, run.point).bind_int(3, run.sample).bind_u64(4, run.seed);
    int i = 5;
    for (const auto& v : run.values) bind_swept(r, i++, v, run_name);
    r.bind_text(i, to_string(run.status)).bind_text(i + 1, run.error);
    if (run.outcome) r.bind_text(i + 2, to_string(*run.outcome));
    else r.bind_null(i + 2);
    r.bind_text(i + 3, run.severe_reason).bind_text(i + 4, run.golden_id);
    r.bind_real(i + 5, run.position_deviation_m).bind_real(i + 6, run.velocity_deviation_mps);
    r.bind_real(i + 7, run.wall_time_s).run();

    for (const auto& t : result.trains) {
      w.train.bind_u64(1, t.run_id).bind_int(2, t.numbers.id);
      int j = 3;
      for_each_train_field(t.numbers, [&](const char*, const auto& v) {
        using T = Plain<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) w.train.bind_real(j++, v);
        else if constexpr (std::is_same_v<T, std::uint64_t>) w.train.bind_u64(j++, v);
        else w.train.bind_text(j++, reals_json(v));
      });
      w.train.run();
    }
    for (const auto& a : result.attacks) {
      const auto& n = a.numbers;
      w.attack.bind_u64(1, a.run_id).bind_int(2, a.index).bind_text(3, n.target).bind_real(4, n.start_s);
      w.attack.bind_real(5, n.end_s).bind_text(6, n.classification).bind_text(7, n.cause);
      w.attack.bind_text(8, nlohmann::json(n.cut_off).dump()).bind_u64(9, n.packets_dropped).run();
    }
    for (const auto& p : result.packets) {
      if (p.sender) w.packet.bind_int(2, *p.sender);
      else w.packet.bind_null(2);
      w.packet.bind_u64(1, p.run_id).bind_text(3, p.kind).bind_text(4, p.cause).bind_text(5, p.link);
      w.packet.bind_u64(6, p.count).run();
    }
    if (const auto& g = result.golden) {
      w.golden.bind_text(1, g->golden_id).bind_u64(2, g->seed).bind_text(3, to_string(g->status));
      w.golden.bind_text(4, g->error).bind_real(5, g->min_spacing_m).bind_real(6, g->peak_abs_position_error_m);
      w.golden.bind_real(7, g->wall_time_s).run();
    }
    w.commit.run();
  } catch (...) {
    rollback_quietly(m.db);
    throw;
  }
}

CampaignData ResultsDb::read_all() const {
  return blaming_the_file(impl_->db, [&] { return read_all_rows(); });
}

CampaignData ResultsDb::read_all_rows() const {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  const Connection& db = m.db;
  const std::string& path = db.path();
  CampaignData data;
  // One read transaction: a consistent snapshot while a writer goes on.
  db.exec("BEGIN");
  try {
    const CampaignIdentity id = read_identity(db);
    data.name = id.name;
    data.description = id.description;
    data.campaign_file = id.campaign_file;
    data.sha256 = id.sha256;
    data.columns = id.columns;
    data.point_columns = id.point_columns;
    data.planned_runs = id.planned_runs;

    const int swept = static_cast<int>(id.columns.size());
    Statement r = db.prepare("SELECT " + join_identifiers(run_columns(id.columns)) + " FROM runs ORDER BY run_id");
    while (r.step()) {
      RunRow row;
      row.run_id = r.column_u64(0);
      row.point = static_cast<std::uint32_t>(r.column_int(1));
      row.sample = static_cast<std::uint32_t>(r.column_int(2));
      row.seed = r.column_u64(3);
      for (int c = 0; c < swept; ++c) row.values.push_back(column_swept(r, 4 + c));
      int i = 4 + swept;
      row.status = parse_status(r.column_text(i++), path);
      row.error = r.column_text(i++);
      if (!r.column_is_null(i)) row.outcome = parse_outcome(r.column_text(i), path);
      ++i;
      row.severe_reason = r.column_text(i++);
      row.golden_id = r.column_text(i++);
      row.position_deviation_m = r.column_real(i++);
      row.velocity_deviation_mps = r.column_real(i++);
      row.wall_time_s = r.column_real(i++);
      data.runs.push_back(std::move(row));
    }

    Statement t = db.prepare("SELECT " + join_identifiers(train_columns()) + " FROM trains ORDER BY run_id, train");
    while (t.step()) {
      TrainRow row;
      row.run_id = t.column_u64(0);
      row.numbers.id = static_cast<std::uint32_t>(t.column_int(1));
      int j = 2;
      for_each_train_field(row.numbers, [&](const char*, auto& v) {
        using T = Plain<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) v = t.column_real(j++);
        else if constexpr (std::is_same_v<T, std::uint64_t>) v = t.column_u64(j++);
        else v = reals_from_json(t.column_text(j++), path);
      });
      data.trains.push_back(std::move(row));
    }

    Statement a = db.prepare("SELECT " + join_identifiers(kAttackColumns) + " FROM attacks ORDER BY run_id, idx");
    while (a.step()) {
      AttackRow row;
      row.run_id = a.column_u64(0);
      row.index = static_cast<std::uint32_t>(a.column_int(1));
      auto& n = row.numbers;
      n.target = a.column_text(2);
      n.start_s = a.column_real(3);
      n.end_s = a.column_real(4);
      n.classification = a.column_text(5);
      n.cause = a.column_text(6);
      const auto cut = nlohmann::json::parse(a.column_text(7), nullptr, false);
      if (!cut.is_array()) throw std::runtime_error(path + ": attacks.cut_off is not a JSON array");
      n.cut_off = cut.get<std::vector<std::uint32_t>>();
      n.packets_dropped = a.column_u64(8);
      data.attacks.push_back(std::move(row));
    }

    // Not the insertion order: that depends on which worker finished first.
    Statement p = db.prepare("SELECT " + join_identifiers(kPacketColumns) +
                             " FROM packets ORDER BY run_id, sender NULLS LAST, kind, cause, link, count");
    while (p.step()) {
      PacketRow row;
      row.run_id = p.column_u64(0);
      if (!p.column_is_null(1)) row.sender = static_cast<std::uint32_t>(p.column_int(1));
      row.kind = p.column_text(2);
      row.cause = p.column_text(3);
      row.link = p.column_text(4);
      row.count = p.column_u64(5);
      data.packets.push_back(std::move(row));
    }

    Statement g = db.prepare("SELECT " + join_identifiers(kGoldenColumns) + " FROM goldens ORDER BY golden_id");
    while (g.step()) {
      GoldenRow row;
      row.golden_id = g.column_text(0);
      row.seed = g.column_u64(1);
      row.status = parse_status(g.column_text(2), path);
      row.error = g.column_text(3);
      row.min_spacing_m = g.column_real(4);
      row.peak_abs_position_error_m = g.column_real(5);
      row.wall_time_s = g.column_real(6);
      data.goldens.push_back(std::move(row));
    }
    r.reset(), t.reset(), a.reset(), p.reset(), g.reset();
    db.exec("COMMIT");
  } catch (...) {
    rollback_quietly(db);
    throw;
  }
  return data;
}

namespace {

// RFC 4180: quoted when it holds a separator, a quote or a line end; quotes doubled.
std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

std::string csv_real(double v) { return std::isfinite(v) ? shortest(v) : std::string(); }

// Removes a database file and its WAL companions (a stale temporary of a killed merge).
void remove_database_files(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(path + suffix, ec);
}

}  // namespace

SweptValue stored_before_typed(const std::string& text) {
  const char* first = text.data();
  const char* last = first + text.size();
  std::int64_t i = 0;
  if (auto [end, ec] = std::from_chars(first, last, i); ec == std::errc() && end == last && std::to_string(i) == text)
    return {SweptValue::Kind::integer, text};
  double d = 0.0;
  if (auto [end, ec] = std::from_chars(first, last, d); ec == std::errc() && end == last && std::isfinite(d) &&
                                                          !(d == 0.0 && std::signbit(d)) && shortest(d) == text)
    return {SweptValue::Kind::real, text};
  return {SweptValue::Kind::text, text};
}

void write_runs_csv(const CampaignData& data, const std::string& path) {
  std::vector<const RunRow*> runs;
  for (const auto& r : data.runs) runs.push_back(&r);
  std::stable_sort(runs.begin(), runs.end(), [](auto* a, auto* b) { return a->run_id < b->run_id; });
  std::vector<const TrainRow*> trains;
  for (const auto& t : data.trains) trains.push_back(&t);
  std::stable_sort(trains.begin(), trains.end(), [](auto* a, auto* b) {
    return a->run_id != b->run_id ? a->run_id < b->run_id : a->numbers.id < b->numbers.id;
  });
  const auto train_fields = train_field_names();

  // As every kept file: PATH.tmp, each write checked (WriteError naming the file and why), renamed
  // when complete; a failure removes PATH.tmp and leaves an earlier PATH as it was.
  {
    outputs::BufferedFile file(path);
    std::ostream& out = file.stream();
    std::vector<std::string> header = run_columns(data.columns);
    header.push_back("train");
    header.insert(header.end(), train_fields.begin(), train_fields.end());
    for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << csv_field(header[i]);
    out << '\n';

    auto t = trains.begin();
    for (const RunRow* r : runs) {
      std::string head = std::to_string(r->run_id) + ',' + std::to_string(r->point) + ',' +
                         std::to_string(r->sample) + ',' + std::to_string(r->seed);
      for (const auto& v : r->values) head += ',' + csv_field(v.text);
      head += ',' + std::string(to_string(r->status)) + ',' + csv_field(r->error) + ',' +
              (r->outcome ? to_string(*r->outcome) : "") + ',' + csv_field(r->severe_reason) + ',' +
              csv_field(r->golden_id) + ',' + csv_real(r->position_deviation_m) + ',' +
              csv_real(r->velocity_deviation_mps) + ',' + csv_real(r->wall_time_s);
      while (t != trains.end() && (*t)->run_id < r->run_id) ++t;  // trains of no listed run
      bool any = false;
      for (; t != trains.end() && (*t)->run_id == r->run_id; ++t) {
        any = true;
        out << head << ',' << (*t)->numbers.id;
        for_each_train_field((*t)->numbers, [&](const char*, const auto& v) {
          using T = Plain<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) out << ',' << csv_real(v);
          else if constexpr (std::is_same_v<T, std::uint64_t>) out << ',' << v;
          else out << ',' << csv_field(reals_json(v));
        });
        out << '\n';
      }
      if (!any) out << head << std::string(1 + train_fields.size(), ',') << '\n';
    }
    file.commit();
  }
}

void merge_databases(const std::string& out_path, const std::vector<std::string>& input_paths) {
  if (input_paths.empty()) throw std::invalid_argument("merge: no input databases");
  if (std::filesystem::exists(out_path))
    throw std::runtime_error(out_path + " exists: merge writes a new database (delete it, or choose another OUT)");

  // Every input is a campaign database of one campaign: checked before anything is written.
  CampaignIdentity identity;
  for (std::size_t k = 0; k < input_paths.size(); ++k) {
    const CampaignIdentity id = ResultsDb::open_read_only(input_paths[k]).identity();
    if (k == 0) {
      identity = id;
      continue;
    }
    if (id.sha256 != identity.sha256 || id.columns != identity.columns)
      throw CampaignMismatchError(input_paths[k] + " holds results of campaign '" + id.name + "' (sha256 " +
                                  short_sha(id.sha256) + ", columns " + list_text(id.columns) + ") but " +
                                  input_paths[0] + " holds '" + identity.name + "' (sha256 " +
                                  short_sha(identity.sha256) + ", columns " + list_text(identity.columns) +
                                  "): merge only the shards of one campaign");
    if (id.value_form != identity.value_form)
      throw CampaignMismatchError(input_paths[k] + " and " + input_paths[0] +
                                  " store swept values in different forms (meta value_text; one was written by an "
                                  "older railcosim): they cannot be merged; resume the older one with this "
                                  "railcosim first, which brings it to this form or says why it cannot");
    identity.planned_runs = std::max(identity.planned_runs, id.planned_runs);
  }

  // Built under a temporary name and renamed when complete: OUT is whole or absent.
  const std::string tmp = out_path + ".tmp";
  remove_database_files(tmp);
  try {
    ResultsDb::create_or_open(tmp, identity);  // the schema and meta; closed again at once
    Connection db(tmp, SQLITE_OPEN_READWRITE | SQLITE_OPEN_URI);
    configure(db, false);
    // Which input each row came from, for the message about a conflict; TEMP: not in OUT.
    db.exec("CREATE TEMP TABLE run_origin(run_id INTEGER PRIMARY KEY, input INTEGER NOT NULL);"
            "CREATE TEMP TABLE golden_origin(golden_id TEXT PRIMARY KEY, input INTEGER NOT NULL)");

    const auto runs = run_columns(identity.columns);
    std::vector<std::string> deterministic_run_columns(runs.begin(), runs.end() - 1);  // all but wall_time_s
    std::vector<std::string> deterministic_golden_columns(kGoldenColumns.begin(), kGoldenColumns.end() - 1);
    auto differs = [](const std::vector<std::string>& columns) {
      std::string s;
      for (const auto& c : columns) s += (s.empty() ? "" : " OR ") + ("s." + quote_identifier(c)) + " IS NOT m." +
                                         quote_identifier(c);
      return s;
    };
    // The child rows of runs present on both sides, as sets: src's minus main's and back.
    auto child_mismatch = [](const std::string& table, const std::vector<std::string>& columns) {
      const std::string cols = join_identifiers(columns);
      return "SELECT run_id FROM (SELECT " + cols + " FROM src." + table +
             " WHERE run_id IN (SELECT run_id FROM main.runs) EXCEPT SELECT " + cols + " FROM main." + table +
             ") UNION SELECT run_id FROM (SELECT " + cols + " FROM main." + table +
             " WHERE run_id IN (SELECT run_id FROM src.runs) EXCEPT SELECT " + cols + " FROM src." + table + ")";
    };
    const std::string run_conflict =
        "SELECT run_id FROM src.runs s JOIN main.runs m USING(run_id) WHERE " + differs(deterministic_run_columns) +
        " UNION " + child_mismatch("trains", train_columns()) + " UNION " + child_mismatch("attacks", kAttackColumns) +
        " UNION " + child_mismatch("packets", kPacketColumns) + " ORDER BY run_id LIMIT 1";
    const std::string golden_conflict = "SELECT s.golden_id FROM src.goldens s JOIN main.goldens m USING(golden_id) WHERE " +
                                        differs(deterministic_golden_columns) + " ORDER BY s.golden_id LIMIT 1";
    auto copy_new = [](const std::string& table, const std::vector<std::string>& columns) {
      const std::string cols = join_identifiers(columns);
      return "INSERT INTO main." + table + "(" + cols + ") SELECT " + cols + " FROM src." + table +
             " WHERE run_id NOT IN (SELECT run_id FROM main.runs);";
    };
    const std::string golden_cols = join_identifiers(kGoldenColumns);

    for (std::size_t k = 0; k < input_paths.size(); ++k) {
      // ATTACH cannot run inside a transaction, and SQLite attaches at most 10 files: one input
      // at a time, each in its own transaction (OUT is still the temporary).
      Statement attach = db.prepare("ATTACH DATABASE ? AS src");
      attach.bind_text(1, read_only_uri(input_paths[k])).run();
      struct Detach {
        const Connection& db;
        ~Detach() { sqlite3_exec(db.handle(), "DETACH DATABASE src", nullptr, nullptr, nullptr); }
      } detach{db};
      db.exec("BEGIN IMMEDIATE");
      try {
        auto origin_of = [&](const std::string& sql, auto bind) {
          Statement s = db.prepare(sql);
          bind(s);
          if (!s.step()) return std::string("?");
          return input_paths.at(static_cast<std::size_t>(s.column_int(0)));
        };
        if (auto id = db.query_text(run_conflict)) {
          const std::string other = origin_of("SELECT input FROM temp.run_origin WHERE run_id = ?",
                                              [&](Statement& s) { s.bind_text(1, *id); });
          throw std::runtime_error("run " + *id + " is in " + other + " and in " + input_paths[k] +
                                   " with different results: the shards did not run the same campaign the same way "
                                   "(compare their railcosim_version); they cannot be merged");
        }
        if (auto id = db.query_text(golden_conflict)) {
          const std::string other = origin_of("SELECT input FROM temp.golden_origin WHERE golden_id = ?",
                                              [&](Statement& s) { s.bind_text(1, *id); });
          throw std::runtime_error("golden run " + *id + " is in " + other + " and in " + input_paths[k] +
                                   " with different results: they cannot be merged");
        }
        const std::string input = std::to_string(k);
        // Children first: "new" is "not yet in main.runs".
        db.exec("INSERT INTO temp.run_origin SELECT run_id, " + input +
                " FROM src.runs WHERE run_id NOT IN (SELECT run_id FROM main.runs);" + copy_new("trains", train_columns()) +
                copy_new("attacks", kAttackColumns) + copy_new("packets", kPacketColumns) + copy_new("runs", runs) +
                "INSERT INTO temp.golden_origin SELECT golden_id, " + input +
                " FROM src.goldens WHERE golden_id NOT IN (SELECT golden_id FROM main.goldens);"
                "INSERT INTO main.goldens(" + golden_cols + ") SELECT " + golden_cols +
                " FROM src.goldens WHERE golden_id NOT IN (SELECT golden_id FROM main.goldens);");
        db.exec("COMMIT");
      } catch (...) {
        rollback_quietly(db);
        throw;
      }
    }
    // A single self-contained file to rename (no -wal beside it); create_or_open returns it to WAL.
    db.exec("PRAGMA journal_mode=DELETE");
  } catch (...) {
    remove_database_files(tmp);
    throw;
  }
  std::filesystem::rename(tmp, out_path);
}

}  // namespace railcosim::campaigns
