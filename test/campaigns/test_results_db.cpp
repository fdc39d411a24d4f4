// The campaign results database (campaigns/results_db.h): round trip, refusals, atomicity of a
// run's transaction (also under SIGKILL), merge of shards and runs.csv.
#include "campaigns/results_db.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "campaign_test_support.h"
#include "outputs/buffered_file.h"

namespace railcosim::campaigns {
namespace {

namespace fs = std::filesystem;
using campaign_testing::with_file_size_limit;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A fresh folder per test, removed afterwards.
class ResultsDbTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "railcosim-results-db-XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name = "campaign.sqlite") const { return (dir_ / name).string(); }
  fs::path dir_;
};

CampaignIdentity identity() {
  CampaignIdentity id;
  id.campaign_file = "campaigns/dos.yaml";
  id.sha256 = std::string(64, 'a');
  id.name = "dos";
  id.description = "DoS on train 3, «end» swept";
  id.columns = {"attacks[0].end", "amets.rho_max", "odd \"key\""};
  id.planned_runs = 40;
  return id;
}

// Random rows made of awkward values: NaN and inf, empty strings, quotes, separators, line
// ends, unicode, an embedded NUL, texts that look like numbers and some that only nearly do.
class Generator {
 public:
  explicit Generator(unsigned seed) : rng_(seed) {}

  std::string text() {
    static const std::vector<std::string> pool = {
        "", "plain", "with \"quotes\"", "it's", "a,b", "two\nlines", "cr\r\nlf", "ünïcødé ✓ 列車", "32", "-7", "0.2",
        "1.50", "1e3", "1e+20", "-0", "007", "+5", "9223372036854775807", "9223372036854775808", "nan", "inf",
        "[1, 2]", "{a: 1}", "true", "null", std::string("nul\0inside", 10), "  spaced  ", "0x10", "2.5e-07"};
    return pool[pick(pool.size())];
  }
  // A swept value of each kind: texts that look like numbers stay texts.
  SweptValue swept() {
    switch (pick(3)) {
      case 0: return {SweptValue::Kind::integer, std::to_string(static_cast<std::int64_t>(u64()))};
      case 1: {
        const double v = real();
        return std::isfinite(v) ? SweptValue{SweptValue::Kind::real, shortest_decimal(v)} : SweptValue{SweptValue::Kind::text, "nan"};
      }
      default: return {SweptValue::Kind::text, text()};
    }
  }
  double real() {
    static const std::vector<double> pool = {kNaN, kInf, -kInf, 0.0, 1.5, -2.25, 1e-310, 1e300, 0.1 + 0.2, 1e20};
    return pick(3) == 0 ? std::uniform_real_distribution<double>(-1e6, 1e6)(rng_) : pool[pick(pool.size())];
  }
  std::uint64_t u64() {
    static const std::vector<std::uint64_t> pool = {0, 1, 42, (1ULL << 63) - 1, 1ULL << 63, ~0ULL};
    return pick(2) == 0 ? rng_() : pool[pick(pool.size())];
  }
  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  RunResult result(std::uint64_t run_id, std::size_t columns) {
    RunResult r;
    RunRow& run = r.run;
    run.run_id = run_id;
    run.point = static_cast<std::uint32_t>(pick(1000));
    run.sample = static_cast<std::uint32_t>(pick(5));
    run.seed = u64();
    for (std::size_t c = 0; c < columns; ++c) run.values.push_back(swept());
    run.status = static_cast<RunStatus>(pick(3));
    run.error = text();
    if (pick(4) != 0) run.outcome = kOutcomeClasses[pick(4)];
    run.severe_reason = text();
    run.golden_id = pick(5) == 0 ? "" : golden_id();
    run.position_deviation_m = real();
    run.velocity_deviation_mps = real();
    run.wall_time_s = std::abs(real());
    const std::size_t trains = pick(4);
    for (std::size_t t = 0; t < trains; ++t) {
      TrainRow row;
      row.run_id = run_id;
      auto& n = row.numbers;
      n.id = static_cast<std::uint32_t>(trains - t);  // recorded out of order on purpose
      n.samples = u64();
      n.packets_sent = pick(100);
      n.packets_suppressed = u64();
      n.suppressed_ratio = real();
      n.packets_copies = pick(1000);
      n.packets_delivered = u64();
      n.packets_dropped = {u64(), pick(9), pick(9), u64()};
      n.attempts_under_attack = pick(50);
      n.min_inter_event_s = real();
      n.mean_inter_event_s = real();
      n.peak_abs_position_error_m = real();
      n.final_abs_position_error_m = real();
      n.peak_abs_velocity_error_mps = real();
      n.final_abs_velocity_error_mps = real();
      n.peak_abs_acceleration_demand_mps2 = real();
      n.min_spacing_m = real();
      n.detector.true_alarms = pick(3);
      n.detector.false_alarms = u64();
      n.detector.missed_detections = pick(3);
      for (std::size_t d = pick(4); d > 0; --d) n.detector.detection_delays_s.push_back(real());
      n.detector.flagged_time_s = real();
      r.trains.push_back(row);
    }
    for (std::size_t a = pick(3); a > 0; --a) {
      AttackRow row;
      row.run_id = run_id;
      row.index = static_cast<std::uint32_t>(a - 1);
      row.numbers.target = text();
      row.numbers.start_s = real();
      row.numbers.end_s = real();
      row.numbers.classification = text();
      row.numbers.cause = text();
      for (std::size_t c = pick(4); c > 0; --c) row.numbers.cut_off.push_back(static_cast<std::uint32_t>(pick(9)));
      row.numbers.packets_dropped = u64();
      r.attacks.push_back(row);
    }
    for (std::size_t p = pick(6); p > 0; --p) {
      PacketRow row;
      row.run_id = run_id;
      if (pick(2)) row.sender = static_cast<std::uint32_t>(pick(4));
      else row.link = text();
      row.kind = row.sender ? text() : "";
      row.cause = text();
      row.count = 1 + pick(1000);
      r.packets.push_back(row);
    }
    if (!run.golden_id.empty() && pick(2)) {
      GoldenRow g;
      g.golden_id = run.golden_id;
      g.seed = u64();
      g.status = static_cast<RunStatus>(pick(3));
      g.error = text();
      g.min_spacing_m = real();
      g.peak_abs_position_error_m = real();
      g.wall_time_s = std::abs(real());
      r.golden = g;
    }
    return r;
  }

