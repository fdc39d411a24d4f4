#include "outputs/run_record.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "outputs/buffered_file.h"
#include "outputs/json_sink.h"
#include "outputs/packet_accounting.h"
#include "outputs/scenario_text.h"
#include "outputs/version.h"
#include "scenarios/gain_cache.h"
#include "scenarios/platoons.h"
#include "scenarios/simulation.h"

namespace railcosim::outputs {
namespace {

using Json = nlohmann::ordered_json;

// Seconds as the exact decimal of the integer time, read back: 0.1 stays 0.1, not ns * 1e-9.
double exact_seconds(core::Time t) { return t.decimal_seconds(); }

std::string short_num(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

Json drops_json(const DropCounts& d) {
  return {{"attack", d.attack}, {"loss", d.loss}, {"queue", d.queue}, {"failure", d.failure}};
}

Json finite_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json condition31_json(const Condition31& c) {
  return {{"max_attempts", c.max_attempts}, {"rate_per_s", c.rate_per_s}, {"bound_per_s", c.bound_per_s}, {"holds", c.holds}};
}

// The checks in verify's order: data conditions, gain conditions, closed-loop eigenvalues (no
// margin; an informational one holds).
GainsVerification gains_verification(const synthesis::VerifyResult& v) {
  GainsVerification g;
  g.gains_accepted = v.gains_accepted;
  g.data_conditions_hold = v.data_conditions_hold;
  g.summary = v.summary;
  for (const auto* conditions : {&v.data_conditions, &v.gain_conditions}) {
    for (const synthesis::ConditionReport& c : *conditions) g.checks.push_back({c.name, c.holds, c.margin});
  }
  for (const synthesis::EigenCheck& e : v.eigen_checks) {
    g.checks.push_back({e.name, e.hurwitz || !e.required, std::numeric_limits<double>::quiet_NaN()});
  }
  return g;
}

// Condition (31) of one platoon whose followers made at most `attempts` fixed-period attempts
// under attack, triggering with period ϑ = attack_period: (ε − σ)/((ε + Λ) ϑ).
Condition31 condition31_of(const scenarios::Scenario& s, double attack_period, std::uint64_t attempts) {
  const double bound = (s.lmi.epsilon - s.lmi.sigma) / ((s.lmi.epsilon + s.lmi.lambda) * attack_period);
  const double rate = static_cast<double>(attempts) / s.simulation.duration_s;
  return {attempts, rate, bound, rate <= bound};
}

}  // namespace

// The synthesis' own check, or verify() of the gains the run used (through the cache if any).
// Empty for a large fleet or if verify throws: the run itself is fine (run_record.h).
std::optional<GainsVerification> verify_gains(const scenarios::Simulation& sim, scenarios::GainCache* cache) {
  if (sim.synthesis()) return gains_verification(sim.synthesis()->verification);
  if (sim.scenario().followers.size() > kMaxFollowersVerified) return std::nullopt;
  try {
    const trains::ControlGains& g = sim.fleet_config().gains;
    Eigen::MatrixXd L(2, 1), K(1, 2);
    L << g.l[0], g.l[1];
    K << g.k[0], g.k[1];
    const synthesis::GainProblem problem = scenarios::make_gain_problem(sim.scenario());
    if (cache) return gains_verification(*cache->verify(problem, L, K));
    return gains_verification(synthesis::verify(problem, L, K));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

namespace {

// --- reading summary.json back --------------------------------------------------------------
// Each getter: a missing key keeps the default; a value of the wrong type is an error naming it.
// (The keys every run writes are required first, in run_record_from_json.)
[[noreturn]] void bad(const std::string& where, const char* what) {
  throw std::runtime_error("summary.json: '" + where + "' is not " + what);
}
const nlohmann::json* member(const nlohmann::json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}
// A member that must be an object when present (null: absent).
const nlohmann::json* object_member(const nlohmann::json& j, const char* key, const std::string& at = "") {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr || m->is_null()) return nullptr;
  if (!m->is_object()) bad(at + key, "an object");
  return m;
}
void get(const nlohmann::json& j, const char* key, double& v, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr) return;
  if (m->is_null()) v = std::numeric_limits<double>::quiet_NaN();  // written for a non-finite number
  else if (m->is_number()) v = m->get<double>();
  else bad(at + key, "a number");
}
template <class Int>
void get(const nlohmann::json& j, const char* key, Int& v, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr) return;
  if (!m->is_number_integer() || (m->is_number_integer() && !m->is_number_unsigned() && m->get<std::int64_t>() < 0)) {
    bad(at + key, "a non-negative integer");
  }
  // get<Int>() of a larger value would wrap (a train id of 2^32 read as 0, the leader).
  if (m->get<std::uint64_t>() > std::numeric_limits<Int>::max()) {
    bad(at + key, ("an integer up to " + std::to_string(std::numeric_limits<Int>::max())).c_str());
  }
  v = m->get<Int>();
}
void get(const nlohmann::json& j, const char* key, bool& v, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr) return;
  if (!m->is_boolean()) bad(at + key, "true or false");
  v = m->get<bool>();
}
void get(const nlohmann::json& j, const char* key, std::string& v, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr || m->is_null()) return;
  if (!m->is_string()) bad(at + key, "a string");
  v = m->get<std::string>();
}
void get(const nlohmann::json& j, const char* key, std::optional<bool>& v, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr || m->is_null()) return;
  if (!m->is_boolean()) bad(at + key, "true, false or null");
  v = m->get<bool>();
}
template <class T>
void get(const nlohmann::json& j, const char* key, std::vector<T>& v, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr) return;
  if (!m->is_array()) bad(at + key, "an array");
  v.clear();
  for (const auto& e : *m) {
    if constexpr (std::is_same_v<T, std::string>) {
      if (!e.is_string()) bad(at + key, "an array of strings");
      v.push_back(e.get<std::string>());
    } else if constexpr (std::is_same_v<T, double>) {
      if (e.is_null()) v.push_back(std::numeric_limits<double>::quiet_NaN());
      else if (e.is_number()) v.push_back(e.get<double>());
      else bad(at + key, "an array of numbers");
    } else {
      if (!e.is_number_unsigned()) bad(at + key, "an array of non-negative integers");
      v.push_back(e.get<T>());
    }
  }
}
const nlohmann::json& array_at(const nlohmann::json& j, const char* key, const std::string& at = "") {
  static const nlohmann::json kEmpty = nlohmann::json::array();
  const nlohmann::json* m = member(j, key);
  if (m == nullptr || m->is_null()) return kEmpty;
  if (!m->is_array()) bad(at + key, "an array");
  return *m;
}
// The i-th element of an array read with array_at, which must be an object.
const nlohmann::json& object_at(const nlohmann::json& array, std::size_t i, const std::string& name) {
  const nlohmann::json& e = array[i];
  if (!e.is_object()) bad(name + "[" + std::to_string(i) + "]", "an object");
  return e;
}
// Every element of `array` (each an object; `name` is its path), read by read(element, "name[i].").
template <class T, class Read>
std::vector<T> read_list(const nlohmann::json& array, const std::string& name, Read read) {
  std::vector<T> out;
  out.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i) out.push_back(read(object_at(array, i, name), name + "[" + std::to_string(i) + "]."));
  return out;
}
void get(const nlohmann::json& j, const char* key, DropCounts& d, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr) return;
  const std::string here = at + key + ".";
  get(*m, "attack", d.attack, here);
  get(*m, "loss", d.loss, here);
  get(*m, "queue", d.queue, here);
  get(*m, "failure", d.failure, here);
}

