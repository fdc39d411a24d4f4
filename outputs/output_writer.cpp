#include "outputs/output_writer.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/record_table.h"
#include "outputs/packet_accounting.h"

namespace railcosim::outputs {
namespace {

std::string num(double v) {
  char buf[64];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

std::string fmt_time(core::Time t) { return t.to_string(); }

struct EventRow {
  core::Time t;
  std::size_t order;
  std::string train, event, value, detail;
};

const core::RecordTable* table(const scenarios::Simulation& sim, const std::string& suffix) {
  return sim.recorder().find(sim.fleet_config().table_prefix + suffix);
}

}  // namespace

const char* railcosim_version() { return "0.1.0"; }

nlohmann::ordered_json make_summary(const scenarios::Simulation& sim) {
  const scenarios::Scenario& s = sim.scenario();
  const trains::FleetSummary& fs = sim.summary();
  const net::PacketLog& log = sim.packet_log();
  nlohmann::ordered_json j;
  j["scenario"] = s.file;
  j["scenario_name"] = s.name;
  j["scenario_sha256"] = s.sha256;
  j["seed"] = sim.seed();
  j["railcosim_version"] = railcosim_version();
  j["wall_time_s"] = sim.wall_time_s();
  j["duration_s"] = s.simulation.duration_s;
  j["sampling_period_s"] = s.simulation.sampling_period_s;
  j["record_period_s"] = s.outputs.record_period_s;
  j["network"] = s.network.model;
  j["diverged"] = fs.diverged;
  j["diverged_at_s"] = fs.diverged ? nlohmann::ordered_json(fs.diverged_at) : nlohmann::ordered_json(nullptr);
  j["divergence_limit_m"] = sim.fleet_config().effective_divergence_limit();
  nlohmann::ordered_json trains = nlohmann::ordered_json::array();
  for (const trains::FollowerSummary& f : fs.followers) {
    const net::Counts c = log.train(f.train);
    nlohmann::ordered_json t;
    t["id"] = f.train;
    t["samples"] = f.samples;
    t["packets_sent"] = f.sent;
    t["packets_suppressed"] = f.suppressed;
    t["suppressed_ratio"] = f.discarded_share;
    t["packets_delivered"] = c.delivered;
    t["packets_dropped"] = {{"attack", c.drops(net::DropCause::attack)},
                            {"loss", c.drops(net::DropCause::loss)},
                            {"queue", c.drops(net::DropCause::queue)}};
    t["attempts_under_attack"] = f.attempts;
    t["min_inter_event_s"] = f.min_inter_event;
    t["mean_inter_event_s"] = f.mean_inter_event;
    t["peak_abs_position_error_m"] = f.peak_abs_position_error;
    t["final_abs_position_error_m"] = f.final_abs_position_error;
    t["peak_abs_velocity_error_mps"] = f.peak_abs_velocity_error;
    t["final_abs_velocity_error_mps"] = f.final_abs_velocity_error;
    t["peak_abs_acceleration_demand_mps2"] = f.peak_abs_demand;
    t["min_spacing_m"] = f.min_spacing;
    // Exact: from the detector's own β records and the fleet's ground-truth cut-off intervals.
    t["detector"] = {{"true_alarms", f.true_alarms},
                     {"false_alarms", f.false_alarms},
                     {"detection_delays_s", f.detection_delays},
                     {"missed_detections", f.missed_detections},
                     {"flagged_time_s", f.flagged_time}};
    trains.push_back(t);
  }
  j["trains"] = trains;
  nlohmann::ordered_json attacks = nlohmann::ordered_json::array();
  const auto& rows = sim.attack_rows();
  const auto& intervals = sim.intervals();
  for (std::size_t a = 0; a < rows.size(); ++a) {
    const net::AttackRow& r = rows[a];
    nlohmann::ordered_json o;
    o["target"] = a < intervals.size() ? intervals[a].target : r.target;
    o["start_s"] = std::stod(r.start.to_string());  // exact decimal, not ns * 1e-9
    o["end_s"] = std::stod(r.end.to_string());
    o["class"] = r.classification == net::AttackClass::interruption ? "interruption"
                 : r.classification == net::AttackClass::jamming    ? "jamming"
                                                                    : "maintenance";
    o["cause"] = a < intervals.size() && intervals[a].failure ? "failure" : "attack";
    o["cut_off"] = r.cut_off;
    o["packets_dropped"] = a < log.attacks().size() ? log.attack_counts(static_cast<std::uint32_t>(a)).dropped_total() : 0;
    attacks.push_back(o);
  }
  j["attacks"] = attacks;
  // Condition (31): attempts under attack per second against (ε − σ)/((ε + Λ) ϑ).
  std::uint64_t attempts = 0;
  for (const auto& f : fs.followers) attempts = std::max(attempts, f.attempts);
  const double bound = (s.lmi.epsilon - s.lmi.sigma) / ((s.lmi.epsilon + s.lmi.lambda) * s.amets.attack_period_s);
  const double rate = static_cast<double>(attempts) / s.simulation.duration_s;
  j["condition31"] = {{"max_attempts", attempts}, {"rate_per_s", rate}, {"bound_per_s", bound}, {"holds", rate <= bound}};
  return j;
}

void write_timeseries_csv(const scenarios::Simulation& sim, std::ostream& out) {
  out << "t_s,train,position_m,velocity_mps,position_error_m,velocity_error_mps,accel_demand_mps2,threshold,beta,"
         "accel_applied_mps2,force_n,est_position_error_m,est_velocity_error_mps,disturbance_mps2,"
         "disturbance_estimate_mps2\n";
  const core::RecordTable* tab = table(sim, "series");
  if (!tab) return;
  const char* names[] = {"t", "train", "position", "velocity", "position_error", "velocity_error", "accel_demand",
                         "threshold", "beta", "accel_applied", "force", "xhat_position", "xhat_velocity",
                         "disturbance", "disturbance_estimate"};
  std::vector<std::size_t> cols;
  for (const char* n : names) cols.push_back(tab->column_index(n));
  for (std::size_t r = 0; r < tab->rows(); ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) out << ',';
      out << core::format_cell(*tab, r, cols[c]);
    }
    out << '\n';
  }
}