 private:
  std::string golden_id() {
    static const std::vector<std::string> pool = {"g-a", "g-b", "g-ü", "g \"q\""};
    return pool[pick(pool.size())];
  }
  std::mt19937_64 rng_;
};

double finite_or_nan(double v) { return std::isfinite(v) ? v : kNaN; }

// What read_all must return for these results recorded in this order: the results_db.h
// orders, the first golden row of an id, non-finite numbers as NaN.
CampaignData expected(const CampaignIdentity& id, const std::vector<RunResult>& results) {
  CampaignData d;
  d.name = id.name;
  d.description = id.description;
  d.campaign_file = id.campaign_file;
  d.sha256 = id.sha256;
  d.columns = id.columns;
  d.planned_runs = id.planned_runs;
  std::map<std::string, GoldenRow> goldens;
  for (const auto& r : results) {
    d.runs.push_back(r.run);
    d.trains.insert(d.trains.end(), r.trains.begin(), r.trains.end());
    d.attacks.insert(d.attacks.end(), r.attacks.begin(), r.attacks.end());
    d.packets.insert(d.packets.end(), r.packets.begin(), r.packets.end());
    if (r.golden) goldens.emplace(r.golden->golden_id, *r.golden);
  }
  for (auto& [key, g] : goldens) d.goldens.push_back(g);
  std::sort(d.runs.begin(), d.runs.end(), [](auto& a, auto& b) { return a.run_id < b.run_id; });
  std::sort(d.trains.begin(), d.trains.end(), [](auto& a, auto& b) {
    return std::tie(a.run_id, a.numbers.id) < std::tie(b.run_id, b.numbers.id);
  });
  std::sort(d.attacks.begin(), d.attacks.end(),
            [](auto& a, auto& b) { return std::tie(a.run_id, a.index) < std::tie(b.run_id, b.index); });
  // sender NULLS LAST, as read_all orders them
  auto key = [](const PacketRow& p) {
    return std::make_tuple(p.run_id, !p.sender.has_value(), p.sender.value_or(0), p.kind, p.cause, p.link, p.count);
  };
  std::sort(d.packets.begin(), d.packets.end(), [&](const PacketRow& a, const PacketRow& b) { return key(a) < key(b); });
  for (auto& r : d.runs) {
    r.position_deviation_m = finite_or_nan(r.position_deviation_m);
    r.velocity_deviation_mps = finite_or_nan(r.velocity_deviation_mps);
    r.wall_time_s = finite_or_nan(r.wall_time_s);
  }
  for (auto& t : d.trains) {
    auto& n = t.numbers;
    for (double* v : {&n.suppressed_ratio, &n.min_inter_event_s, &n.mean_inter_event_s, &n.peak_abs_position_error_m,
                      &n.final_abs_position_error_m, &n.peak_abs_velocity_error_mps, &n.final_abs_velocity_error_mps,
                      &n.peak_abs_acceleration_demand_mps2, &n.min_spacing_m, &n.detector.flagged_time_s})
      *v = finite_or_nan(*v);
    for (double& v : n.detector.detection_delays_s) v = finite_or_nan(v);
  }
  for (auto& a : d.attacks) {
    a.numbers.start_s = finite_or_nan(a.numbers.start_s);
    a.numbers.end_s = finite_or_nan(a.numbers.end_s);
  }
  for (auto& g : d.goldens) {
    g.min_spacing_m = finite_or_nan(g.min_spacing_m);
    g.peak_abs_position_error_m = finite_or_nan(g.peak_abs_position_error_m);
    g.wall_time_s = finite_or_nan(g.wall_time_s);
  }
  return d;
}

// CampaignData as text, every field, doubles exactly (%a; NaN as "nan"): equal text, equal data,
// and a failing comparison shows where.
std::string dump(const CampaignData& d) {
  std::ostringstream o;
  auto real = [&](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%a", v);
    o << (std::isnan(v) ? "nan" : buf) << '|';
  };
  auto text = [&](const std::string& s) { o << '<' << s.size() << ':' << s << ">|"; };
  text(d.name), text(d.description), text(d.campaign_file), text(d.sha256);
  for (const auto& c : d.columns) text(c);
  o << d.planned_runs << "\n";
  for (const auto& r : d.runs) {
    o << "run " << r.run_id << '|' << r.point << '|' << r.sample << '|' << r.seed << '|';
    for (const auto& v : r.values) o << static_cast<int>(v.kind), text(v.text);
    o << to_string(r.status) << '|' << (r.outcome ? to_string(*r.outcome) : "-") << '|';
    text(r.error), text(r.severe_reason), text(r.golden_id);
    real(r.position_deviation_m), real(r.velocity_deviation_mps), real(r.wall_time_s);
    o << "\n";
  }
  for (const auto& t : d.trains) {
    const auto& n = t.numbers;
    o << "train " << t.run_id << '|' << n.id << '|' << n.samples << '|' << n.packets_sent << '|'
      << n.packets_suppressed << '|' << n.packets_copies << '|' << n.packets_delivered << '|'
      << n.packets_dropped.attack << '|' << n.packets_dropped.loss << '|' << n.packets_dropped.queue << '|'
      << n.packets_dropped.failure << '|' << n.attempts_under_attack << '|' << n.detector.true_alarms << '|'
      << n.detector.false_alarms << '|' << n.detector.missed_detections << '|';
    for (double v : {n.suppressed_ratio, n.min_inter_event_s, n.mean_inter_event_s, n.peak_abs_position_error_m,
                     n.final_abs_position_error_m, n.peak_abs_velocity_error_mps, n.final_abs_velocity_error_mps,
                     n.peak_abs_acceleration_demand_mps2, n.min_spacing_m, n.detector.flagged_time_s})
      real(v);
    o << '[';
    for (double v : n.detector.detection_delays_s) real(v);
    o << "]\n";
  }
  for (const auto& a : d.attacks) {
    o << "attack " << a.run_id << '|' << a.index << '|';
    text(a.numbers.target), real(a.numbers.start_s), real(a.numbers.end_s), text(a.numbers.classification),
        text(a.numbers.cause);
    for (auto c : a.numbers.cut_off) o << c << ',';
    o << '|' << a.numbers.packets_dropped << "\n";
  }
  for (const auto& p : d.packets) {
    o << "packet " << p.run_id << '|' << (p.sender ? std::to_string(*p.sender) : "-") << '|';
    text(p.kind), text(p.cause), text(p.link);
    o << p.count << "\n";
  }
  for (const auto& g : d.goldens) {
    o << "golden ";
    text(g.golden_id);
    o << g.seed << '|' << to_string(g.status) << '|';
    text(g.error), real(g.min_spacing_m), real(g.peak_abs_position_error_m), real(g.wall_time_s);
    o << "\n";
  }
  return o.str();
}

// A plain SQLite connection, to look at the file as other tools would.
struct RawDb {
  explicit RawDb(const std::string& path, int flags = SQLITE_OPEN_READONLY) {
    if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) ADD_FAILURE() << sqlite3_errmsg(db);
  }
  ~RawDb() { sqlite3_close_v2(db); }
  std::string text(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db);
      return "";
    }
    std::string out;
    if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0))
      out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
    return out;
  }
  long long number(const std::string& sql) const { return std::stoll(text(sql)); }
  sqlite3* db = nullptr;
};

