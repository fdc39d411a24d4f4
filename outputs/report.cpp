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
#include "outputs/report_table.h"

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;


std::string f(double v, int precision = 4) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  o.precision(precision);
  o << v;
  return o.str();
}

const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
const char* color(std::size_t i) { return kColors[i % 8]; }

struct Series {
  std::string name;
  std::vector<double> x, y;
};

struct Shade {
  double start, end;
  bool failure;
  std::string label;
};

// Round numbers for axis ticks.
std::vector<double> ticks(double lo, double hi, int target = 6) {
  std::vector<double> out;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  // Counted, not accumulated: with a range far below the values' precision (a damaged file),
  // t += step would not move.
  const double first = std::ceil(lo / step) * step;
  for (int i = 0; i <= 4 * target; ++i) {
    const double t = first + i * step;
    if (!(t <= hi + step * 1e-9)) break;
    out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  if (out.empty()) out.push_back(lo);
  return out;
}

enum class Style { line, step, points };

std::string plot(const std::string& id, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                 const std::vector<Series>& series, const std::vector<Shade>& shades, double x0, double x1,
                 Style style = Style::line) {
  const double W = 760, H = 300, L = 70, R = 130, T = 30, B = 45;
  double y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series) {
    for (double v : s.y) {
      if (std::isfinite(v)) {
        y0 = std::min(y0, v);
        y1 = std::max(y1, v);
      }
    }
  }
  if (!std::isfinite(y0)) y0 = 0, y1 = 1;
  if (y1 - y0 < 1e-12) {
    const double pad = std::max(1e-6, std::abs(y0) * 0.05 + 0.5);
    y0 -= pad;
    y1 += pad;
  }
  const double pad = (y1 - y0) * 0.05;
  y0 -= pad;
  y1 += pad;
  if (!(x1 > x0)) x1 = x0 + 1;
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double y) { return T + (y1 - y) / (y1 - y0) * (H - T - B); };
  std::ostringstream o;
  o << "<figure><svg class=\"plot\" id=\"" << id << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W
    << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\" aria-label=\"" << html_escape(title)
    << "\">\n<title>" << html_escape(title) << "</title>\n";
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"#fff\" stroke=\"#444\"/>\n";
  for (const Shade& s : shades) {
    const double a = X(std::max(x0, s.start)), b = X(std::min(x1, s.end));
    if (b <= a) continue;
    o << "<rect class=\"" << (s.failure ? "failure" : "attack") << "\" x=\"" << f(a, 6) << "\" y=\"" << T
      << "\" width=\"" << f(b - a, 6) << "\" height=\"" << H - T - B << "\" fill=\"#bbb\" fill-opacity=\""
      << (s.failure ? "0.25" : "0.5") << "\"><title>" << html_escape(s.label) << "</title></rect>\n";
  }
  for (double t : ticks(x0, x1)) {
    o << "<line x1=\"" << f(X(t), 6) << "\" x2=\"" << f(X(t), 6) << "\" y1=\"" << H - B << "\" y2=\"" << H - B + 5
      << "\" stroke=\"#444\"/><text x=\"" << f(X(t), 6) << "\" y=\"" << H - B + 18
      << "\" text-anchor=\"middle\" font-size=\"11\">" << f(t) << "</text>\n";
  }
  for (double t : ticks(y0, y1, 5)) {
    o << "<line x1=\"" << L - 5 << "\" x2=\"" << W - R << "\" y1=\"" << f(Y(t), 6) << "\" y2=\"" << f(Y(t), 6)
      << "\" stroke=\"#eee\"/><text x=\"" << L - 8 << "\" y=\"" << f(Y(t) + 4, 6)
      << "\" text-anchor=\"end\" font-size=\"11\">" << f(t) << "</text>\n";
  }
  o << "<text class=\"xlabel\" x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\" font-size=\"12\">"
    << html_escape(xlabel) << "</text>\n";
  o << "<text class=\"ylabel\" transform=\"translate(16," << (T + H - B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(ylabel) << "</text>\n";
  o << "<text x=\"" << L << "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">" << html_escape(title) << "</text>\n";
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    if (style == Style::points) {
      o << "<g class=\"series\" fill=\"" << color(k) << "\">";
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (std::isfinite(s.y[i])) o << "<circle cx=\"" << f(X(s.x[i]), 6) << "\" cy=\"" << f(Y(s.y[i]), 6) << "\" r=\"1.8\"/>";
      }
      o << "</g>\n";
    } else {
      o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << color(k) << "\" stroke-width=\"1.3\" points=\"";
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!std::isfinite(s.y[i])) continue;
        if (style == Style::step && i > 0) o << f(X(s.x[i]), 6) << ',' << f(Y(s.y[i - 1]), 6) << ' ';
        o << f(X(s.x[i]), 6) << ',' << f(Y(s.y[i]), 6) << ' ';
      }
      o << "\"/>\n";
    }
    o << "<rect x=\"" << W - R + 12 << "\" y=\"" << T + 16 * k << "\" width=\"12\" height=\"3\" fill=\"" << color(k)
      << "\"/><text x=\"" << W - R + 30 << "\" y=\"" << T + 16 * k + 5 << "\" font-size=\"11\">" << html_escape(s.name) << "</text>\n";
  }
  o << "</svg></figure>\n";
  return o.str();
}