void write_packets_csv(const scenarios::Simulation& sim, std::ostream& out) {
  write_held_packets_csv(out, sim.packet_log());
}

void write_events_csv(const scenarios::Simulation& sim, std::ostream& out) {
  std::vector<EventRow> rows;
  std::size_t order = 0;
  if (const core::RecordTable* ev = table(sim, "events")) {
    const std::size_t ct = ev->column_index("t"), ctr = ev->column_index("train"), ck = ev->column_index("kind"),
                      ch = ev->column_index("h"), cth = ev->column_index("threshold");
    std::map<std::int64_t, core::Time> last_send;
    for (std::size_t r = 0; r < ev->rows(); ++r) {
      const core::Time t = core::Time::from_ns(ev->at(r, ct).integer);
      const std::int64_t train = ev->at(r, ctr).integer;
      const std::string kind = ev->symbol_text(ev->at(r, ck).integer);
      EventRow row{t, order++, std::to_string(train), kind, "", ""};
      if (kind == "trigger" || kind == "attempt" || kind == "hello") {
        auto it = last_send.find(train);
        if (it != last_send.end()) row.value = fmt_time(t - it->second);
        last_send[train] = t;
        if (kind != "hello") row.detail = "h=" + num(ev->at(r, ch).real) + " threshold=" + num(ev->at(r, cth).real);
      } else if (kind == "beta_set" || kind == "beta_clear") {
        row.value = ev->at(r, ch).real > 0.5 ? "1" : "0";
      }
      rows.push_back(row);
    }
  }
  const auto& attacks = sim.attack_rows();
  for (std::size_t a = 0; a < attacks.size(); ++a) {
    const net::AttackRow& r = attacks[a];
    const bool failure = a < sim.intervals().size() && sim.intervals()[a].failure;
    const std::string target = a < sim.intervals().size() ? sim.intervals()[a].target : r.target;
    std::string cut;
    for (net::NodeId i : r.cut_off) {
      if (!cut.empty()) cut += ' ';
      cut += std::to_string(i);
    }
    const std::string cls = r.classification == net::AttackClass::interruption ? "interruption"
                            : r.classification == net::AttackClass::jamming    ? "jamming"
                                                                               : "maintenance";
    std::string detail = target;
    detail += ' ';
    detail += cls;
    if (!cut.empty()) {
      detail += " cut_off=";
      detail += cut;
    }
    rows.push_back({r.start, order++, "", failure ? "failure_start" : "attack_start", std::to_string(a), detail});
    rows.push_back({r.end, order++, "", failure ? "failure_end" : "attack_end", std::to_string(a), target});
  }
  for (const scenarios::TimelineAction& a : sim.scenario().timeline) {
    const core::Time t = core::Time::from_seconds(a.at_s);
    switch (a.kind) {
      case scenarios::TimelineAction::Kind::leader_brake:
        rows.push_back({t, order++, "0", "leader_brake", num(a.speed_mps), "decel=" + num(a.decel_mps2)});
        break;
      case scenarios::TimelineAction::Kind::gust:
        rows.push_back({t, order++, std::to_string(a.train), "gust", num(a.amplitude_n), "duration=" + num(a.duration_s)});
        break;
      case scenarios::TimelineAction::Kind::link_fail:
      case scenarios::TimelineAction::Kind::link_recover:
      case scenarios::TimelineAction::Kind::attack_start:
      case scenarios::TimelineAction::Kind::attack_end:
        break;  // appear as failure_/attack_ rows above
      case scenarios::TimelineAction::Kind::set:
        rows.push_back({t, order++, "", "set", a.value_text, a.parameter});
        break;
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const EventRow& x, const EventRow& y) {
    return x.t < y.t || (x.t == y.t && x.order < y.order);
  });
  out << "t_s,train,event,value,detail\n";
  for (const EventRow& r : rows) {
    out << fmt_time(r.t) << ',' << r.train << ',' << r.event << ',' << r.value << ',' << r.detail << '\n';
  }
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

void write_outputs(const scenarios::Simulation& sim, const std::string& dir) {
  namespace fs = std::filesystem;
  const scenarios::OutputSpec& o = sim.scenario().outputs;
  auto write = [&](const char* name, auto writer) {
    std::ostringstream text;
    writer(sim, text);
    write_file_atomically((fs::path(dir) / name).string(), text.str());
  };
  if (o.timeseries) write("timeseries.csv", write_timeseries_csv);
  if (o.packets) write("packets.csv", write_packets_csv);
  if (o.events) write("events.csv", write_events_csv);
  write_file_atomically((fs::path(dir) / "summary.json").string(), make_summary(sim).dump(2) + "\n");
}

}  // namespace railcosim::outputs