std::vector<RunResult> record_random(ResultsDb& db, unsigned seed, std::size_t count, std::uint64_t first_id = 1) {
  Generator gen(seed);
  std::vector<RunResult> results;
  for (std::size_t k = 0; k < count; ++k) results.push_back(gen.result(first_id + (k * 7919) % count, 3));
  for (const auto& r : results) db.record(r);
  return results;
}

TEST_F(ResultsDbTest, ReadAllReturnsWhatWasRecorded) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::string file = path("c" + std::to_string(seed) + ".sqlite");
    auto db = ResultsDb::create_or_open(file, identity());
    const auto results = record_random(db, seed, 40);
    EXPECT_EQ(dump(db.read_all()), dump(expected(identity(), results)));
    std::set<std::uint64_t> ids;
    std::set<std::string> goldens;
    for (const auto& r : results) {
      ids.insert(r.run.run_id);
      if (r.golden) goldens.insert(r.golden->golden_id);
    }
    EXPECT_EQ(db.recorded_run_ids(), ids);
    EXPECT_EQ(db.recorded_golden_ids(), goldens);
  }
}

TEST_F(ResultsDbTest, ReopenAndReadOnlyOpenKeepEveryRow) {
  std::vector<RunResult> results;
  {
    auto db = ResultsDb::create_or_open(path(), identity());
    results = record_random(db, 11, 25);
  }
  // The writer has exited: its -wal and -shm files are gone, the read-only open must cope.
  EXPECT_FALSE(fs::exists(path() + "-wal"));
  const std::string want = dump(expected(identity(), results));
  {
    auto ro = ResultsDb::open_read_only(path());
    EXPECT_EQ(ro.identity().sha256, identity().sha256);
    EXPECT_EQ(ro.identity().columns, identity().columns);
    EXPECT_EQ(dump(ro.read_all()), want);
    Generator gen(5);
    EXPECT_THROW(ro.record(gen.result(999, 3)), std::logic_error);
  }
  auto id = identity();
  id.planned_runs = 55;  // the plan may grow (more replicates): allowed, and kept
  auto db = ResultsDb::create_or_open(path(), id);
  EXPECT_EQ(db.identity().planned_runs, 55u);
  auto data = db.read_all();
  EXPECT_EQ(data.planned_runs, 55u);
  data.planned_runs = identity().planned_runs;
  EXPECT_EQ(dump(data), want);
}

TEST_F(ResultsDbTest, WalJournalAndSchema) {
  {
    auto db = ResultsDb::create_or_open(path(), identity());
    record_random(db, 3, 5);
  }
  RawDb raw(path());
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw.text("SELECT value FROM meta WHERE key = 'schema_version'"), "1");
  EXPECT_EQ(raw.text("SELECT value FROM meta WHERE key = 'columns'"),
            R"(["attacks[0].end","amets.rho_max","odd \"key\""])");
  EXPECT_EQ(raw.text("SELECT value FROM meta WHERE key = 'planned_runs'"), "40");
  EXPECT_EQ(raw.text("SELECT value FROM meta WHERE key = 'railcosim_version'"), outputs::railcosim_version());
  EXPECT_EQ(raw.number("SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'odd \"key\"'"), 1);
  EXPECT_EQ(raw.number("SELECT count(*) FROM pragma_table_info('trains')"), 26);
}