// --- summary.json's `packets` -----------------------------------------------------------------
// What the report's tables show must be there (totals, by_sender, by_link, by_cause and their
// counts, `balanced`): a section without it is damaged. The rest (samples, suppressed, by_kind,
// ...) keeps its defaults when missing, as everywhere in the file.
[[noreturn]] void missing(const std::string& where) {
  throw std::runtime_error("summary.json: '" + where + "' is missing");
}
const nlohmann::json& need_object(const nlohmann::json& j, const char* key, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr) missing(at + key);
  if (!m->is_object()) bad(at + key, "an object");
  return *m;
}
const nlohmann::json& need_array(const nlohmann::json& j, const char* key, const std::string& at) {
  const nlohmann::json* m = member(j, key);
  if (m == nullptr) missing(at + key);
  if (!m->is_array()) bad(at + key, "an array");
  return *m;
}
template <class T>
void need(const nlohmann::json& j, const char* key, T& v, const std::string& at) {
  if (member(j, key) == nullptr) missing(at + key);
  get(j, key, v, at);
}
void need_drops(const nlohmann::json& j, const char* key, DropCounts& d, const std::string& at) {
  const nlohmann::json& m = need_object(j, key, at);
  const std::string here = at + key + ".";
  need(m, "attack", d.attack, here);
  need(m, "loss", d.loss, here);
  need(m, "queue", d.queue, here);
  need(m, "failure", d.failure, here);
}
// `shown`: a row of the report's tables, whose columns must be there.
void read_counts(const nlohmann::json& o, CopyCounts& c, const std::string& at, bool shown = true) {
  auto count = [&](const char* key, std::uint64_t& v) { shown ? need(o, key, v, at) : get(o, key, v, at); };
  get(o, "samples", c.samples, at);
  get(o, "suppressed", c.suppressed, at);
  count("broadcasts", c.broadcasts);
  count("copies", c.copies);
  count("delivered", c.delivered);
  count("in_flight", c.in_flight);
  if (shown) need_drops(o, "dropped", c.dropped, at);
  else get(o, "dropped", c.dropped, at);
  const std::string here = at + "latency_s.";
  const nlohmann::json* l = member(o, "latency_s");
  if (l == nullptr && !shown) return;
  if (l == nullptr) missing(here.substr(0, here.size() - 1));
  if (!l->is_object()) bad(here.substr(0, here.size() - 1), "an object");
  auto seconds = [&](const char* key, double& v) { shown ? need(*l, key, v, here) : get(*l, key, v, here); };
  get(*l, "count", c.latency_s.count, here);
  seconds("p50", c.latency_s.p50);
  seconds("p90", c.latency_s.p90);
  seconds("p99", c.latency_s.p99);
  seconds("max", c.latency_s.max);
  get(*l, "mean", c.latency_s.mean, here);
}
PacketAccounting read_packets(const nlohmann::json& p) {
  if (!p.is_object()) bad("packets", "an object");
  const std::string at = "packets.";
  PacketAccounting a;
  get(p, "identity", a.identity, at);
  need(p, "balanced", a.balanced, at);
  if (const nlohmann::json* v = member(p, "violation"); v != nullptr && !v->is_null()) {
    if (!v->is_string()) bad(at + "violation", "a string or null");
    a.violation = v->get<std::string>();
  }
  get(p, "latency_error", a.latency_error, at);
  read_counts(need_object(p, "totals", at), a.totals, at + "totals.");
  a.by_kind = read_list<KindCounts>(array_at(p, "by_kind", at), at + "by_kind", [](const nlohmann::json& k, const std::string& here) {
    KindCounts n;
    get(k, "kind", n.kind, here);
    read_counts(k, n.counts, here, false);
    return n;
  });
  a.by_sender = read_list<SenderCounts>(need_array(p, "by_sender", at), at + "by_sender", [](const nlohmann::json& s, const std::string& here) {
    SenderCounts n;
    get(s, "train", n.train, here);
    need(s, "kind", n.kind, here);
    read_counts(s, n.counts, here);
    return n;
  });
  a.by_link = read_list<LinkCounts>(need_array(p, "by_link", at), at + "by_link", [](const nlohmann::json& l, const std::string& here) {
    LinkCounts n;
    need(l, "link", n.link, here);
    need(l, "entered", n.entered, here);
    need(l, "passed", n.passed, here);
    need(l, "in_flight", n.in_flight, here);
    need_drops(l, "dropped", n.dropped, here);
    return n;
  });
  need_drops(p, "by_cause", a.by_cause, at);
  return a;
}

}  // namespace

