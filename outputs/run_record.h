#pragma once
// A run as a value. outputs::run_scenario() returns a RunRecord; summary.json is its JSON form
// (to_json, every key in docs/outputs.md), the report is rendered from it, and a campaign keeps
// one per run. It holds numbers only: no reference into the Simulation that produced it.
//
// Built in two steps: make_run_record() reads a finished Simulation (outcome, per-train and
// leader numbers, attack intervals, condition (31), gains and their Theorem 1 check, the network
// and the timeline in words, provenance, warnings); run_scenario()
// then fills in the folder and the files it wrote. `railcosim report DIR` reads one back with
// run_record_from_json().
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "outputs/packet_accounting.h"

namespace railcosim::scenarios {
class GainCache;
class Simulation;
}

namespace railcosim::outputs {

// Version of this build: `git describe --always --dirty` of the source tree when it was built,
// or the project version outside a git checkout (outputs/version.cmake).
const char* railcosim_version();

enum class Outcome { completed, diverged };
const char* to_string(Outcome outcome);

// Something a reader of the results must know although the run exited 0.
struct Warning {
  std::string code;     // stable identifier: diverged, condition31_violated, queue_drops, packet_accounting
  std::string message;  // one sentence
};

struct Provenance {
  std::string railcosim_version;
  std::vector<std::string> command_line;  // argv as given to the CLI (empty from the library)
  std::uint64_t seed = 0;
  std::string scenario;         // path as given
  std::string scenario_name;
  std::string scenario_sha256;  // of the file and its base: chain
  std::string scenario_description;  // `description` of the scenario (may be empty)
};

struct DetectorNumbers {
  std::uint64_t true_alarms = 0, false_alarms = 0, missed_detections = 0;
  std::vector<double> detection_delays_s;
  double flagged_time_s = 0.0;
};

// One follower: the numbers summary.json's trains[] has.
struct TrainNumbers {
  std::uint32_t id = 0;
  std::uint64_t samples = 0, packets_sent = 0, packets_suppressed = 0;
  double suppressed_ratio = 0.0;
  std::uint64_t packets_copies = 0;  // copies of its messages (one per listener)
  std::uint64_t packets_delivered = 0;
  DropCounts packets_dropped;
  std::uint64_t attempts_under_attack = 0;  // periodic attempts (14) while β = 1 (condition 31)
  std::uint64_t attempts_sample_missing = 0;  // periodic attempts while β = 0: a source sample missing
  std::uint64_t heartbeats = 0;  // network model: sent because nothing was sent for follower_heartbeat
  double min_inter_event_s = 0.0, mean_inter_event_s = 0.0;
  double peak_abs_position_error_m = 0.0, final_abs_position_error_m = 0.0;
  double peak_abs_velocity_error_mps = 0.0, final_abs_velocity_error_mps = 0.0;
  double peak_abs_acceleration_demand_mps2 = 0.0;
  double min_spacing_m = 0.0;
  DetectorNumbers detector;
};

// Train 0: what it sent and what became of the copies.
struct LeaderNumbers {
  std::uint64_t packets_sent = 0;         // state broadcasts
  std::uint64_t identification_sent = 0;  // identification emissions and relays (all trains)
  std::uint64_t packets_copies = 0, packets_delivered = 0;
  DropCounts packets_dropped;
};

struct AttackNumbers {
  std::string target;
  double start_s = 0.0, end_s = 0.0;
  std::string classification;  // interruption | maintenance | jamming
  std::string cause;           // attack | failure
  std::vector<std::uint32_t> cut_off;
  std::uint64_t packets_dropped = 0;
};

// Copies dropped on one network link, by cause ("(none)": drops attributed to no link).
struct LinkDrops {
  std::string link;
  DropCounts dropped;
};

// Condition (31): attempts under attack per second against (ε − σ)/((ε + Λ) ϑ). With platoons
// each platoon is judged on its own followers against its own ϑ (amets.attack_period; the lmi
// scalars are shared); RunRecord::condition31 is then the platoon furthest from its bound.
struct Condition31 {
  std::uint64_t max_attempts = 0;
  double rate_per_s = 0.0, bound_per_s = 0.0;
  bool holds = true;
};

// One condition of Theorem 1 as `railcosim gains` checks it (synthesis::verify): the data
// conditions (27), (28), (31), the gain conditions (29), (30) as printed / corrected and the
// closed-loop eigenvalue checks, in verify's order.
struct GainCheck {
  std::string name;    // e.g. "(29) per mode", "A - BK"
  bool holds = false;  // informational checks ("[info]") count as holding
  double margin = 0.0; // the condition's margin (NaN when it has none, e.g. an eigenvalue check)
};

// synthesis::verify of the gains the run used against the scenario's Theorem 1 problem
// (scenarios::make_gain_problem, what `railcosim gains SCENARIO` checks). Synthesised gains: the
// synthesis' own verification, against the problem with the scalars it certified them under
// (synthesis::SynthesisResult::certified), not verified a second time.
struct GainsVerification {
  bool gains_accepted = false;        // corrected (29)+(30) certified and every required check Hurwitz
  bool data_conditions_hold = false;  // (27), (28), (31)
  std::string summary;                // verify's one-line summary
  std::vector<GainCheck> checks;
};

struct GainsUsed {
  std::vector<double> L, K;  // L = [l1, l2]ᵀ, K = [k1, k2]
  bool synthesized = false;
  // Absent in folders written before it existed, when verify threw (e.g. a directed topology:
  // Theorem 1's analysis needs a symmetric L-bar) and for fleets of more than
  // kMaxFollowersVerified followers; neither is an error of the run nor adds a warning.
  std::optional<GainsVerification> verification;
  // From the synthesis' own check (Theorem 1) when the gains were synthesised; unknown otherwise
  // (`railcosim gains SCENARIO` checks given gains).
  std::optional<bool> gains_accepted;
  std::optional<bool> data_conditions_hold;
};

// With `platoons`: one platoon's name, train ids and gains (RunRecord::gains and its check are
// the first platoon's).
struct PlatoonNumbers {
  std::string name;
  std::uint32_t leader = 0;     // its leader's train id; its followers are leader + 1 .. leader + followers
  std::uint32_t followers = 0;
  std::vector<double> L, K;     // as in GainsUsed
  bool synthesized = false;
  // Its own condition (31): its followers' largest attempt count against its ϑ. Absent in
  // folders written before it existed.
  std::optional<Condition31> condition31;
};

// One action of the scenario's timeline, as the report lists it.
struct TimelineEntry {
  double at_s = 0.0;
  std::string action;  // leader_brake, attack_start, attack_end, gust, link_fail, link_recover, set
  std::string detail;  // what it does, in words with units (e.g. "to 50 m/s at 0.5 m/s^2", "train 2, 2000 N for 5 s")
};

struct RunRecord {
  Provenance provenance;
  // One line describing the network model and its main parameters (e.g. "ideal (every copy
  // delivered at once)" or "gsmr: 2 cells, 1 RBC, radio 9.6 kbit/s, ...").
  std::string network_summary;
  std::vector<TimelineEntry> timeline;
  double wall_time_s = 0.0;  // the simulation, not the writing
  double duration_s = 0.0, sampling_period_s = 0.0, record_period_s = 0.0;
  std::string network;
  Outcome outcome = Outcome::completed;
  double diverged_at_s = 0.0;  // when outcome == diverged
  double divergence_limit_m = 0.0;
  // Diverged because this train's state became non-finite (NaN or ±inf); unset: by a position
  // error above divergence_limit_m (summary.json has the key only when set).
  std::optional<std::uint32_t> non_finite_train;
  std::vector<TrainNumbers> trains;
  LeaderNumbers leader;
  std::vector<AttackNumbers> attacks;
  std::vector<LinkDrops> link_drops;  // links with at least one drop, in link order
  // summary.json's `packets`: the run's one packet accounting, by sender (leader included) x kind,
  // by link, by cause, with latency percentiles (outputs/packet_accounting.h); empty in folders
  // written before it existed.
  std::optional<PacketAccounting> packets;
  // With platoons: the platoon's whose rate is the largest share of its bound (the first on a
  // tie), so `holds` is false when any platoon violates its own bound.
  Condition31 condition31;
  GainsUsed gains;
  std::vector<PlatoonNumbers> platoons;  // empty without `platoons` (and in folders written before it existed)
  std::vector<Warning> warnings;
  // detector.enabled of the scenario, for the console's detection line. Not in summary.json (a
  // record read back has true): what the report shows of detection comes from the numbers.
  bool detector_enabled = true;
  // A live co-simulation's statistics (live.json, docs/live.md); null for a run of the DES alone.
  nlohmann::json live;
  // Filled by run_scenario: the committed folder and the files in it (names relative to it).
  std::string out_dir;
  std::string report_html;  // empty if no report was written
  std::vector<std::string> files;