// The SQL type is the value's kind (what the run read, run_plan.h swept_value), not a guess
// from the text: a number written 34.0 is the REAL 34, a quoted "34" the TEXT 34.
TEST_F(ResultsDbTest, SweptValuesAreStoredAsTheirKindAndReadBackExactly) {
  auto id = identity();
  id.columns = {"attacks[0].end"};
  using K = SweptValue::Kind;
  const std::vector<SweptValue> values = {{K::integer, "32"}, {K::real, "40.5"}, {K::text, "1.50"}, {K::integer, "7"},
                                          {K::text, "abc"},   {K::real, "-0"},   {K::real, "1e+20"}, {K::real, "0.1"},
                                          {K::real, "34"},    {K::text, "34"},   {K::integer, "-9223372036854775808"}};
  {
    auto db = ResultsDb::create_or_open(path(), id);
    for (std::size_t k = 0; k < values.size(); ++k) {
      RunResult r;
      r.run.run_id = k + 1;
      r.run.values = {values[k]};
      db.record(r);
    }
    const auto data = db.read_all();
    ASSERT_EQ(data.runs.size(), values.size());
    for (std::size_t k = 0; k < values.size(); ++k) EXPECT_EQ(data.runs[k].values[0], values[k]) << k;
  }
  RawDb raw(path());
  EXPECT_EQ(raw.text("SELECT group_concat(typeof(\"attacks[0].end\"), ',') FROM (SELECT * FROM runs ORDER BY run_id)"),
            "integer,real,text,integer,text,real,real,real,real,text,integer");
  EXPECT_EQ(raw.text("SELECT value FROM meta WHERE key = 'value_text'"), "typed");
  // 32, 40.5, 1e+20, 34 (and not the texts "1.50", "abc", "34": SQLite orders every text above every number)
  EXPECT_EQ(raw.number("SELECT count(*) FROM runs WHERE \"attacks[0].end\" > 31 AND typeof(\"attacks[0].end\") <> 'text'"),
            4);
  EXPECT_EQ(raw.number("SELECT count(*) FROM runs WHERE \"attacks[0].end\" = 34"), 1);
  EXPECT_EQ(raw.number("SELECT count(*) FROM runs WHERE \"attacks[0].end\" = '34'"), 1);
}

TEST_F(ResultsDbTest, ANumberNotInItsCanonicalFormIsNotRecorded) {
  auto id = identity();
  id.columns = {"attacks[0].end"};
  auto db = ResultsDb::create_or_open(path(), id);
  using K = SweptValue::Kind;
  for (const SweptValue& v : {SweptValue{K::integer, "007"}, SweptValue{K::integer, "34.0"}, SweptValue{K::real, "34.0"},
                              SweptValue{K::real, "nan"}, SweptValue{K::real, "0.10"}}) {
    RunResult r;
    r.run.run_id = 1;
    r.run.values = {v};
    EXPECT_THROW(db.record(r), std::logic_error) << v.text;
  }
  EXPECT_TRUE(db.recorded_run_ids().empty());
}

TEST_F(ResultsDbTest, AnotherCampaignIsRefusedWithWhatToDo) {
  { ResultsDb::create_or_open(path(), identity()); }
  auto changed = identity();
  changed.sha256 = "b" + std::string(63, 'c');
  try {
    ResultsDb::create_or_open(path(), changed);
    FAIL() << "no CampaignMismatchError";
  } catch (const CampaignMismatchError& e) {
    EXPECT_EQ(std::string(e.what()),
              path() + " holds results of campaign 'dos' (sha256 aaaaaaaaaaaa…) but campaigns/dos.yaml is now "
                       "bccccccccccc…: the campaign file (or its base scenario) changed; use another --out, or "
                       "delete " + dir_.string() + " to start again");
  }
  auto other_columns = identity();
  other_columns.columns = {"amets.rho_max"};
  try {
    ResultsDb::create_or_open(path(), other_columns);
    FAIL() << "no CampaignMismatchError";
  } catch (const CampaignMismatchError& e) {
    EXPECT_EQ(std::string(e.what()),
              path() + " holds results of campaign 'dos' swept over [attacks[0].end, amets.rho_max, odd \"key\"] "
                       "but campaigns/dos.yaml now sweeps [amets.rho_max]; use another --out, or delete " +
                  dir_.string() + " to start again");
  }
  EXPECT_NO_THROW(ResultsDb::create_or_open(path(), identity()));
}