const char* railcosim_version() { return kRailcosimVersion; }

const char* to_string(Outcome outcome) { return outcome == Outcome::diverged ? "diverged" : "completed"; }

RunRecord make_run_record(const scenarios::Simulation& sim, std::vector<std::string> command_line,
                          scenarios::GainCache* gains) {
  return make_run_record(sim, verify_gains(sim, gains), std::move(command_line));
}

RunRecord make_run_record(const scenarios::Simulation& sim, std::optional<GainsVerification> verification,
                          std::vector<std::string> command_line) {
  const scenarios::Scenario& s = sim.scenario();
  const trains::FleetSummary& fs = sim.summary();
  const net::PacketLog& log = sim.packet_log();
  RunRecord r;
  r.provenance = {railcosim_version(), std::move(command_line), sim.seed(), s.file, s.name, s.sha256, s.description};
  r.wall_time_s = sim.wall_time_s();
  r.duration_s = s.simulation.duration_s;
  r.sampling_period_s = s.simulation.sampling_period_s;
  r.record_period_s = s.outputs.record_period_s;
  r.network = s.network.model;
  r.network_summary = network_summary(s);
  for (const scenarios::TimelineAction& a : s.timeline) r.timeline.push_back({a.at_s, to_string(a.kind), timeline_detail(a)});
  r.outcome = fs.diverged ? Outcome::diverged : Outcome::completed;
  r.diverged_at_s = fs.diverged ? fs.diverged_at : 0.0;
  r.divergence_limit_m = sim.fleet_config().effective_divergence_limit();
  if (fs.diverged && fs.non_finite_train) r.non_finite_train = *fs.non_finite_train;
  r.detector_enabled = s.detector.enabled;
  for (const trains::FollowerSummary& f : fs.followers) {
    const net::Counts c = log.train(f.train);
    TrainNumbers t;
    t.id = f.train;
    t.samples = f.samples;
    t.packets_sent = f.sent;
    t.packets_suppressed = f.suppressed;
    t.suppressed_ratio = f.discarded_share;
    t.packets_copies = c.copies;
    t.packets_delivered = c.delivered;
    t.packets_dropped = drops_of(c);
    t.attempts_under_attack = f.attempts;
    t.heartbeats = f.heartbeats;
    t.attempts_sample_missing = f.missing_attempts;
    t.min_inter_event_s = f.min_inter_event;
    t.mean_inter_event_s = f.mean_inter_event;
    t.peak_abs_position_error_m = f.peak_abs_position_error;
    t.final_abs_position_error_m = f.final_abs_position_error;
    t.peak_abs_velocity_error_mps = f.peak_abs_velocity_error;
    t.final_abs_velocity_error_mps = f.final_abs_velocity_error;
    t.peak_abs_acceleration_demand_mps2 = f.peak_abs_demand;
    t.min_spacing_m = f.min_spacing;
    t.detector = {f.true_alarms, f.false_alarms, f.missed_detections, f.detection_delays, f.flagged_time};
    r.trains.push_back(std::move(t));
  }
  // Every platoon's leader (one platoon: train 0), as fs.leader_sent counts their broadcasts.
  const std::vector<net::NodeId> leaders = scenarios::platoon_offsets(s);
  net::Counts lc;
  for (const net::NodeId leader : leaders) lc += log.train(leader);
  r.leader = {fs.leader_sent, fs.identification_sent, lc.copies, lc.delivered, drops_of(lc)};
  const auto& rows = sim.attack_rows();
  const auto& intervals = sim.intervals();
  for (std::size_t a = 0; a < rows.size(); ++a) {
    const net::AttackRow& row = rows[a];
    AttackNumbers n;
    n.target = a < intervals.size() ? intervals[a].target : row.target;
    n.start_s = exact_seconds(row.start);
    n.end_s = exact_seconds(row.end);
    n.classification = net::to_string(row.classification);
    n.cause = a < intervals.size() && intervals[a].failure ? "failure" : "attack";
    n.cut_off.assign(row.cut_off.begin(), row.cut_off.end());
    n.packets_dropped = a < log.attacks().size() ? log.attack_counts(static_cast<std::uint32_t>(a)).dropped_total() : 0;
    r.attacks.push_back(std::move(n));
  }
  // Drops per link from the log's counters (the same numbers a count over packets.csv gives).
  DropCounts on_links;
  for (std::uint32_t l = 0; l < log.links().size(); ++l) {
    const DropCounts d = drops_of(log.link(l));
    on_links.attack += d.attack;
    on_links.loss += d.loss;
    on_links.queue += d.queue;
    on_links.failure += d.failure;
    if (d.total() > 0) r.link_drops.push_back({log.links()[l], d});
  }
  const DropCounts all = drops_of(log.total());
  if (all.total() > on_links.total()) {
    r.link_drops.push_back({"(none)", {all.attack - on_links.attack, all.loss - on_links.loss,
                                       all.queue - on_links.queue, all.failure - on_links.failure}});
  }
  // Condition (31) per platoon: its own followers (train ids leader + 1 .. leader + N) against
  // its own ϑ. The bound of one platoon says nothing about another's attempts (the first
  // platoon's ϑ against every follower hid a violation).
  std::vector<std::uint64_t> attempts(leaders.size(), 0);
  for (const trains::FollowerSummary& f : fs.followers) {
    const auto p = static_cast<std::size_t>(std::upper_bound(leaders.begin(), leaders.end(), f.train) - leaders.begin()) - 1;
    attempts[p] = std::max(attempts[p], f.attempts);
  }
  std::vector<Condition31> c31;
  for (std::size_t p = 0; p < leaders.size(); ++p) {
    c31.push_back(condition31_of(s, s.platoons.empty() ? s.amets.attack_period_s : s.platoons[p].amets.attack_period_s,
                                 attempts[p]));
  }
  // The platoon furthest from its bound (every bound > 0: the loader keeps σ < ε, ϑ > 0).
  r.condition31 = c31.front();
  for (const Condition31& c : c31) {
    if (c.rate_per_s / c.bound_per_s > r.condition31.rate_per_s / r.condition31.bound_per_s) r.condition31 = c;
  }
  const trains::ControlGains& g = sim.fleet_config().gains;
  r.gains.L = {g.l[0], g.l[1]};
  r.gains.K = {g.k[0], g.k[1]};
  r.gains.synthesized = sim.synthesis().has_value();
  if (sim.synthesis()) {
    r.gains.gains_accepted = sim.synthesis()->verification.gains_accepted;
    r.gains.data_conditions_hold = sim.synthesis()->verification.data_conditions_hold;
  }
  r.gains.verification = std::move(verification);
  for (std::size_t p = 0; p < s.platoons.size(); ++p) {
    const trains::ControlGains& pg = sim.fleet(p).config().gains;
    r.platoons.push_back({s.platoons[p].name, leaders[p], static_cast<std::uint32_t>(s.platoons[p].followers.size()),
                          {pg.l[0], pg.l[1]}, {pg.k[0], pg.k[1]}, s.platoons[p].gains.synthesize, c31[p]});
  }
  r.packets = packet_accounting(log);
  r.warnings = warnings_of(r);
  return r;
}