// Horizontal bar chart of labelled counts.
std::string bars(const std::string& id, const std::string& title, const std::string& unit,
                 const std::vector<std::pair<std::string, double>>& values) {
  const double W = 760, row = 20, L = 200, R = 80;
  const double H = 40 + row * static_cast<double>(std::max<std::size_t>(1, values.size()));
  double vmax = 0;
  for (const auto& [k, v] : values) vmax = std::max(vmax, v);
  std::ostringstream o;
  o << "<figure><svg class=\"bars\" id=\"" << id << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W
    << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\" aria-label=\"" << html_escape(title)
    << "\"><title>" << html_escape(title) << "</title>\n<text x=\"4\" y=\"16\" font-size=\"13\" font-weight=\"bold\">"
    << html_escape(title) << " (" << html_escape(unit) << ")</text>\n";
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double y = 28 + row * static_cast<double>(i);
    const double w = vmax > 0 ? values[i].second / vmax * (W - L - R) : 0;
    o << "<text x=\"" << L - 6 << "\" y=\"" << y + 13 << "\" text-anchor=\"end\" font-size=\"11\">" << html_escape(values[i].first)
      << "</text><rect x=\"" << L << "\" y=\"" << y + 2 << "\" width=\"" << f(w, 6) << "\" height=\"" << row - 6
      << "\" fill=\"#4c72b0\"/><text x=\"" << L + w + 6 << "\" y=\"" << y + 13 << "\" font-size=\"11\">"
      << f(values[i].second, 10) << "</text>\n";
  }
  if (values.empty()) o << "<text x=\"" << L << "\" y=\"40\" font-size=\"11\">no packets dropped</text>\n";
  o << "</svg></figure>\n";
  return o.str();
}

using Table = ReportTable;

std::string count(std::uint64_t v) { return std::to_string(v); }

}  // namespace

