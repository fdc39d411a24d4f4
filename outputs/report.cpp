#include "outputs/report.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "outputs/buffered_file.h"
#include "outputs/csv_reader.h"
#include "outputs/output_writer.h"
#include "outputs/packet_accounting.h"
#include "outputs/report_plots.h"
#include "outputs/report_table.h"
#include "outputs/run.h"
#include "outputs/run_folder_marker.h"
#include "outputs/svg_plot.h"

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;


std::string f(double v, int precision = 4) { return svg::number(v, precision); }

std::string count(std::uint64_t v) { return std::to_string(v); }

std::string yes_no(bool v) { return v ? "yes" : "no"; }

std::string list(const std::vector<double>& v, const char* unit) {
  if (v.empty()) return "-";
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ", ") + f(x) + unit;
  return out;
}

// A section heading in both files.
void heading(std::ostream& html, std::ostream& md, const std::string& id, const std::string& title) {
  html << "<h2 id=\"" << id << "\">" << html_escape(title) << "</h2>\n";
  md << "## " << title << "\n\n";
}

// A note in both files: why a section has nothing to show.
void note(std::ostream& html, std::ostream& md, const std::string& text) {
  html << "<p class=\"note\">" << html_escape(text) << "</p>\n";
  md << "_" << text << "_\n\n";
}

void table(std::ostream& html, std::ostream& md, const ReportTable& t, const std::string& id) {
  t.write_html(html, id);
  t.write_md(md);
}

std::string link_of(const RunRecord& r) {
  return r.network_summary.empty() ? r.network : r.network_summary;
}

// What the live section reads of live.json, checked before anything is written: a damaged file is
// FILE: error: KEY ..., not an exception from the middle of the report.
void check_live_json(const nlohmann::json& j, const std::string& file) {
  auto need = [&](const nlohmann::json& o, const std::string& path, bool (nlohmann::json::*is)() const noexcept) {
    if (!(o.*is)()) throw DamagedInputError(file + ": error: " + path + " is missing or of the wrong type");
  };
  auto at = [&](const nlohmann::json& o, const char* key, const std::string& path) -> const nlohmann::json& {
    need(o, path.empty() ? "the top level" : path, &nlohmann::json::is_object);
    const auto it = o.find(key);
    if (it == o.end()) throw DamagedInputError(file + ": error: " + (path.empty() ? "" : path + ".") + key + " is missing");
    return *it;
  };
  need(at(j, "speed", ""), "speed", &nlohmann::json::is_number);
  const nlohmann::json& pacing = at(j, "pacing", "");
  need(at(pacing, "events", "pacing"), "pacing.events", &nlohmann::json::is_number_unsigned);
  need(at(pacing, "overruns", "pacing"), "pacing.overruns", &nlohmann::json::is_number_unsigned);
  for (const char* q : {"p50", "p99", "max"}) need(at(at(pacing, "lag_s", "pacing"), q, "pacing.lag_s"), std::string("pacing.lag_s.") + q, &nlohmann::json::is_number);
  const nlohmann::json& endpoints = at(j, "endpoints", "");
  need(endpoints, "endpoints", &nlohmann::json::is_array);
  for (std::size_t i = 0; i < endpoints.size(); ++i) {
    const std::string p = "endpoints[" + std::to_string(i) + "]";
    const nlohmann::json& e = endpoints[i];
    need(at(e, "name", p), p + ".name", &nlohmann::json::is_string);
    for (const char* k : {"port", "sent", "received", "accepted", "rejected_total"}) need(at(e, k, p), p + "." + k, &nlohmann::json::is_number_unsigned);
    need(at(e, "rejected", p), p + ".rejected", &nlohmann::json::is_object);
    for (const auto& [reason, n] : e["rejected"].items()) need(n, p + ".rejected." + reason, &nlohmann::json::is_number_unsigned);
    if (e.contains("lateness_s")) {
      for (const char* k : {"delivered", "late", "missing"}) need(at(e, k, p), p + "." + k, &nlohmann::json::is_number_unsigned);
      for (const char* q : {"p50", "p99", "max"}) need(at(at(e, "lateness_s", p), q, p + ".lateness_s"), p + ".lateness_s." + q, &nlohmann::json::is_number);
    }
  }
  const nlohmann::json& floods = at(j, "floods", "");
  need(floods, "floods", &nlohmann::json::is_array);
  for (std::size_t i = 0; i < floods.size(); ++i) {
    const std::string p = "floods[" + std::to_string(i) + "]";
    for (const char* k : {"target", "kind"}) need(at(floods[i], k, p), p + "." + k, &nlohmann::json::is_string);
    for (const char* k : {"rate", "start_s", "duration_s"}) need(at(floods[i], k, p), p + "." + k, &nlohmann::json::is_number);
    for (const char* k : {"sent", "send_errors"}) need(at(floods[i], k, p), p + "." + k, &nlohmann::json::is_number_unsigned);
  }
  const nlohmann::json& external = at(j, "external", "");
  if (!external.is_null()) {
    for (const char* k : {"train", "requests", "missed_deadlines"}) need(at(external, k, "external"), std::string("external.") + k, &nlohmann::json::is_number_unsigned);
  }
}