namespace {

// Why the run stopped, without the final period.
std::string divergence_sentence(const RunRecord& r) {
  const std::string at = "The run diverged at t = " + short_num(r.diverged_at_s) + " s: ";
  if (r.non_finite_train) {
    return at + "the state of train " + std::to_string(*r.non_finite_train) +
           " became non-finite (NaN or infinite: a numerical blow-up) and the fleet stopped";
  }
  return at + "a position error exceeded the divergence limit of " + short_num(r.divergence_limit_m) +
         " m and the fleet stopped";
}

}  // namespace

std::vector<Warning> warnings_of(const RunRecord& r) {
  std::vector<Warning> out;
  if (r.diverged()) out.push_back({"diverged", divergence_sentence(r) + "."});
  // With platoons each violating platoon is named with its own bound (a record without them,
  // none make_run_record makes, has only the aggregate).
  std::vector<const PlatoonNumbers*> violating;
  for (const PlatoonNumbers& p : r.platoons) {
    if (p.condition31 && !p.condition31->holds) violating.push_back(&p);
  }
  if (violating.size() == 1) {
    const Condition31& c = *violating.front()->condition31;
    out.push_back({"condition31_violated", "Condition (31) is violated in platoon '" + violating.front()->name + "': " +
                                               std::to_string(c.max_attempts) + " attempts under attack (" +
                                               short_num(c.rate_per_s) + " per s) exceed its bound of " +
                                               short_num(c.bound_per_s) + " per s, so Theorem 1 does not guarantee tracking in it."});
  } else if (!violating.empty()) {
    std::string list;
    for (const PlatoonNumbers* p : violating) {
      const Condition31& c = *p->condition31;
      list += (list.empty() ? "'" : ", '") + p->name + "' " + std::to_string(c.max_attempts) + " attempts (" +
              short_num(c.rate_per_s) + " > " + short_num(c.bound_per_s) + " per s)";
    }
    out.push_back({"condition31_violated", "Condition (31) is violated in " + std::to_string(violating.size()) + " of " +
                                               std::to_string(r.platoons.size()) +
                                               " platoons, each against its own bound (attempts under attack, their rate > "
                                               "the bound): " + list + ", so Theorem 1 does not guarantee tracking in them."});
  } else if (!r.condition31.holds) {
    out.push_back({"condition31_violated",
                   "Condition (31) is violated: " + std::to_string(r.condition31.max_attempts) +
                       " attempts under attack (" + short_num(r.condition31.rate_per_s) + " per s) exceed the bound of " +
                       short_num(r.condition31.bound_per_s) + " per s, so Theorem 1 does not guarantee tracking."});
  }
  // Trains that lost more than half of their copies to full queues, by train id: each follower,
  // and each leader on its own copies. `leader` sums every platoon's leader, so with platoons
  // their copies come from packets.by_sender (the record has no other per-leader numbers); a
  // record without it (none make_run_record makes) can only judge the leaders together.
  struct Lossy {
    std::uint32_t id;
    std::string name;
    double share;
  };
  std::vector<Lossy> lossy;
  auto check = [&](std::uint32_t id, std::string name, std::uint64_t copies, std::uint64_t queue) {
    if (copies > 0 && 2 * queue > copies) {
      lossy.push_back({id, std::move(name), static_cast<double>(queue) / static_cast<double>(copies)});
    }
  };
  if (r.platoons.empty()) {
    check(0, "leader", r.leader.packets_copies, r.leader.packets_dropped.queue);
  } else if (!r.packets) {
    check(0, "the leaders together", r.leader.packets_copies, r.leader.packets_dropped.queue);
  } else {
    std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>> leaders;  // id -> copies, queue drops
    for (const PlatoonNumbers& p : r.platoons) leaders[p.leader];
    for (const SenderCounts& c : r.packets->by_sender) {  // a row per sender and kind
      const auto it = leaders.find(c.train);
      if (it == leaders.end()) continue;
      it->second.first += c.counts.copies;
      it->second.second += c.counts.dropped.queue;
    }
    for (const PlatoonNumbers& p : r.platoons) {
      const auto& [copies, queue] = leaders.at(p.leader);
      check(p.leader, "train " + std::to_string(p.leader) + " (leader of platoon '" + p.name + "')", copies, queue);
    }
  }
  for (const TrainNumbers& t : r.trains) check(t.id, "train " + std::to_string(t.id), t.packets_copies, t.packets_dropped.queue);
  if (!lossy.empty()) {
    // In train id order, as the output files: with platoons the leaders are among the followers.
    std::stable_sort(lossy.begin(), lossy.end(), [](const Lossy& a, const Lossy& b) { return a.id < b.id; });
    std::string list;
    for (const Lossy& l : lossy) {
      if (!list.empty()) list += ", ";
      list += l.name + " " + short_num(100.0 * l.share) + " %";
    }
    out.push_back({"queue_drops", "More than half of the packet copies were dropped at full queues (" + list +
                                      "): the network is overloaded."});
  }
  // copies = delivered + dropped + in flight, per sender x kind, per link and in total: a
  // violation is a bookkeeping bug; the run's numbers are kept but flagged.
  if (r.packets && !r.packets->balanced) {
    out.push_back({"packet_accounting", "The packet accounting does not balance (" +
                                            r.packets->violation.value_or("?") +
                                            "): the packet numbers of this run are not reliable."});
  }
  return out;
}

