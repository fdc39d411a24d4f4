#pragma once
// What a campaign records of one run, as plain rows: the database stores them
// (campaigns/results_db.h), the statistics and the report read them (campaigns/statistics.h).
// Every field but wall_time_s is a deterministic function of (campaign, run): the same at any
// thread count, under MPI, in shards and after a resume.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "outputs/run_record.h"

namespace railcosim::campaigns {

// completed: ran to the end; diverged: the fleet stopped (a position error beyond the limit, or a
// follower's state became non-finite);
// failed: the point was refused (validation) or the run threw (error holds the message).
enum class RunStatus { completed, diverged, failed };
const char* to_string(RunStatus status);

// ComFASE's classes made explicit for trains (rule in campaigns/outcome.h, docs/campaigns.md).
enum class OutcomeClass { non_effective, negligible, benign, severe };
const char* to_string(OutcomeClass outcome);
inline constexpr OutcomeClass kOutcomeClasses[] = {OutcomeClass::non_effective, OutcomeClass::negligible,
                                                   OutcomeClass::benign, OutcomeClass::severe};

// A swept value as a run read it, and as the database stores it (docs/campaigns.md, runs): a
// plain scalar that the scenario reads as a number (scenarios::scalar_number: 34, 34.0, 3.5e1)
// is a number, an INTEGER when written as a whole number in int64 (34, 007), else a REAL (34.0,
// 1e2: the double the run read); anything else is a text: a quoted or word scalar its text
// without quotes ("34" is the text 34, "radio:1" is radio:1), a whole entry or list its flow YAML.
struct SweptValue {
  enum class Kind { text, integer, real };
  Kind kind = Kind::text;
  // integer: std::to_string of the number; real: shortest_decimal of it; text: as above. The one
  // form every value is written and compared in. Zero's sign survives only in a real: -0.0 is
  // the real "-0" (kept in the database too: swept columns have no type affinity), but the text
  // -0, a whole number, is the integer "0", and so is a Monte-Carlo draw of -0.0 (its scenario
  // text is shortest_decimal's "-0").
  std::string text;
  friend bool operator==(const SweptValue&, const SweptValue&) = default;
};

struct RunRow {
  std::uint64_t run_id = 0;
  std::uint32_t point = 0, sample = 0;
  std::uint64_t seed = 0;
  std::vector<SweptValue> values;   // one per RunPlan::columns entry
  RunStatus status = RunStatus::failed;
  std::string error;                // failed: the message; diverged: "diverged at 45.3 s", + " (the
                                    // state of train 2 became non-finite)" if so
  std::optional<OutcomeClass> outcome;  // unset when failed (or its golden run failed)
  std::string severe_reason;        // severe: spacing | diverged | missed_detection (comma-separated)
  std::string golden_id;            // the golden run compared with; empty when none
  // max over followers and recorded instants of |attacked - golden|; NaN when not compared
  double position_deviation_m = std::numeric_limits<double>::quiet_NaN();
  double velocity_deviation_mps = std::numeric_limits<double>::quiet_NaN();
  double wall_time_s = 0.0;         // not deterministic
};

// The run's followers (outputs::TrainNumbers: every per-train number of summary.json).
struct TrainRow {
  std::uint64_t run_id = 0;
  outputs::TrainNumbers numbers;
};

struct AttackRow {
  std::uint64_t run_id = 0;
  std::uint32_t index = 0;  // 0-based, the run record's order
  outputs::AttackNumbers numbers;
};

// One cell of the run's packet accounting. Two views, as in summary.json's `packets`:
//   by sender: sender (0 = leader) and kind set, link empty; cause delivered | attack | loss |
//              queue | failure | in_flight;
//   by link:   sender unset, kind empty, link set; cause attack | loss | queue | failure.
// Only non-zero counts are rows. Each view's drops sum to the run's dropped copies.
struct PacketRow {
  std::uint64_t run_id = 0;
  std::optional<std::uint32_t> sender;
  std::string kind;
  std::string cause;
  std::string link;
  std::uint64_t count = 0;
};

// A golden run: the run's scenario with its attacks removed (same seed). golden_id is the hex
// SHA-256 of that scenario's resolved YAML and the seed, so equal scenarios share one.
struct GoldenRow {
  std::string golden_id;
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::failed;
  std::string error;
  double min_spacing_m = std::numeric_limits<double>::quiet_NaN();
  double peak_abs_position_error_m = std::numeric_limits<double>::quiet_NaN();
  double wall_time_s = 0.0;
};

// Everything one run adds to the database, written in one transaction.
struct RunResult {
  RunRow run;
  std::vector<TrainRow> trains;
  std::vector<AttackRow> attacks;
  std::vector<PacketRow> packets;
  std::optional<GoldenRow> golden;  // recorded with the run unless the database has it already
};

// The shortest decimal text that reads back as the same double (std::to_chars without a
// format): database values, drawn Monte-Carlo values and messages all print numbers so.
std::string shortest_decimal(double v);

// The packet rows of one run from its summary.json-style `packets` section (outputs/packet_accounting.h).
std::vector<PacketRow> packet_rows(std::uint64_t run_id, const std::optional<outputs::PacketAccounting>& packets);

// A whole campaign as read back from its database (rows ordered by run_id, then train / index).
struct CampaignData {
  std::string name, description, campaign_file, sha256;
  std::vector<std::string> columns;   // swept key paths
  // The grid and zip key paths (the columns that define points); unset in a database written
  // before they were recorded.
  std::optional<std::vector<std::string>> point_columns;
  std::uint64_t planned_runs = 0;
  std::vector<RunRow> runs;
  std::vector<TrainRow> trains;
  std::vector<AttackRow> attacks;
  std::vector<PacketRow> packets;
  std::vector<GoldenRow> goldens;     // ordered by golden_id
};

}  // namespace railcosim::campaigns