// `railcosim live` (live.json, docs/live.md): per endpoint, the pacing, the floods.
void live_section(std::ostream& html, std::ostream& md, const nlohmann::json& live) {
  heading(html, md, "live", "Live co-simulation");
  auto u = [](const nlohmann::json& j, const char* key) { return j.contains(key) ? count(j.at(key).get<std::uint64_t>()) : std::string("-"); };
  auto ms = [](const nlohmann::json& j) { return f(j.get<double>() * 1e3); };
  const nlohmann::json& lag = live.at("pacing").at("lag_s");
  note(html, md, "Speed " + f(live.at("speed").get<double>()) + ", " + u(live.at("pacing"), "events") +
                     " events; pacing lag p50 " + ms(lag.at("p50")) + " ms, p99 " + ms(lag.at("p99")) + " ms, max " +
                     ms(lag.at("max")) + " ms; " + u(live.at("pacing"), "overruns") + " overruns. Lateness in ms.");
  ReportTable t{{"endpoint", "port", "sent", "received", "accepted", "rejected", "delivered", "late", "missing",
                 "lateness p50", "lateness p99", "lateness max"},
                {}};
  for (const nlohmann::json& e : live.at("endpoints")) {
    const bool train = e.contains("lateness_s");
    t.rows.push_back({e.at("name").get<std::string>(), u(e, "port"), u(e, "sent"), u(e, "received"), u(e, "accepted"),
                      u(e, "rejected_total"), u(e, "delivered"), u(e, "late"), u(e, "missing"),
                      train ? ms(e.at("lateness_s").at("p50")) : "-", train ? ms(e.at("lateness_s").at("p99")) : "-",
                      train ? ms(e.at("lateness_s").at("max")) : "-"});
  }
  table(html, md, t, "live_endpoints");
  ReportTable rejected{{"endpoint"}, {}};
  bool any = false;
  for (const nlohmann::json& e : live.at("endpoints")) {
    if (rejected.header.size() == 1) {
      for (const auto& [reason, n] : e.at("rejected").items()) rejected.header.push_back(reason);
    }
    if (e.at("rejected_total").get<std::uint64_t>() == 0) continue;
    any = true;
    std::vector<std::string> row{e.at("name").get<std::string>()};
    for (const auto& [reason, n] : e.at("rejected").items()) row.push_back(count(n.get<std::uint64_t>()));
    rejected.rows.push_back(row);
  }
  if (any) table(html, md, rejected, "live_rejected");
  if (!live.at("floods").empty()) {
    ReportTable fl{{"target", "kind", "rate /s", "start s", "duration s", "sent", "send errors"}, {}};
    for (const nlohmann::json& x : live.at("floods")) {
      fl.rows.push_back({x.at("target").get<std::string>(), x.at("kind").get<std::string>(), f(x.at("rate").get<double>()),
                         f(x.at("start_s").get<double>()), f(x.at("duration_s").get<double>()), u(x, "sent"), u(x, "send_errors")});
    }
    table(html, md, fl, "live_floods");
  }
  if (!live.at("external").is_null()) {
    const nlohmann::json& x = live.at("external");
    note(html, md, "External controller of train " + u(x, "train") + ": " + u(x, "requests") + " requests, " +
                       u(x, "missed_deadlines") + " missed deadlines (the internal law's value was held then).");
  }
}

}  // namespace