TEST_F(ResultsDbTest, NotACampaignDatabaseIsRefused) {
  const std::string junk = "this is not a database, just text that is long enough to have a header..";
  std::ofstream(path("junk.sqlite")) << junk;
  EXPECT_THROW(ResultsDb::create_or_open(path("junk.sqlite"), identity()), NotACampaignDatabaseError);
  EXPECT_THROW(ResultsDb::open_read_only(path("junk.sqlite")), NotACampaignDatabaseError);
  std::ifstream in(path("junk.sqlite"));
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), junk);  // left as it was
  {
    RawDb raw(path("other.sqlite"), SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    sqlite3_exec(raw.db, "CREATE TABLE t(x)", nullptr, nullptr, nullptr);
  }
  try {
    ResultsDb::create_or_open(path("other.sqlite"), identity());
    FAIL() << "opened";
  } catch (const NotACampaignDatabaseError& e) {
    EXPECT_EQ(std::string(e.what()),
              path("other.sqlite") + ": error: not a campaign database, or a damaged one (it has no meta table)");
  }
  EXPECT_THROW(ResultsDb::open_read_only(path("other.sqlite")), NotACampaignDatabaseError);
  EXPECT_THROW(ResultsDb::open_read_only(path("missing.sqlite")), std::runtime_error);
  EXPECT_FALSE(fs::exists(path("missing.sqlite")));
  // A value form this railcosim does not know (a newer one's folder) is refused the same way
  // (it was a plain runtime_error: exit 1 instead of the documented 3 or 2).
  { ResultsDb::create_or_open(path("newer.sqlite"), identity()); }
  {
    RawDb raw(path("newer.sqlite"), SQLITE_OPEN_READWRITE);
    sqlite3_exec(raw.db, "UPDATE meta SET value = 'json' WHERE key = 'value_text'", nullptr, nullptr, nullptr);
  }
  EXPECT_THROW(ResultsDb::open_read_only(path("newer.sqlite")), NotACampaignDatabaseError);
}

TEST_F(ResultsDbTest, ASweptPathNamedLikeARunsColumnIsRefused) {
  auto id = identity();
  id.columns = {"Seed"};  // SQLite identifiers ignore case
  EXPECT_THROW(ResultsDb::create_or_open(path(), id), std::invalid_argument);
  RawDb raw(path());
  EXPECT_EQ(raw.number("SELECT count(*) FROM sqlite_master"), 0);  // nothing half-created
}

TEST_F(ResultsDbTest, ARunIsNeverRecordedTwice) {
  auto db = ResultsDb::create_or_open(path(), identity());
  const auto results = record_random(db, 21, 6);
  const std::string before = dump(db.read_all());
  Generator gen(99);
  RunResult again = gen.result(results[2].run.run_id, 3);
  EXPECT_THROW(db.record(again), std::logic_error);
  EXPECT_THROW(db.record(results[2]), std::logic_error);
  EXPECT_EQ(dump(db.read_all()), before);
  // Rows that do not fit the database are refused before anything is written.
  RunResult bad = gen.result(100, 2);
  EXPECT_THROW(db.record(bad), std::logic_error);
  RunResult foreign = gen.result(101, 3);
  foreign.trains.push_back(TrainRow{7, {}});
  EXPECT_THROW(db.record(foreign), std::logic_error);
  EXPECT_EQ(dump(db.read_all()), before);
}

TEST_F(ResultsDbTest, AFailedTransactionLeavesNothingOfItsRun) {
  auto db = ResultsDb::create_or_open(path(), identity());
  const auto results = record_random(db, 31, 5);
  const std::string before = dump(db.read_all());
  Generator gen(7);
  RunResult r = gen.result(50, 3);
  r.attacks.push_back(AttackRow{50, 0, {}});
  r.packets.push_back(PacketRow{50, 1, "state", "delivered", "", 3});
  r.golden = GoldenRow{"g-new", 1, RunStatus::completed, "", 1.0, 2.0, 0.5};
  r.trains.push_back(TrainRow{50, {}});
  r.trains.push_back(TrainRow{50, {}});  // train 0 twice: the PRIMARY KEY fails midway
  EXPECT_THROW(db.record(r), std::runtime_error);
  EXPECT_EQ(dump(db.read_all()), before);
  EXPECT_EQ(db.recorded_run_ids().count(50), 0u);
  EXPECT_EQ(db.recorded_golden_ids().count("g-new"), 0u);
  // The connection and its cached statements are usable afterwards.
  r.trains.pop_back();
  r.attacks.clear();
  db.record(r);
  auto all = results;
  all.push_back(r);
  EXPECT_EQ(dump(db.read_all()), dump(expected(identity(), all)));
}

// A child records runs until it is killed (SIGKILL: no destructor, no close); every run the
// database then holds is complete, and every run the child reported done is there.
TEST_F(ResultsDbTest, AKilledWriterLeavesOnlyWholeRuns) {
  constexpr std::size_t kTrains = 4, kAttacks = 2, kPackets = 30;
  auto make = [&](std::uint64_t run_id) {
    Generator gen(static_cast<unsigned>(run_id));
    RunResult r = gen.result(run_id, 3);
    r.trains.clear(), r.attacks.clear(), r.packets.clear();
    for (std::uint32_t t = 1; t <= kTrains; ++t) r.trains.push_back(TrainRow{run_id, {}}), r.trains.back().numbers.id = t;
    for (std::uint32_t a = 0; a < kAttacks; ++a) r.attacks.push_back(AttackRow{run_id, a, {}});
    for (std::size_t p = 0; p < kPackets; ++p)
      r.packets.push_back(PacketRow{run_id, std::nullopt, "", "attack", "link " + std::to_string(p), p + 1});
    return r;
  };
  std::mt19937 rng(5);
  std::size_t acknowledged = 0;
  for (int round = 0; round < 5; ++round) {
    int pipe_fd[2];
    ASSERT_EQ(pipe(pipe_fd), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(pipe_fd[0]);
      try {
        auto db = ResultsDb::create_or_open(path(), identity());
        const auto ids = db.recorded_run_ids();
        for (std::uint64_t id = ids.empty() ? 1 : *ids.rbegin() + 1;; ++id) {
          db.record(make(id));
          if (write(pipe_fd[1], "x", 1) != 1) _exit(3);
        }
      } catch (...) {
        _exit(2);
      }
    }
    close(pipe_fd[1]);
    char c;
    const std::size_t wait_for = 3 + rng() % 20;
    for (std::size_t n = 0; n < wait_for; ++n) ASSERT_EQ(read(pipe_fd[0], &c, 1), 1);
    acknowledged += wait_for;
    usleep(rng() % 3000);
    kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child ended by itself: " << status;
    while (read(pipe_fd[0], &c, 1) == 1) ++acknowledged;  // reports written before the kill
    close(pipe_fd[0]);

    {
      RawDb raw(path(), SQLITE_OPEN_READWRITE);
      EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
    }
    auto db = ResultsDb::create_or_open(path(), identity());
    const auto data = db.read_all();
    ASSERT_GE(data.runs.size(), acknowledged);
    acknowledged = data.runs.size();  // the next child goes on from there
    EXPECT_EQ(data.runs.back().run_id, data.runs.size());  // 1..n, no gap
    EXPECT_EQ(data.trains.size(), kTrains * data.runs.size());
    EXPECT_EQ(data.attacks.size(), kAttacks * data.runs.size());
    EXPECT_EQ(data.packets.size(), kPackets * data.runs.size());
    std::map<std::uint64_t, std::size_t> trains_of;
    for (const auto& t : data.trains) ++trains_of[t.run_id];
    for (const auto& r : data.runs) EXPECT_EQ(trains_of[r.run_id], kTrains) << "run " << r.run_id;
  }
}