void write_report(const RunRecord& record, const ReportSeries& data, const std::string& dir_text) {
  const fs::path dir(dir_text);
  const Provenance& p = record.provenance;
  const double duration = record.duration_s;
  const std::string& name = p.scenario_name;
  std::vector<Shade> shades;
  for (const AttackNumbers& a : record.attacks) {
    shades.push_back({a.start_s, a.end_s, a.cause == "failure", a.target + " " + a.classification});
  }

  // report.html goes straight to its file (a 10^3-train report is tens of MB); report.md is small.
  BufferedFile html_file((dir / "report.html").string());
  std::ostream& html = html_file.stream();
  std::ostringstream md;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>railcosim report: " << html_escape(name)
       << "</title>\n<style>body{font-family:sans-serif;max-width:900px;margin:1em auto;color:#222}"
          "table{border-collapse:collapse;margin:0.5em 0;font-size:0.8em}td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}"
          "th{background:#eee}figure{margin:0.5em 0}h2{border-bottom:1px solid #ccc}.note{color:#555;font-size:0.9em}"
          ".warning{color:#a00}</style></head><body>\n";
  html << "<h1>railcosim report: " << html_escape(name) << "</h1>\n<p>Scenario <code>" << html_escape(p.scenario)
       << "</code> (sha256 <code>" << html_escape(p.scenario_sha256.substr(0, 16)) << "…</code>), seed " << p.seed << ", "
       << f(duration) << " s simulated, sampling period " << f(record.sampling_period_s) << " s, network "
       << html_escape(record.network) << ", railcosim " << html_escape(p.railcosim_version) << ".";
  std::string diverged;
  if (record.diverged()) {
    diverged = "The run diverged at t = " + f(record.diverged_at_s) +
               " s: a position error exceeded the divergence limit of " + f(record.divergence_limit_m) +
               " m and the fleet stopped (the plots end there).";
    html << " <strong id=\"diverged\">" << html_escape(diverged) << "</strong>";
  }
  html << "</p>\n<p class=\"note\">Grey bands on every time plot: attack intervals; light grey: link failures.</p>\n";
  md << "# railcosim report: " << name << "\n\nScenario `" << p.scenario << "`, seed " << p.seed << ", " << f(duration)
     << " s simulated. Plots: see report.html.\n\n";
  if (!diverged.empty()) md << "**" << diverged << "**\n\n";
  if (!record.warnings.empty()) {
    html << "<h2>Warnings</h2>\n<ul id=\"warnings\">\n";
    md << "## Warnings\n\n";
    for (const Warning& w : record.warnings) {
      html << "<li class=\"warning\"><code>" << html_escape(w.code) << "</code>: " << html_escape(w.message) << "</li>\n";
      md << "- `" << w.code << "`: " << w.message << "\n";
    }
    html << "</ul>\n";
    md << "\n";
  }

  // Per-train summary.
  Table per_train{{"train", "samples", "sent", "suppressed", "suppressed %", "delivered", "dropped attack", "dropped loss",
                   "dropped queue", "dropped failure", "min inter-event s", "mean inter-event s", "peak |pos err| m", "final |pos err| m",
                   "peak |vel err| m/s", "min spacing m", "true alarms", "false alarms"}, {}};
  std::vector<std::pair<std::string, double>> by_train_bars, by_cause_bars;
  std::map<std::string, double> cause_totals{{"attack", 0}, {"failure", 0}, {"loss", 0}, {"queue", 0}};
  for (const TrainNumbers& t : record.trains) {
    const DropCounts& d = t.packets_dropped;
    cause_totals["attack"] += static_cast<double>(d.attack);
    cause_totals["loss"] += static_cast<double>(d.loss);
    cause_totals["queue"] += static_cast<double>(d.queue);
    cause_totals["failure"] += static_cast<double>(d.failure);
    by_train_bars.emplace_back("train " + std::to_string(t.id), static_cast<double>(d.total()));
    per_train.rows.push_back({std::to_string(t.id), count(t.samples), count(t.packets_sent), count(t.packets_suppressed),
                              f(100.0 * t.suppressed_ratio), count(t.packets_delivered), count(d.attack), count(d.loss),
                              count(d.queue), count(d.failure), f(t.min_inter_event_s), f(t.mean_inter_event_s),
                              f(t.peak_abs_position_error_m), f(t.final_abs_position_error_m),
                              f(t.peak_abs_velocity_error_mps), f(t.min_spacing_m, 7), count(t.detector.true_alarms),
                              count(t.detector.false_alarms)});
  }
  for (const auto& [k, v] : cause_totals) by_cause_bars.emplace_back(k, v);
  html << "<h2>Trains</h2>\n" << per_train.html();
  md << "## Trains\n\n" << per_train.md();

  // Attack intervals.
  Table attacks{{"#", "target", "start s", "end s", "class", "cause", "cut off", "packets dropped"}, {}};
  std::vector<std::pair<std::string, double>> by_attack_bars;
  for (std::size_t i = 0; i < record.attacks.size(); ++i) {
    const AttackNumbers& a = record.attacks[i];
    std::string cut;
    for (std::uint32_t c : a.cut_off) cut += (cut.empty() ? "" : " ") + std::to_string(c);
    attacks.rows.push_back({std::to_string(i), a.target, f(a.start_s), f(a.end_s), a.classification, a.cause, cut,
                            count(a.packets_dropped)});
    by_attack_bars.emplace_back("#" + std::to_string(i) + " " + a.target, static_cast<double>(a.packets_dropped));
  }
  html << "<h2>Attack and failure intervals</h2>\n" << attacks.html();
  md << "## Attack and failure intervals\n\n" << attacks.md();

  // Packet drops. With the record's `packets` section (every run since it exists): the one
  // accounting's tables, leader included; older folders: the per-link counters.
  std::map<std::string, DropCounts> by_link;
  for (const LinkDrops& l : record.link_drops) by_link[l.link] = l.dropped;
  std::vector<std::pair<std::string, double>> by_link_bars;
  for (const auto& [link, d] : by_link) by_link_bars.emplace_back(link, static_cast<double>(d.total()));
  const bool accounting = record.packets.is_object() && record.packets.contains("by_cause");
  if (accounting) {
    by_cause_bars.clear();
    for (const auto& [cause, n] : record.packets["by_cause"].items()) {
      by_cause_bars.emplace_back(cause, n.get<double>());
    }
    by_train_bars.insert(by_train_bars.begin(),
                         {"leader", static_cast<double>(record.leader.packets_dropped.total())});
  }
  Table links{{"link", "attack", "loss", "queue", "failure"}, {}};
  for (const auto& [link, d] : by_link) {
    links.rows.push_back({link, f(static_cast<double>(d.attack), 10), f(static_cast<double>(d.loss), 10),
                          f(static_cast<double>(d.queue), 10), f(static_cast<double>(d.failure), 10)});
  }
  Table causes{{"cause", "copies dropped"}, {}};
  for (const auto& [k, v] : by_cause_bars) causes.rows.push_back({k, f(v, 10)});
  if (accounting) {
    // The accounting's own section (identity, by cause, by sender x kind, by link), then charts.
    // The record keeps the section as nlohmann::json; the renderers take ordered_json: one copy.
    const nlohmann::ordered_json packets = nlohmann::ordered_json::parse(record.packets.dump());
    html << packet_accounting_html(packets)
         << "<h3>Charts</h3>\n"
         << bars("drops_by_train", "Dropped copies by sending train", "copies", by_train_bars)
         << bars("drops_by_cause", "Dropped copies by cause", "copies", by_cause_bars)
         << bars("drops_by_link", "Dropped copies by link", "copies", by_link_bars)
         << bars("drops_by_attack", "Dropped copies by attack interval", "copies", by_attack_bars);
    md << packet_accounting_markdown(packets);
  } else {  // a folder written before summary.json had `packets`
    html << "<h2>Packet drops</h2>\n<p class=\"note\">A packet is one copy of a message for one listener. Dropped copies "
            "by the sending train, by the network link where they were lost, by cause and by attack interval.</p>\n"
         << "<h3>By train</h3>\n" << bars("drops_by_train", "Dropped copies by sending train", "copies", by_train_bars)
         << "<h3>By cause</h3>\n" << causes.html() << bars("drops_by_cause", "Dropped copies by cause", "copies", by_cause_bars)
         << "<h3>By link</h3>\n" << links.html() << bars("drops_by_link", "Dropped copies by link", "copies", by_link_bars)
         << "<h3>By attack interval</h3>\n" << bars("drops_by_attack", "Dropped copies by attack interval", "copies", by_attack_bars);
    md << "## Packet drops\n\n### By cause\n\n" << causes.md() << "### By link\n\n" << links.md();
  }

  // Time plots from the thinned series.
  if (data.has_timeseries) {
    auto series_of = [&](Plotted column, bool include_leader) {
      std::vector<Series> out;
      for (const auto& [train, s] : data.series()) {
        if (train == 0 && !include_leader) continue;
        out.push_back({train == 0 ? std::string("leader") : "train " + std::to_string(train), s.t,
                       s.y[static_cast<std::size_t>(column)]});
      }
      return out;
    };
    html << "<h2>Tracking</h2>\n"
         << plot("position_error", "Tracking position error of each train (cf. figs. 5, 10)", "time t [s]",
                 "position error S_i + i s - S_0 [m]", series_of(Plotted::position_error, false), shades, 0, duration)
         << plot("velocity_error", "Tracking velocity error of each train (cf. figs. 4, 9)", "time t [s]",
                 "velocity error v_i - v_0 [m/s]", series_of(Plotted::velocity_error, false), shades, 0, duration)
         << plot("position", "Position of each train (cf. figs. 6, 8, 12)", "time t [s]", "position S_i [m]",
                 series_of(Plotted::position, true), shades, 0, duration)
         << plot("velocity", "Velocity of each train (cf. figs. 7, 11)", "time t [s]", "velocity v_i [m/s]",
                 series_of(Plotted::velocity, true), shades, 0, duration)
         << plot("accel_demand", "Acceleration demand u_i of each follower", "time t [s]", "demand u_i [m/s^2]",
                 series_of(Plotted::accel_demand, false), shades, 0, duration)
         << "<h2>Triggering and detection</h2>\n"
         << plot("beta", "Attack detector output beta_i (1 = communication interruption)", "time t [s]",
                 "beta_i [0/1]", series_of(Plotted::beta, false), shades, 0, duration, Style::step)
         << plot("threshold", "Adaptive trigger threshold rho_i(t) (eq. 13)", "time t [s]", "rho_i [-]",
                 series_of(Plotted::threshold, false), shades, 0, duration);
  }
  if (data.has_events) {
    std::vector<Series> list;
    for (const auto& [train, p] : data.inter_event()) list.push_back({"train " + std::to_string(train), p.x, p.y});
    html << plot("inter_event", "Trigger instants and inter-event intervals (cf. fig. 13)", "trigger time t_k [s]",
                 "interval t_k - t_(k-1) [s]", list, shades, 0, duration, Style::points);
  }
  html << "</body></html>\n";
  html_file.commit();
  write_file_atomically((dir / "report.md").string(), md.str());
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

void write_report(const std::string& dir_text) {
  const fs::path dir(dir_text);
  RunRecord record = read_run_record(dir_text);
  ReportSeries data(record.trains.size() + 1);
  const fs::path ts = dir / "timeseries.csv", ev = dir / "events.csv", pk = dir / "packets.csv";
  // A file summary.json lists must be there (a folder written before `files` lists none).
  for (const std::string& f : record.files) {
    if (f != "timeseries.csv" && f != "events.csv" && f != "packets.csv") continue;
    std::error_code ec;
    if (!fs::is_regular_file(dir / f, ec)) {
      throw DamagedInputError((dir / f).string() + ": error: missing (summary.json lists it in `files`)");
    }
  }
  if (fs::exists(ts)) {
    CsvReader csv(ts.string());
    data.read_timeseries(csv);
    data.has_timeseries = true;
  }
  if (fs::exists(ev)) {
    CsvReader csv(ev.string());
    data.read_events(csv);
    data.has_events = true;
  }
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
  write_report(record, data, dir_text);
}

}  // namespace railcosim::outputs