void write_summary(const RunRecord& r, JsonSink& out) {
  // The keys summary.json always had keep their order; a new key goes beside its kin or last.
  out.begin_object(nullptr);
  out.value("scenario", r.provenance.scenario);
  out.value("scenario_name", r.provenance.scenario_name);
  out.value("scenario_description", r.provenance.scenario_description);
  out.value("scenario_sha256", r.provenance.scenario_sha256);
  out.value("seed", r.provenance.seed);
  out.value("railcosim_version", r.provenance.railcosim_version);
  out.value("wall_time_s", r.wall_time_s);
  out.value("duration_s", r.duration_s);
  out.value("sampling_period_s", r.sampling_period_s);
  out.value("record_period_s", r.record_period_s);
  out.value("network", r.network);
  out.value("network_summary", r.network_summary);
  out.value("diverged", r.diverged());
  out.value("diverged_at_s", r.diverged() ? Json(r.diverged_at_s) : Json(nullptr));
  out.value("divergence_limit_m", r.divergence_limit_m);
  if (r.non_finite_train) out.value("non_finite_train", *r.non_finite_train);
  out.begin_array("trains");
  for (const TrainNumbers& f : r.trains) {
    Json t;
    t["id"] = f.id;
    t["samples"] = f.samples;
    t["packets_sent"] = f.packets_sent;
    t["packets_suppressed"] = f.packets_suppressed;
    t["suppressed_ratio"] = f.suppressed_ratio;
    t["packets_delivered"] = f.packets_delivered;
    t["packets_dropped"] = drops_json(f.packets_dropped);
    t["attempts_under_attack"] = f.attempts_under_attack;
    t["attempts_sample_missing"] = f.attempts_sample_missing;
    t["heartbeats"] = f.heartbeats;
    t["min_inter_event_s"] = f.min_inter_event_s;
    t["mean_inter_event_s"] = f.mean_inter_event_s;
    t["peak_abs_position_error_m"] = f.peak_abs_position_error_m;
    t["final_abs_position_error_m"] = f.final_abs_position_error_m;
    t["peak_abs_velocity_error_mps"] = f.peak_abs_velocity_error_mps;
    t["final_abs_velocity_error_mps"] = f.final_abs_velocity_error_mps;
    t["peak_abs_acceleration_demand_mps2"] = f.peak_abs_acceleration_demand_mps2;
    t["min_spacing_m"] = f.min_spacing_m;
    t["detector"] = {{"true_alarms", f.detector.true_alarms},
                     {"false_alarms", f.detector.false_alarms},
                     {"detection_delays_s", f.detector.detection_delays_s},
                     {"missed_detections", f.detector.missed_detections},
                     {"flagged_time_s", f.detector.flagged_time_s}};
    t["packets_copies"] = f.packets_copies;
    out.value(nullptr, t);
  }
  out.end();
  out.begin_array("attacks");
  for (const AttackNumbers& a : r.attacks) {
    Json o;
    o["target"] = a.target;
    o["start_s"] = a.start_s;
    o["end_s"] = a.end_s;
    o["class"] = a.classification;
    o["cause"] = a.cause;
    o["cut_off"] = a.cut_off;
    o["packets_dropped"] = a.packets_dropped;
    out.value(nullptr, o);
  }
  out.end();
  out.begin_array("timeline");
  for (const TimelineEntry& e : r.timeline) out.value(nullptr, {{"t_s", e.at_s}, {"action", e.action}, {"detail", e.detail}});
  out.end();
  out.value("condition31", condition31_json(r.condition31));
  out.value("outcome", to_string(r.outcome));
  out.value("leader", {{"packets_sent", r.leader.packets_sent},
                       {"identification_sent", r.leader.identification_sent},
                       {"packets_copies", r.leader.packets_copies},
                       {"packets_delivered", r.leader.packets_delivered},
                       {"packets_dropped", drops_json(r.leader.packets_dropped)}});
  out.begin_array("link_drops");
  for (const LinkDrops& l : r.link_drops) out.value(nullptr, {{"link", l.link}, {"dropped", drops_json(l.dropped)}});
  out.end();
  if (r.packets) {
    out.begin_object("packets");
    write_packet_accounting(*r.packets, out);
    out.end();
  }
  auto optional_bool = [](const std::optional<bool>& b) { return b ? Json(*b) : Json(nullptr); };
  Json gains = {{"L", r.gains.L},
                {"K", r.gains.K},
                {"synthesized", r.gains.synthesized},
                {"gains_accepted", optional_bool(r.gains.gains_accepted)},
                {"data_conditions_hold", optional_bool(r.gains.data_conditions_hold)},
                {"verification", nullptr}};
  if (const std::optional<GainsVerification>& v = r.gains.verification) {
    Json checks = Json::array();
    for (const GainCheck& c : v->checks) {
      checks.push_back({{"name", c.name}, {"holds", c.holds}, {"margin", finite_or_null(c.margin)}});
    }
    gains["verification"] = {{"gains_accepted", v->gains_accepted},
                             {"data_conditions_hold", v->data_conditions_hold},
                             {"summary", v->summary},
                             {"checks", std::move(checks)}};
  }
  out.value("gains", gains);
  if (!r.platoons.empty()) {  // only with platoons: the files of other runs keep their bytes
    Json platoons = Json::array();
    for (const PlatoonNumbers& p : r.platoons) {
      Json o = {{"name", p.name}, {"leader", p.leader}, {"followers", p.followers},
                {"gains", {{"L", p.L}, {"K", p.K}, {"synthesized", p.synthesized}}}};
      if (p.condition31) o["condition31"] = condition31_json(*p.condition31);
      platoons.push_back(std::move(o));
    }
    out.value("platoons", platoons);
  }
  Json warnings = Json::array();
  for (const Warning& w : r.warnings) warnings.push_back({{"code", w.code}, {"message", w.message}});
  out.value("warnings", warnings);
  out.value("command_line", r.provenance.command_line);
  out.value("files", r.files);
  out.end();
}