// Shards of one campaign: disjoint runs, one run in two shards (same results, another wall
// time), goldens shared.
struct Shards {
  std::vector<RunResult> all;  // as one database would have recorded them
  std::vector<std::vector<RunResult>> shards;
};

Shards make_shards() {
  Generator gen(77);
  Shards s;
  std::map<std::string, GoldenRow> goldens;  // a golden id names one result (only its wall time varies)
  for (std::uint64_t id = 1; id <= 30; ++id) {
    s.all.push_back(gen.result(id, 3));
    if (auto& g = s.all.back().golden) {
      const double wall = g->wall_time_s;
      g = goldens.emplace(g->golden_id, *g).first->second;
      g->wall_time_s = wall;
    }
  }
  s.shards.resize(3);
  for (const auto& r : s.all) s.shards[r.run.run_id % 3].push_back(r);
  RunResult twice = s.all[4];  // run 5 is in shard 2; shard 0 ran it again
  twice.run.wall_time_s += 1.0;
  s.shards[0].push_back(twice);
  return s;
}

TEST_F(ResultsDbTest, MergeOfShardsEqualsOneDatabase) {
  const Shards s = make_shards();
  std::vector<std::string> inputs;
  for (std::size_t k = 0; k < s.shards.size(); ++k) {
    inputs.push_back(path("shard" + std::to_string(k) + ".sqlite"));
    auto id = identity();
    id.planned_runs = 10 + k;
    auto db = ResultsDb::create_or_open(inputs.back(), id);
    for (const auto& r : s.shards[k]) db.record(r);
  }
  {
    auto one = ResultsDb::create_or_open(path("one.sqlite"), identity());
    // Shard 2 (run 5's first copy) is merged before shard 0's copy: the merge keeps the first.
    std::reverse(inputs.begin(), inputs.end());
    for (const auto& input : inputs)
      for (const auto& r : s.shards[static_cast<std::size_t>(input[input.size() - 8] - '0')])
        if (!one.recorded_run_ids().count(r.run.run_id)) one.record(r);
  }
  merge_databases(path("merged.sqlite"), inputs);
  EXPECT_FALSE(fs::exists(path("merged.sqlite.tmp")));
  auto merged = ResultsDb::open_read_only(path("merged.sqlite")).read_all();
  EXPECT_EQ(merged.planned_runs, 12u);  // the largest plan
  merged.planned_runs = identity().planned_runs;
  EXPECT_EQ(dump(merged), dump(ResultsDb::open_read_only(path("one.sqlite")).read_all()));
  EXPECT_EQ(merged.runs.size(), 30u);
  {
    RawDb raw(path("merged.sqlite"));
    EXPECT_EQ(raw.text("PRAGMA integrity_check"), "ok");
  }
  // The merged file is a campaign database like any other: a resume can append to it.
  auto reopened = ResultsDb::create_or_open(path("merged.sqlite"), identity());
  Generator gen(1);
  reopened.record(gen.result(31, 3));
  EXPECT_EQ(reopened.recorded_run_ids().size(), 31u);
  // OUT must be new.
  EXPECT_THROW(merge_databases(path("merged.sqlite"), inputs), std::runtime_error);
}

TEST_F(ResultsDbTest, MergeRefusesAnotherCampaign) {
  { ResultsDb::create_or_open(path("a.sqlite"), identity()); }
  auto other = identity();
  other.sha256 = std::string(64, 'f');
  other.name = "other";
  { ResultsDb::create_or_open(path("b.sqlite"), other); }
  try {
    merge_databases(path("out.sqlite"), {path("a.sqlite"), path("b.sqlite")});
    FAIL() << "merged";
  } catch (const CampaignMismatchError& e) {
    EXPECT_EQ(std::string(e.what()),
              path("b.sqlite") + " holds results of campaign 'other' (sha256 ffffffffffff…, columns "
                                 "[attacks[0].end, amets.rho_max, odd \"key\"]) but " + path("a.sqlite") +
                  " holds 'dos' (sha256 aaaaaaaaaaaa…, columns [attacks[0].end, amets.rho_max, odd \"key\"]): "
                  "merge only the shards of one campaign");
  }
  EXPECT_FALSE(fs::exists(path("out.sqlite")));
  EXPECT_FALSE(fs::exists(path("out.sqlite.tmp")));
}