  bool diverged() const { return outcome == Outcome::diverged; }
};

// verify's cost grows with the fleet (one LMI block per eigenvalue of L-bar, dense N x N
// matrices): ~50 ms for the paper's 3 followers, ~1 s for 100, ~50 s for 1000. Larger fleets get
// no verification in their record (`railcosim gains SCENARIO` still checks them).
inline constexpr std::size_t kMaxFollowersVerified = 100;

// Everything but out_dir/report_html/files, from a Simulation after run(). The gains'
// verification goes through `gains` when given (a campaign verifies each distinct problem and
// gains once), else is computed for this record alone.
RunRecord make_run_record(const scenarios::Simulation& simulation, std::vector<std::string> command_line = {},
                          scenarios::GainCache* gains = nullptr);
// The record's gains verification alone (through `gains` when given). It reads only what a
// Simulation knows once constructed (scenario, gains, synthesis), not what run() changes, so
// run_scenario computes it in a second thread while the simulation runs (~50 ms of CSDP for the
// paper case, as long as half its simulation).
std::optional<GainsVerification> verify_gains(const scenarios::Simulation& simulation,
                                              scenarios::GainCache* gains = nullptr);
// make_run_record with the verification verify_gains computed beforehand (the same record).
RunRecord make_run_record(const scenarios::Simulation& simulation, std::optional<GainsVerification> verification,
                          std::vector<std::string> command_line);
// The warnings a record's numbers call for (make_run_record sets them).
std::vector<Warning> warnings_of(const RunRecord& record);

// summary.json. Non-finite numbers are written as null.
nlohmann::ordered_json to_json(const RunRecord& record);
// summary.json's members in order, the per-train, per-sender and per-link arrays an element at a
// time (to_json is this into a JsonTreeBuilder).
void write_summary(const RunRecord& record, JsonSink& out);
// Writes to_json(record), indented by 2 and with a final newline, to `path` under a temporary
// name renamed when complete, streamed (JsonStreamWriter): neither the document's tree nor its
// text is ever whole in memory.
void write_summary_json(const RunRecord& record, const std::string& path);
// Reads summary.json back (keys missing in older files keep their defaults). Throws
// std::runtime_error naming the key when a value has the wrong type or is out of range, or when
// the `packets` section lacks what the report's tables show ("... is missing").
RunRecord run_record_from_json(const nlohmann::json& json);

}  // namespace railcosim::outputs