void write_report(const RunRecord& record, const ReportSeries& data, const std::string& dir_text, bool packets_recorded) {
  const fs::path dir(dir_text);
  const Provenance& p = record.provenance;
  const double duration = record.duration_s;
  const std::string& name = p.scenario_name;

  // Both files go straight to disk: at 10^4 trains report.html is 13 MB and report.md 5.5 MB.
  BufferedFile html_file((dir / "report.html").string());
  std::ostream& html = html_file.stream();
  BufferedFile md_file((dir / "report.md").string());
  std::ostream& md = md_file.stream();
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>railcosim report: "
       << html_escape(name)
       << "</title>\n<style>body{font-family:\"DejaVu Sans\",Helvetica,Arial,sans-serif;max-width:900px;margin:1em auto;"
          "padding:0 8px;color:#222}table{border-collapse:collapse;margin:0.5em 0;font-size:0.8em}"
          "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}th{background:#eee}td:first-child{text-align:left}"
          "figure{margin:0.5em 0}h2{border-bottom:1px solid #ccc}.note{color:#555;font-size:0.9em}"
          ".warning{color:#a00}h1,h2,h3,p,li,code{overflow-wrap:anywhere}</style></head><body>\n";
  html << "<h1>railcosim report: " << html_escape(name) << "</h1>\n";
  md << "# railcosim report: " << name << "\n\n";
  if (!p.scenario_description.empty()) {
    html << "<p id=\"description\">" << html_escape(p.scenario_description) << "</p>\n";
    md << p.scenario_description << "\n\n";
  }
  std::ostringstream facts;
  facts << "Scenario " << p.scenario << " (sha256 " << p.scenario_sha256.substr(0, 16) << "…), seed " << p.seed << ", "
        << f(duration) << " s simulated, sampling period h = " << f(record.sampling_period_s) << " s, record period "
        << f(record.record_period_s) << " s, " << record.trains.size() << " followers; network: " << link_of(record)
        << "; railcosim " << p.railcosim_version << ".";
  html << "<p id=\"run\">" << html_escape(facts.str()) << "</p>\n";
  md << facts.str() << " Plots: see report.html.\n\n";
  if (record.diverged()) {
    const std::string why =
        record.non_finite_train
            ? "the state of train " + std::to_string(*record.non_finite_train) +
                  " became non-finite (NaN or infinite: a numerical blow-up)"
            : "a position error exceeded the divergence limit of " + f(record.divergence_limit_m) + " m";
    const std::string diverged =
        "The run diverged at t = " + f(record.diverged_at_s) + " s: " + why + " and the fleet stopped (the plots end there).";
    html << "<p><strong id=\"diverged\">" << html_escape(diverged) << "</strong></p>\n";
    md << "**" << diverged << "**\n\n";
  }

  heading(html, md, "warnings", "Warnings");
  if (record.warnings.empty()) {
    note(html, md, "None: the run raised no warning.");
  } else {
    html << "<ul>\n";
    for (const Warning& w : record.warnings) {
      html << "<li class=\"warning\"><code>" << html_escape(w.code) << "</code>: " << html_escape(w.message) << "</li>\n";
      md << "- `" << w.code << "`: " << w.message << "\n";
    }
    html << "</ul>\n";
    md << "\n";
  }

  // Gains and their check against Theorem 1.
  heading(html, md, "gains", "Gains and their check (Theorem 1)");
  const GainsUsed& g = record.gains;
  auto vec = [](const std::vector<double>& v) {
    std::string out;
    for (double x : v) out += (out.empty() ? "" : ", ") + f(x, 7);
    return "[" + out + "]";
  };
  const std::string gains_line = "L = " + vec(g.L) + "ᵀ, K = " + vec(g.K) +
                                 (g.synthesized ? " (synthesized: gains: synthesize)" : " (given in the scenario)") + ".";
  if (record.platoons.empty()) {
    html << "<p>" << html_escape(gains_line) << "</p>\n";
    md << gains_line << "\n\n";
  } else {
    // Each platoon's own gains, consecutive platoons with the same gains in one row (10^3
    // platoons alike are one row); the check below is the first platoon's.
    ReportTable platoons{{"platoons", "trains", "L", "K", "gains"}, {}};
    const auto& ps = record.platoons;
    for (std::size_t a = 0, b = 0; a < ps.size(); a = b) {
      for (b = a + 1; b < ps.size() && ps[b].L == ps[a].L && ps[b].K == ps[a].K && ps[b].synthesized == ps[a].synthesized;) ++b;
      const PlatoonNumbers& last = ps[b - 1];
      platoons.rows.push_back({b - a == 1 ? ps[a].name : ps[a].name + " … " + last.name + " (" + std::to_string(b - a) + ")",
                               std::to_string(ps[a].leader) + "–" + std::to_string(last.leader + last.followers),
                               vec(ps[a].L) + "ᵀ", vec(ps[a].K), ps[a].synthesized ? "synthesized" : "given"});
    }
    table(html, md, platoons, "platoon_gains");
    note(html, md, "The check below is the first platoon's (" + record.platoons.front().name + ").");
  }
  if (g.verification) {
    const GainsVerification& v = *g.verification;
    // Synthesised gains carry the synthesis' own check, made under the scalars it certified them for.
    const std::string verdict = std::string("Verify") +
                                (g.synthesized ? " (under the scalars the synthesis certified, see `railcosim gains`)" : "") +
                                ": " + (v.gains_accepted ? "accepted" : "not certified") +
                                "; data conditions (27), (28), (31) " + (v.data_conditions_hold ? "hold" : "do not all hold") +
                                ". " + v.summary;
    html << "<p id=\"verify\"" << (v.gains_accepted ? "" : " class=\"warning\"") << ">" << html_escape(verdict) << "</p>\n";
    md << verdict << "\n\n";
    ReportTable checks{{"condition", "holds", "margin"}, {}};
    for (const GainCheck& c : v.checks) checks.rows.push_back({c.name, yes_no(c.holds), f(c.margin, 6)});
    table(html, md, checks, "gain_checks");
  } else {
    note(html, md, "No check of the gains against Theorem 1 in this record: it is made for fleets of up to " +
                       std::to_string(kMaxFollowersVerified) +
                       " followers (its LMIs grow with the fleet), and folders written before it existed lack it; "
                       "`railcosim gains SCENARIO` prints it.");
  }

  heading(html, md, "condition31", "Attack-rate condition (31)");
  const Condition31& c31 = record.condition31;
  if (record.platoons.empty()) {
    const std::string c31_text = "Largest number of fixed-period attempts of a follower under attack: " + count(c31.max_attempts) +
                                 ", i.e. " + f(c31.rate_per_s) + " per second against the bound (ε − σ)/((ε + Λ)ϑ) = " +
                                 f(c31.bound_per_s) + " per second: " + (c31.holds ? "holds." : "violated.");
    html << "<p" << (c31.holds ? "" : " class=\"warning\"") << ">" << html_escape(c31_text) << "</p>\n";
    md << c31_text << "\n\n";
  } else {
    // Each platoon against its own ϑ, consecutive platoons with the same numbers in one row (as
    // the gains table); folders written before it existed have only the aggregate.
    std::string which;  // the platoon whose numbers the aggregate is
    for (const PlatoonNumbers& p : record.platoons) {
      if (p.condition31 && p.condition31->max_attempts == c31.max_attempts && p.condition31->bound_per_s == c31.bound_per_s) {
        which = " (platoon '" + p.name + "')";
        break;
      }
    }
    const std::string worst = "Each platoon's followers against the bound (ε − σ)/((ε + Λ)ϑ) with its own ϑ. Furthest from its bound" +
                              which + ": " + count(c31.max_attempts) + " attempts, i.e. " + f(c31.rate_per_s) +
                              " per second against " + f(c31.bound_per_s) + " per second: " +
                              (c31.holds ? "holds, so every platoon does." : "violated.");
    html << "<p" << (c31.holds ? "" : " class=\"warning\"") << ">" << html_escape(worst) << "</p>\n";
    md << worst << "\n\n";
    ReportTable rows{{"platoons", "trains", "largest attempts", "rate [1/s]", "bound [1/s]", "holds"}, {}};
    auto same = [](const std::optional<Condition31>& a, const std::optional<Condition31>& b) {
      return a.has_value() == b.has_value() &&
             (!a || (a->max_attempts == b->max_attempts && a->bound_per_s == b->bound_per_s && a->holds == b->holds));
    };
    const auto& ps = record.platoons;
    for (std::size_t a = 0, b = 0; a < ps.size(); a = b) {
      for (b = a + 1; b < ps.size() && same(ps[b].condition31, ps[a].condition31);) ++b;
      const PlatoonNumbers& last = ps[b - 1];
      const std::optional<Condition31>& c = ps[a].condition31;
      rows.rows.push_back({b - a == 1 ? ps[a].name : ps[a].name + " … " + last.name + " (" + std::to_string(b - a) + ")",
                           std::to_string(ps[a].leader) + "–" + std::to_string(last.leader + last.followers),
                           c ? count(c->max_attempts) : "-", c ? f(c->rate_per_s) : "-", c ? f(c->bound_per_s) : "-",
                           c ? yes_no(c->holds) : "-"});
    }
    table(html, md, rows, "platoon_condition31");
  }

  heading(html, md, "timeline", "Timeline actions");
  if (record.timeline.empty()) {
    note(html, md, "The scenario has no timeline actions.");
  } else {
    ReportTable t{{"t [s]", "action", "what"}, {}};
    for (const TimelineEntry& e : record.timeline) t.rows.push_back({f(e.at_s, 9), e.action, e.detail});
    table(html, md, t, "timeline_actions");
  }

  // Per-train numbers, in two tables that fit the page: packets; tracking and detection.
  heading(html, md, "trains", "Trains");
  ReportTable packets_table{{"train", "samples", "sent", "suppressed", "suppressed %", "delivered", "dropped attack",
                             "dropped loss", "dropped queue", "dropped failure"},
                            {}};
  ReportTable tracking{{"train", "min inter-event [s]", "mean inter-event [s]", "peak |pos err| [m]", "final |pos err| [m]",
                        "peak |vel err| [m/s]", "final |vel err| [m/s]", "min spacing [m]"},
                       {}};
  for (const TrainNumbers& t : record.trains) {
    const DropCounts& d = t.packets_dropped;
    packets_table.rows.push_back({std::to_string(t.id), count(t.samples), count(t.packets_sent), count(t.packets_suppressed),
                                  f(100.0 * t.suppressed_ratio), count(t.packets_delivered), count(d.attack), count(d.loss),
                                  count(d.queue), count(d.failure)});
    tracking.rows.push_back({std::to_string(t.id), f(t.min_inter_event_s), f(t.mean_inter_event_s),
                             f(t.peak_abs_position_error_m), f(t.final_abs_position_error_m),
                             f(t.peak_abs_velocity_error_mps), f(t.final_abs_velocity_error_mps), f(t.min_spacing_m, 7)});
  }
  html << "<h3>Packets</h3>\n";
  md << "### Packets\n\n";
  table(html, md, packets_table, "train_packets");
  html << "<h3>Tracking</h3>\n";
  md << "### Tracking\n\n";
  table(html, md, tracking, "train_tracking");

  heading(html, md, "attacks", "Attack and failure intervals");
  if (record.attacks.empty()) {
    note(html, md, "The run had no attack or failure interval.");
  } else {
    ReportTable attacks{{"#", "target", "start [s]", "end [s]", "class", "cause", "cut off", "copies dropped"}, {}};
    for (std::size_t i = 0; i < record.attacks.size(); ++i) {
      const AttackNumbers& a = record.attacks[i];
      std::string cut;
      for (std::uint32_t c : a.cut_off) cut += (cut.empty() ? "" : " ") + std::to_string(c);
      attacks.rows.push_back({std::to_string(i), a.target, f(a.start_s, 9), f(a.end_s, 9), a.classification, a.cause,
                              cut.empty() ? "-" : cut, count(a.packets_dropped)});
    }
    table(html, md, attacks, "attack_intervals");
  }
  heading(html, md, "detection", "Detection (identification signal, section 3.1)");
  ReportTable detection{{"train", "detection delays [s]", "missed", "true alarms", "false alarms", "flagged time [s]"}, {}};
  for (const TrainNumbers& t : record.trains) {
    const DetectorNumbers& d = t.detector;
    detection.rows.push_back({std::to_string(t.id), list(d.detection_delays_s, ""), count(d.missed_detections),
                              count(d.true_alarms), count(d.false_alarms), f(d.flagged_time_s)});
  }
  table(html, md, detection, "detection_delays");

  // The packet accounting (with the record's `packets` section: every run since it exists).
  if (record.packets) {  // it has its own heading
    write_packet_accounting_html(html, *record.packets);
    write_packet_accounting_markdown(md, *record.packets);
  } else if (!record.link_drops.empty() || packets_recorded) {
    heading(html, md, "packets", "Packets");
    note(html, md, "This folder was written before the packet accounting existed: dropped copies per link, from packets.csv.");
    ReportTable links{{"link", "attack", "loss", "queue", "failure"}, {}};
    for (const LinkDrops& l : record.link_drops) {
      links.rows.push_back({l.link, count(l.dropped.attack), count(l.dropped.loss), count(l.dropped.queue),
                            count(l.dropped.failure)});
    }
    table(html, md, links, "link_drops");
  } else {
    heading(html, md, "packets", "Packets");
    note(html, md, "Not recorded: this folder has neither the packet accounting (summary.json `packets`) nor packets.csv.");
  }

  if (!record.live.is_null()) live_section(html, md, record.live);

  // The plots, under their sections (the same plots as `report --figures`).
  const std::vector<ReportPlot> plots = report_plots(record, data, packets_recorded);
  std::string section;
  for (const ReportPlot& plot : plots) {
    if (plot.section != section) {
      section = plot.section;
      html << "<h2>" << html_escape(section == "Packet drops" ? "Packet drop charts" : section) << "</h2>\n";
      if (section == "Tracking") {
        html << "<p class=\"note\">Grey bands on every time plot: attack intervals; light grey: link failures.</p>\n";
      }
    }
    html << svg::figure(plot.svg);
  }
  if (!data.has_timeseries) {
    html << "<p class=\"note\">No time plots: timeseries.csv was not written (outputs.files).</p>\n";
  }
  if (!data.has_events) {
    html << "<p class=\"note\">No trigger-interval plot: events.csv was not written (outputs.files).</p>\n";
  }
  html << "</body></html>\n";
  html_file.commit();
  md_file.commit();
}