TEST_F(ResultsDbTest, MergeRefusesARunWithTwoDifferentResults) {
  Generator gen(8);
  RunResult r = gen.result(3, 3);
  r.run.values[0] = {SweptValue::Kind::integer, "34"};
  for (int variant = 0; variant < 4; ++variant) {
    SCOPED_TRACE("variant " + std::to_string(variant));
    RunResult changed = r;
    if (variant == 0) changed.run.values[1] = {SweptValue::Kind::text, r.run.values[1].text + "x"};  // a runs field
    if (variant == 1) changed.trains.push_back(TrainRow{3, {}});           // a train row more
    if (variant == 2) changed.packets.push_back(PacketRow{3, 2, "k", "loss", "", 1});  // a packet row more
    if (variant == 3) changed.run.values[0] = {SweptValue::Kind::text, "34"};  // the same text, not a number
    const std::string a = path("a" + std::to_string(variant) + ".sqlite");
    const std::string b = path("b" + std::to_string(variant) + ".sqlite");
    ResultsDb::create_or_open(a, identity()).record(r);
    ResultsDb::create_or_open(b, identity()).record(changed);
    try {
      merge_databases(path("out.sqlite"), {a, b});
      FAIL() << "merged";
    } catch (const CampaignMismatchError&) {
      FAIL() << "not a mismatch of campaigns";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "run 3 is in " + a + " and in " + b +
                                           " with different results: the shards did not run the same campaign the "
                                           "same way (compare their railcosim_version); they cannot be merged");
    }
    EXPECT_FALSE(fs::exists(path("out.sqlite")));
    EXPECT_FALSE(fs::exists(path("out.sqlite.tmp")));
  }
}

TEST_F(ResultsDbTest, MergeRefusesAGoldenRunWithTwoDifferentResults) {
  Generator gen(9);
  RunResult r1 = gen.result(1, 3), r2 = gen.result(2, 3);
  r1.golden = GoldenRow{"g", 5, RunStatus::completed, "", 10.0, 0.5, 1.0};
  r2.golden = GoldenRow{"g", 5, RunStatus::completed, "", 10.0, 0.5, 2.0};  // only the wall time differs: fine
  ResultsDb::create_or_open(path("a.sqlite"), identity()).record(r1);
  ResultsDb::create_or_open(path("b.sqlite"), identity()).record(r2);
  EXPECT_NO_THROW(merge_databases(path("ok.sqlite"), {path("a.sqlite"), path("b.sqlite")}));
  RunResult r3 = gen.result(3, 3);
  r3.golden = r2.golden;
  r3.golden->min_spacing_m = 11.0;
  ResultsDb::create_or_open(path("c.sqlite"), identity()).record(r3);
  try {
    merge_databases(path("out.sqlite"), {path("a.sqlite"), path("c.sqlite")});
    FAIL() << "merged";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "golden run g is in " + path("a.sqlite") + " and in " + path("c.sqlite") +
                                         " with different results: they cannot be merged");
  }
  EXPECT_FALSE(fs::exists(path("out.sqlite")));
}

// `railcosim report` while the campaign runs: a read-only reader sees every committed run.
TEST_F(ResultsDbTest, AReaderSeesCommittedRunsWhileTheWriterGoesOn) {
  auto writer = ResultsDb::create_or_open(path(), identity());
  Generator gen(4);
  std::vector<RunResult> results = {gen.result(1, 3), gen.result(2, 3)};
  for (const auto& r : results) writer.record(r);
  auto reader = ResultsDb::open_read_only(path());
  EXPECT_EQ(dump(reader.read_all()), dump(expected(identity(), results)));
  results.push_back(gen.result(3, 3));
  writer.record(results.back());
  EXPECT_EQ(dump(reader.read_all()), dump(expected(identity(), results)));
  EXPECT_EQ(reader.recorded_run_ids(), (std::set<std::uint64_t>{1, 2, 3}));
}

// The thread pool's workers record their runs through one ResultsDb.
TEST_F(ResultsDbTest, RecordFromSeveralThreads) {
  auto db = ResultsDb::create_or_open(path(), identity());
  constexpr int kThreads = 4, kPerThread = 15;
  std::vector<std::vector<RunResult>> per_thread(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    Generator gen(static_cast<unsigned>(100 + t));
    for (int k = 0; k < kPerThread; ++k) {
      per_thread[t].push_back(gen.result(static_cast<std::uint64_t>(1 + k * kThreads + t), 3));
      per_thread[t].back().golden.reset();  // goldens of one id would race for "first"
    }
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (const auto& r : per_thread[t]) db.record(r);
    });
  for (auto& th : threads) th.join();
  std::vector<RunResult> all;
  for (const auto& v : per_thread) all.insert(all.end(), v.begin(), v.end());
  EXPECT_EQ(dump(db.read_all()), dump(expected(identity(), all)));
}