Json to_json(const RunRecord& r) {
  JsonTreeBuilder tree;
  write_summary(r, tree);
  return tree.take();
}

void write_summary_json(const RunRecord& record, const std::string& path) {
  BufferedFile file(path);
  JsonStreamWriter json(file.stream());
  write_summary(record, json);
  file.stream() << "\n";
  file.commit();
}

RunRecord run_record_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::runtime_error("summary.json: not a JSON object");
  // What every run has written since run folders carry their marker (2026-12-15): without one
  // the report would state the default as a fact ("no attack", "no warning", 0 followers).
  for (const char* key : {"scenario", "seed", "railcosim_version", "duration_s", "sampling_period_s", "network",
                          "diverged", "trains", "leader", "attacks", "condition31", "gains", "warnings", "files"}) {
    if (member(j, key) == nullptr) missing(key);
  }
  RunRecord r;
  get(j, "scenario", r.provenance.scenario, "");
  get(j, "scenario_name", r.provenance.scenario_name, "");
  get(j, "scenario_description", r.provenance.scenario_description, "");
  get(j, "scenario_sha256", r.provenance.scenario_sha256, "");
  get(j, "seed", r.provenance.seed, "");
  get(j, "railcosim_version", r.provenance.railcosim_version, "");
  get(j, "command_line", r.provenance.command_line, "");
  get(j, "wall_time_s", r.wall_time_s, "");
  get(j, "duration_s", r.duration_s, "");
  get(j, "sampling_period_s", r.sampling_period_s, "");
  get(j, "record_period_s", r.record_period_s, "");
  // Durations: finite and not negative (null reads as NaN). 0 is what a file without the key
  // reads as, and what its record writes back: it must read again (the fuzzer's round trip).
  for (const auto& [key, value] : {std::pair{"duration_s", r.duration_s}, std::pair{"sampling_period_s", r.sampling_period_s},
                                   std::pair{"record_period_s", r.record_period_s}}) {
    if (!(std::isfinite(value) && value >= 0.0)) bad(key, "a number of seconds >= 0");
  }
  get(j, "network", r.network, "");
  get(j, "network_summary", r.network_summary, "");
  bool diverged = false;
  get(j, "diverged", diverged, "");
  r.outcome = diverged ? Outcome::diverged : Outcome::completed;
  if (diverged) get(j, "diverged_at_s", r.diverged_at_s, "");
  get(j, "divergence_limit_m", r.divergence_limit_m, "");
  if (diverged && member(j, "non_finite_train") != nullptr) {
    std::uint32_t train = 0;
    get(j, "non_finite_train", train, "");
    r.non_finite_train = train;
  }
  r.trains = read_list<TrainNumbers>(array_at(j, "trains"), "trains", [](const nlohmann::json& t, const std::string& at) {
    TrainNumbers n;
    if (member(t, "id") == nullptr) missing(at + "id");
    get(t, "id", n.id, at);
    get(t, "samples", n.samples, at);
    get(t, "packets_sent", n.packets_sent, at);
    get(t, "packets_suppressed", n.packets_suppressed, at);
    get(t, "suppressed_ratio", n.suppressed_ratio, at);
    get(t, "packets_copies", n.packets_copies, at);
    get(t, "packets_delivered", n.packets_delivered, at);
    get(t, "packets_dropped", n.packets_dropped, at);
    get(t, "attempts_under_attack", n.attempts_under_attack, at);
    get(t, "attempts_sample_missing", n.attempts_sample_missing, at);
    get(t, "heartbeats", n.heartbeats, at);
    get(t, "min_inter_event_s", n.min_inter_event_s, at);
    get(t, "mean_inter_event_s", n.mean_inter_event_s, at);
    get(t, "peak_abs_position_error_m", n.peak_abs_position_error_m, at);
    get(t, "final_abs_position_error_m", n.final_abs_position_error_m, at);
    get(t, "peak_abs_velocity_error_mps", n.peak_abs_velocity_error_mps, at);
    get(t, "final_abs_velocity_error_mps", n.final_abs_velocity_error_mps, at);
    get(t, "peak_abs_acceleration_demand_mps2", n.peak_abs_acceleration_demand_mps2, at);
    get(t, "min_spacing_m", n.min_spacing_m, at);
    if (const nlohmann::json* d = member(t, "detector")) {
      const std::string dat = at + "detector.";
      get(*d, "true_alarms", n.detector.true_alarms, dat);
      get(*d, "false_alarms", n.detector.false_alarms, dat);
      get(*d, "detection_delays_s", n.detector.detection_delays_s, dat);
      get(*d, "missed_detections", n.detector.missed_detections, dat);
      get(*d, "flagged_time_s", n.detector.flagged_time_s, dat);
    }
    return n;
  });
  if (const nlohmann::json* l = object_member(j, "leader")) {
    get(*l, "packets_sent", r.leader.packets_sent, "leader.");
    get(*l, "identification_sent", r.leader.identification_sent, "leader.");
    get(*l, "packets_copies", r.leader.packets_copies, "leader.");
    get(*l, "packets_delivered", r.leader.packets_delivered, "leader.");
    get(*l, "packets_dropped", r.leader.packets_dropped, "leader.");
  }
  r.attacks = read_list<AttackNumbers>(array_at(j, "attacks"), "attacks", [](const nlohmann::json& a, const std::string& at) {
    AttackNumbers n;
    get(a, "target", n.target, at);
    get(a, "start_s", n.start_s, at);
    get(a, "end_s", n.end_s, at);
    get(a, "class", n.classification, at);
    n.cause = "attack";
    get(a, "cause", n.cause, at);
    get(a, "cut_off", n.cut_off, at);
    get(a, "packets_dropped", n.packets_dropped, at);
    return n;
  });
  r.timeline = read_list<TimelineEntry>(array_at(j, "timeline"), "timeline", [](const nlohmann::json& e, const std::string& at) {
    TimelineEntry t;
    get(e, "t_s", t.at_s, at);
    get(e, "action", t.action, at);
    get(e, "detail", t.detail, at);
    return t;
  });
  const nlohmann::json& links = array_at(j, "link_drops");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string at = "link_drops[" + std::to_string(i) + "].";
    LinkDrops l;
    get(links[i], "link", l.link, at);
    get(links[i], "dropped", l.dropped, at);
    r.link_drops.push_back(std::move(l));
  }
  if (const nlohmann::json* p = member(j, "packets"); p != nullptr && !p->is_null()) r.packets = read_packets(*p);
  if (const nlohmann::json* c = object_member(j, "condition31")) {
    get(*c, "max_attempts", r.condition31.max_attempts, "condition31.");
    get(*c, "rate_per_s", r.condition31.rate_per_s, "condition31.");
    get(*c, "bound_per_s", r.condition31.bound_per_s, "condition31.");
    get(*c, "holds", r.condition31.holds, "condition31.");
  }
  r.platoons = read_list<PlatoonNumbers>(array_at(j, "platoons"), "platoons", [](const nlohmann::json& p, const std::string& at) {
    PlatoonNumbers n;
    get(p, "name", n.name, at);
    get(p, "leader", n.leader, at);
    get(p, "followers", n.followers, at);
    if (const nlohmann::json* g = object_member(p, "gains", at)) {
      get(*g, "L", n.L, at + "gains.");
      get(*g, "K", n.K, at + "gains.");
      get(*g, "synthesized", n.synthesized, at + "gains.");
    }
    // Absent in older folders; when there, whole (the report and the warning state each key).
    if (const nlohmann::json* c = object_member(p, "condition31", at)) {
      const std::string here = at + "condition31.";
      Condition31 c31;
      need(*c, "max_attempts", c31.max_attempts, here);
      need(*c, "rate_per_s", c31.rate_per_s, here);
      need(*c, "bound_per_s", c31.bound_per_s, here);
      need(*c, "holds", c31.holds, here);
      n.condition31 = c31;
    }
    return n;
  });
  if (const nlohmann::json* g = object_member(j, "gains")) {
    get(*g, "L", r.gains.L, "gains.");
    get(*g, "K", r.gains.K, "gains.");
    get(*g, "synthesized", r.gains.synthesized, "gains.");
    get(*g, "gains_accepted", r.gains.gains_accepted, "gains.");
    get(*g, "data_conditions_hold", r.gains.data_conditions_hold, "gains.");
    if (const nlohmann::json* v = member(*g, "verification"); v != nullptr && !v->is_null()) {
      if (!v->is_object()) bad("gains.verification", "an object or null");
      const std::string at = "gains.verification.";
      GainsVerification gv;
      get(*v, "gains_accepted", gv.gains_accepted, at);
      get(*v, "data_conditions_hold", gv.data_conditions_hold, at);
      get(*v, "summary", gv.summary, at);
      gv.checks = read_list<GainCheck>(array_at(*v, "checks", at), at + "checks", [](const nlohmann::json& c, const std::string& cat) {
        GainCheck check;
        get(c, "name", check.name, cat);
        get(c, "holds", check.holds, cat);
        get(c, "margin", check.margin, cat);
        return check;
      });
      r.gains.verification = std::move(gv);
    }
  }
  const nlohmann::json& warnings = array_at(j, "warnings");
  for (std::size_t i = 0; i < warnings.size(); ++i) {
    const std::string at = "warnings[" + std::to_string(i) + "].";
    const nlohmann::json& item = object_at(warnings, i, "warnings");
    Warning w;
    get(item, "code", w.code, at);
    get(item, "message", w.message, at);
    if (w.code.empty()) bad(at + "code", "a warning's code");
    r.warnings.push_back(std::move(w));
  }
  get(j, "files", r.files, "");
  return r;
}

}  // namespace railcosim::outputs