RunRecord read_run_record(const std::string& dir_text) {
  const fs::path path = fs::path(dir_text) / "summary.json";
  auto damaged = [&](const std::string& where, const std::string& what) {
    throw DamagedInputError(path.string() + where + ": error: " + what);
  };
  std::error_code ec;
  if (!fs::exists(path, ec)) damaged("", "missing (is " + dir_text + " a folder written by railcosim run?)");
  if (!fs::is_regular_file(path, ec)) damaged("", "not a regular file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) damaged("", "cannot read the file");
  const std::string text = bytes.str();
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // The line of the byte where parsing stopped.
    const std::size_t at = std::min<std::size_t>(e.byte, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    damaged(":" + std::to_string(line), std::string("not valid JSON (damaged or truncated?): ") + e.what());
  } catch (const std::exception& e) {
    damaged("", std::string("not valid JSON: ") + e.what());
  }
  try {
    return run_record_from_json(summary);
  } catch (const std::exception& e) {
    damaged("", e.what());
  }
  throw std::logic_error("unreachable");
}

// Every train of the run, leaders included, as the run counted them when it sized its plots
// (scenarios::total_trains): summary.json's trains[] lists the followers only, and a line has a
// leader per platoon; the packet accounting lists every train. A folder older than it has one.
std::size_t trains_of(const RunRecord& record) {
  std::size_t trains = record.trains.size() + 1;
  if (record.packets) {
    for (const SenderCounts& s : record.packets->by_sender) trains = std::max<std::size_t>(trains, std::size_t{s.train} + 1);
  }
  return trains;
}

RunFolder read_run_folder(const std::string& dir_text) {
  const fs::path dir(dir_text);
  RunFolder folder{read_run_record(dir_text), ReportSeries(1), true};
  RunRecord& record = folder.record;
  ReportSeries& data = folder.series;
  data = ReportSeries(trains_of(record));
  const fs::path ts = dir / "timeseries.csv", ev = dir / "events.csv", pk = dir / "packets.csv";
  // A file summary.json lists in `files` must be there.
  for (const std::string& f : record.files) {
    if (f != "timeseries.csv" && f != "events.csv" && f != "packets.csv") continue;
    std::error_code ec;
    if (!fs::is_regular_file(dir / f, ec)) {
      throw DamagedInputError((dir / f).string() + ": error: missing (summary.json lists it in `files`)");
    }
  }
  if (std::find(record.files.begin(), record.files.end(), "live.json") != record.files.end()) {
    const fs::path lj = dir / "live.json";
    std::error_code ec;
    if (!fs::is_regular_file(lj, ec)) {
      throw DamagedInputError(lj.string() + ": error: missing (summary.json lists it in `files`)");
    }
    std::ifstream in(lj, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    try {
      record.live = nlohmann::json::parse(bytes.str());
    } catch (const std::exception& e) {
      throw DamagedInputError(lj.string() + ": error: not valid JSON (damaged or truncated?): " + e.what());
    }
    check_live_json(record.live, lj.string());
  }
  data.has_timeseries = fs::exists(ts);
  if (data.has_timeseries) {
    CsvReader csv(ts.string());
    data.read_timeseries(csv);
  }
  data.has_events = fs::exists(ev);
  if (data.has_events) {
    CsvReader csv(ev.string());
    data.read_events(csv);
  }
  const bool accounting = record.packets.has_value();
  folder.packets_recorded = accounting || fs::exists(pk);
  if (fs::exists(pk)) {
    // Checked through to the end; a summary.json older than link_drops gets them from here.
    CsvReader csv(pk.string());
    const std::size_t cl = csv.column("link"), co = csv.column("outcome");
    for (const char* c : {"t_s", "message_id", "kind", "source", "destination", "size_bytes", "resolved_s", "latency_s", "attack"}) {
      csv.column(c);
    }
    const std::size_t ct = csv.column("t_s"), cs = csv.column("source"), cd = csv.column("destination");
    std::map<std::string, DropCounts> by_link;
    while (csv.next()) {
      csv.number(ct);
      csv.integer(cs);
      csv.integer(cd);
      const std::string& outcome = csv.field(co);
      if (outcome == "delivered" || outcome == "in_flight") continue;
      DropCounts& d = by_link[csv.field(cl).empty() ? "(none)" : csv.field(cl)];
      if (outcome == "attack") ++d.attack;
      else if (outcome == "loss") ++d.loss;
      else if (outcome == "queue") ++d.queue;
      else if (outcome == "failure") ++d.failure;
      else csv.fail("column 'outcome': '" + outcome + "' is not delivered, in_flight, attack, failure, loss or queue");
    }
    if (record.link_drops.empty()) {
      for (const auto& [link, d] : by_link) record.link_drops.push_back({link, d});
    }
  }
  return folder;
}

void write_report(const std::string& dir_text) {
  // report.html and report.md would replace files of the same names: only in a folder that is ours.
  // (No folder at all is read_run_folder's error: summary.json missing, exit 2.)
  std::error_code ec;
  if (fs::is_directory(dir_text, ec) && !has_run_folder_marker(dir_text)) {  // a link: its folder
    throw OutputExistsError(dir_text + " is not a folder railcosim run wrote (no " + std::string(kRunFolderMarker) +
                            " in it); report writes report.html and report.md only into a run folder");
  }
  const RunFolder folder = read_run_folder(dir_text);
  write_report(folder.record, folder.series, dir_text, folder.packets_recorded);
}

}  // namespace railcosim::outputs