TEST_F(ResultsDbTest, RunsCsvJoinsRunsAndTrains) {
  auto id = identity();
  id.columns = {"attacks[0].end", "note"};
  RunResult one;
  one.run = RunRow{1, 2, 0, 7, {{SweptValue::Kind::integer, "32"}, {SweptValue::Kind::text, "a,\"b\""}}, RunStatus::completed, "", OutcomeClass::severe, "spacing,diverged",
                   "g1", 1.5, kNaN, 0.25};
  TrainRow t1{1, {}};
  auto& n = t1.numbers;
  n.id = 1;
  n.samples = 100, n.packets_sent = 40, n.packets_suppressed = 60, n.suppressed_ratio = 0.6;
  n.packets_copies = 80, n.packets_delivered = 70, n.packets_dropped.attack = 10, n.attempts_under_attack = 5;
  n.min_inter_event_s = 0.1, n.mean_inter_event_s = 0.25, n.peak_abs_position_error_m = 1.5;
  n.final_abs_position_error_m = 0.01, n.peak_abs_velocity_error_mps = 0.3, n.peak_abs_acceleration_demand_mps2 = 0.7;
  n.min_spacing_m = 480.5, n.detector.true_alarms = 1, n.detector.detection_delays_s = {0.5, 1.25};
  n.detector.flagged_time_s = 3;
  TrainRow t2{1, {}};
  t2.numbers.id = 2;
  t2.numbers.min_spacing_m = kNaN;
  one.trains = {t2, t1};
  RunResult two;
  two.run = RunRow{2, 3, 1, ~0ULL, {{SweptValue::Kind::real, "0.2"}, {SweptValue::Kind::text, ""}}, RunStatus::failed, "bad\nvalue", std::nullopt, "", "", kNaN, kNaN, 0.5};
  {
    auto db = ResultsDb::create_or_open(path(), id);
    db.record(two);
    db.record(one);
    write_runs_csv(db.read_all(), path("runs.csv"));
  }
  EXPECT_FALSE(fs::exists(path("runs.csv.tmp")));
  std::ifstream in(path("runs.csv"), std::ios::binary);
  const std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string expected_csv =
      "run_id,point,sample,seed,attacks[0].end,note,status,error,outcome,severe_reason,golden_id,"
      "position_deviation_m,velocity_deviation_mps,wall_time_s,train,samples,packets_sent,packets_suppressed,"
      "suppressed_ratio,packets_copies,packets_delivered,dropped_attack,dropped_loss,dropped_queue,dropped_failure,"
      "attempts_under_attack,min_inter_event_s,mean_inter_event_s,peak_abs_position_error_m,"
      "final_abs_position_error_m,peak_abs_velocity_error_mps,final_abs_velocity_error_mps,"
      "peak_abs_acceleration_demand_mps2,min_spacing_m,true_alarms,false_alarms,missed_detections,"
      "detection_delays_s,flagged_time_s\n"
      "1,2,0,7,32,\"a,\"\"b\"\"\",completed,,severe,\"spacing,diverged\",g1,1.5,,0.25,"
      "1,100,40,60,0.6,80,70,10,0,0,0,5,0.1,0.25,1.5,0.01,0.3,0,0.7,480.5,1,0,0,\"[0.5,1.25]\",3\n"
      "1,2,0,7,32,\"a,\"\"b\"\"\",completed,,severe,\"spacing,diverged\",g1,1.5,,0.25,"
      "2,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,,0,0,0,[],0\n"
      "2,3,1,18446744073709551615,0.2,,failed,\"bad\nvalue\",,,,,,0.5,,,,,,,,,,,,,,,,,,,,,,,,,\n";
  EXPECT_EQ(csv, expected_csv);
}

// runs.csv is a kept file like the others: a write that fails (here the file size limit, EFBIG,
// as on a full disk) is an outputs::WriteError naming the file and why; nothing half-written is
// left and the runs.csv before stays. In a fork()ed child, so that the limit stays there.
TEST_F(ResultsDbTest, RunsCsvThatCannotBeWrittenIsAWriteErrorAndLeavesTheOldFile) {
  CampaignData data;
  data.columns = {"attacks[0].end"};
  for (std::uint64_t id = 1; id <= 200; ++id) {
    RunRow r{id, 0, 0, id, {{SweptValue::Kind::integer, "32"}}, RunStatus::failed, std::string(100, 'x'), std::nullopt, "", "", kNaN, kNaN, 0.5};
    data.runs.push_back(r);
  }
  std::ofstream(path("runs.csv"), std::ios::binary) << "the runs.csv before\n";
  const int status = with_file_size_limit(4096, [&] { write_runs_csv(data, path("runs.csv")); }, path("message"));
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  std::ifstream in(path("message"));
  const std::string message((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(WEXITSTATUS(status), 10) << "not a WriteError: " << message;
  EXPECT_EQ(message, "cannot write " + path("runs.csv.tmp") + ": " + std::strerror(EFBIG));
  EXPECT_FALSE(fs::exists(path("runs.csv.tmp")));
  std::ifstream old(path("runs.csv"), std::ios::binary);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(old)), {}), "the runs.csv before\n");
}

// The database is written like a kept file: a write SQLite cannot do (the file size limit, as on
// a full disk) is an outputs::WriteError "cannot write PATH: REASON" with the system's reason,
// which the campaign turns into its "stopped with R of T runs recorded" message. It was a plain
// error saying `"COMMIT": disk I/O error`. Every run committed before stays readable.
TEST_F(ResultsDbTest, ADatabaseWriteThatFailsIsAWriteErrorWithTheReason) {
  const std::string file = path("full.sqlite");
  { auto db = ResultsDb::create_or_open(file, identity()); }
  const int status = with_file_size_limit(64 * 1024, [&] {
    auto db = ResultsDb::create_or_open(file, identity());
    record_random(db, 5, 2000);
  }, path("message"));
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  std::ifstream in(path("message"));
  const std::string message((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(WEXITSTATUS(status), 10) << "not a WriteError: " << message;
  EXPECT_EQ(message.rfind("cannot write " + file, 0), 0u) << message;
  EXPECT_NE(message.find(std::strerror(EFBIG)), std::string::npos) << message;
  const auto db = ResultsDb::open_read_only(file);
  EXPECT_GT(db.recorded_run_ids().size(), 0u);
  EXPECT_LT(db.recorded_run_ids().size(), 2000u);
}

}  // namespace
}  // namespace railcosim::campaigns
