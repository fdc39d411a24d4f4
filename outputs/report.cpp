#include "outputs/report.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "outputs/output_writer.h"

namespace railcosim::outputs {
namespace {

namespace fs = std::filesystem;

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  out.push_back(cell);
  return out;
}

Csv read_csv(const fs::path& path) {
  Csv csv;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return csv;
  csv.header = split(line);
  while (std::getline(in, line)) {
    if (!line.empty()) csv.rows.push_back(split(line));
  }
  return csv;
}

double to_d(const std::string& s) { return s.empty() ? std::nan("") : std::strtod(s.c_str(), nullptr); }

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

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
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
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
    << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\" aria-label=\"" << esc(title)
    << "\">\n<title>" << esc(title) << "</title>\n";
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"#fff\" stroke=\"#444\"/>\n";
  for (const Shade& s : shades) {
    const double a = X(std::max(x0, s.start)), b = X(std::min(x1, s.end));
    if (b <= a) continue;
    o << "<rect class=\"" << (s.failure ? "failure" : "attack") << "\" x=\"" << f(a, 6) << "\" y=\"" << T
      << "\" width=\"" << f(b - a, 6) << "\" height=\"" << H - T - B << "\" fill=\"#bbb\" fill-opacity=\""
      << (s.failure ? "0.25" : "0.5") << "\"><title>" << esc(s.label) << "</title></rect>\n";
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
    << esc(xlabel) << "</text>\n";
  o << "<text class=\"ylabel\" transform=\"translate(16," << (T + H - B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << esc(ylabel) << "</text>\n";
  o << "<text x=\"" << L << "\" y=\"18\" font-size=\"13\" font-weight=\"bold\">" << esc(title) << "</text>\n";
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
      << "\"/><text x=\"" << W - R + 30 << "\" y=\"" << T + 16 * k + 5 << "\" font-size=\"11\">" << esc(s.name) << "</text>\n";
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
    << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\" aria-label=\"" << esc(title)
    << "\"><title>" << esc(title) << "</title>\n<text x=\"4\" y=\"16\" font-size=\"13\" font-weight=\"bold\">"
    << esc(title) << " (" << esc(unit) << ")</text>\n";
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double y = 28 + row * static_cast<double>(i);
    const double w = vmax > 0 ? values[i].second / vmax * (W - L - R) : 0;
    o << "<text x=\"" << L - 6 << "\" y=\"" << y + 13 << "\" text-anchor=\"end\" font-size=\"11\">" << esc(values[i].first)
      << "</text><rect x=\"" << L << "\" y=\"" << y + 2 << "\" width=\"" << f(w, 6) << "\" height=\"" << row - 6
      << "\" fill=\"#4c72b0\"/><text x=\"" << L + w + 6 << "\" y=\"" << y + 13 << "\" font-size=\"11\">"
      << f(values[i].second, 10) << "</text>\n";
  }
  if (values.empty()) o << "<text x=\"" << L << "\" y=\"40\" font-size=\"11\">no packets dropped</text>\n";
  o << "</svg></figure>\n";
  return o.str();
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string html() const {
    std::ostringstream o;
    o << "<table><thead><tr>";
    for (const auto& h : header) o << "<th>" << esc(h) << "</th>";
    o << "</tr></thead><tbody>\n";
    for (const auto& r : rows) {
      o << "<tr>";
      for (const auto& c : r) o << "<td>" << esc(c) << "</td>";
      o << "</tr>\n";
    }
    o << "</tbody></table>\n";
    return o.str();
  }
  std::string md() const {
    std::ostringstream o;
    o << '|';
    for (const auto& h : header) o << ' ' << h << " |";
    o << "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) o << "---|";
    o << '\n';
    for (const auto& r : rows) {
      o << '|';
      for (const auto& c : r) o << ' ' << c << " |";
      o << '\n';
    }
    return o.str() + "\n";
  }
};

}  // namespace

void write_report(const std::string& dir_text) {
  const fs::path dir(dir_text);
  std::ifstream in(dir / "summary.json");
  if (!in) throw std::runtime_error("no summary.json in " + dir.string() + " (not a finished railcosim run?)");
  nlohmann::json summary;
  try {
    in >> summary;
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read " + (dir / "summary.json").string() + ": " + e.what());
  }
  const double duration = summary.value("duration_s", 0.0);
  const std::string name = summary.value("scenario_name", std::string());
  std::vector<Shade> shades;
  for (const auto& a : summary["attacks"]) {
    shades.push_back({a.value("start_s", 0.0), a.value("end_s", 0.0), a.value("cause", std::string("attack")) == "failure",
                      a.value("target", std::string()) + " " + a.value("class", std::string())});
  }

  std::ostringstream html, md;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>railcosim report: " << esc(name)
       << "</title>\n<style>body{font-family:sans-serif;max-width:900px;margin:1em auto;color:#222}"
          "table{border-collapse:collapse;margin:0.5em 0;font-size:0.8em}td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}"
          "th{background:#eee}figure{margin:0.5em 0}h2{border-bottom:1px solid #ccc}.note{color:#555;font-size:0.9em}"
          "</style></head><body>\n";
  html << "<h1>railcosim report: " << esc(name) << "</h1>\n<p>scenarios::Scenario <code>" << esc(summary.value("scenario", std::string()))
       << "</code> (sha256 <code>" << esc(summary.value("scenario_sha256", std::string()).substr(0, 16))
       << "…</code>), seed " << summary.value("seed", 0) << ", " << f(duration) << " s simulated, sampling period "
       << f(summary.value("sampling_period_s", 0.0)) << " s, network " << esc(summary.value("network", std::string()))
       << ", railcosim " << esc(summary.value("railcosim_version", std::string())) << ".";
  std::string diverged;
  if (summary.value("diverged", false)) {
    const auto& at = summary["diverged_at_s"];
    diverged = "The run diverged at t = " + (at.is_number() ? f(at.get<double>()) : std::string("?")) +
               " s: a position error exceeded the divergence limit of " + f(summary.value("divergence_limit_m", 0.0)) +
               " m and the fleet stopped (the plots end there).";
    html << " <strong id=\"diverged\">" << esc(diverged) << "</strong>";
  }
  html << "</p>\n<p class=\"note\">Grey bands on every time plot: attack intervals; light grey: link failures.</p>\n";
  md << "# railcosim report: " << name << "\n\nScenario `" << summary.value("scenario", std::string()) << "`, seed "
     << summary.value("seed", 0) << ", " << f(duration) << " s simulated. Plots: see report.html.\n\n";
  if (!diverged.empty()) md << "**" << diverged << "**\n\n";

  // Per-train summary.
  Table per_train{{"train", "samples", "sent", "suppressed", "suppressed %", "delivered", "dropped attack", "dropped loss",
                   "dropped queue", "min inter-event s", "mean inter-event s", "peak |pos err| m", "final |pos err| m",
                   "peak |vel err| m/s", "min spacing m", "true alarms", "false alarms"}, {}};
  std::vector<std::pair<std::string, double>> by_train_bars, by_cause_bars;
  std::map<std::string, double> cause_totals{{"attack", 0}, {"loss", 0}, {"queue", 0}};
  for (const auto& t : summary["trains"]) {
    const auto& d = t["packets_dropped"];
    const double dropped = d.value("attack", 0.0) + d.value("loss", 0.0) + d.value("queue", 0.0);
    for (auto& [k, v] : cause_totals) v += d.value(k, 0.0);
    by_train_bars.emplace_back("train " + std::to_string(t.value("id", 0)), dropped);
    per_train.rows.push_back({std::to_string(t.value("id", 0)), std::to_string(t.value("samples", 0)),
                              std::to_string(t.value("packets_sent", 0)), std::to_string(t.value("packets_suppressed", 0)),
                              f(100.0 * t.value("suppressed_ratio", 0.0)), std::to_string(t.value("packets_delivered", 0)),
                              std::to_string(d.value("attack", 0)), std::to_string(d.value("loss", 0)),
                              std::to_string(d.value("queue", 0)), f(t.value("min_inter_event_s", 0.0)),
                              f(t.value("mean_inter_event_s", 0.0)), f(t.value("peak_abs_position_error_m", 0.0)),
                              f(t.value("final_abs_position_error_m", 0.0)), f(t.value("peak_abs_velocity_error_mps", 0.0)),
                              f(t.value("min_spacing_m", 0.0), 7), std::to_string(t["detector"].value("true_alarms", 0)),
                              std::to_string(t["detector"].value("false_alarms", 0))});
  }
  for (const auto& [k, v] : cause_totals) by_cause_bars.emplace_back(k, v);
  html << "<h2>Trains</h2>\n" << per_train.html();
  md << "## Trains\n\n" << per_train.md();

  // Attack intervals.
  Table attacks{{"#", "target", "start s", "end s", "class", "cause", "cut off", "packets dropped"}, {}};
  std::vector<std::pair<std::string, double>> by_attack_bars;
  for (std::size_t i = 0; i < summary["attacks"].size(); ++i) {
    const auto& a = summary["attacks"][i];
    std::string cut;
    for (const auto& c : a["cut_off"]) cut += (cut.empty() ? "" : " ") + std::to_string(c.get<int>());
    attacks.rows.push_back({std::to_string(i), a.value("target", std::string()), f(a.value("start_s", 0.0)),
                            f(a.value("end_s", 0.0)), a.value("class", std::string()), a.value("cause", std::string()), cut,
                            std::to_string(a.value("packets_dropped", 0))});
    by_attack_bars.emplace_back("#" + std::to_string(i) + " " + a.value("target", std::string()), a.value("packets_dropped", 0.0));
  }
  html << "<h2>Attack and failure intervals</h2>\n" << attacks.html();
  md << "## Attack and failure intervals\n\n" << attacks.md();

  // Packet drops from packets.csv (by link) and the totals above.
  const Csv packets = read_csv(dir / "packets.csv");
  std::map<std::string, std::map<std::string, double>> by_link;  // link -> cause -> count
  if (!packets.header.empty()) {
    const int cl = packets.col("link"), co = packets.col("outcome");
    for (const auto& r : packets.rows) {
      if (co < 0 || r.size() <= static_cast<std::size_t>(std::max(cl, co))) continue;
      const std::string& outcome = r[static_cast<std::size_t>(co)];
      if (outcome == "delivered" || outcome == "in_flight") continue;
      by_link[cl >= 0 && !r[static_cast<std::size_t>(cl)].empty() ? r[static_cast<std::size_t>(cl)] : "(none)"][outcome] += 1;
    }
  }
  Table links{{"link", "attack", "loss", "queue"}, {}};
  std::vector<std::pair<std::string, double>> by_link_bars;
  for (const auto& [link, causes] : by_link) {
    auto get = [&](const char* c) { auto it = causes.find(c); return it == causes.end() ? 0.0 : it->second; };
    links.rows.push_back({link, f(get("attack"), 10), f(get("loss"), 10), f(get("queue"), 10)});
    by_link_bars.emplace_back(link, get("attack") + get("loss") + get("queue"));
  }
  Table causes{{"cause", "copies dropped"}, {}};
  for (const auto& [k, v] : cause_totals) causes.rows.push_back({k, f(v, 10)});
  html << "<h2>Packet drops</h2>\n<p class=\"note\">A packet is one copy of a message for one listener. Dropped copies "
          "by the sending train, by the network link where they were lost, by cause and by attack interval.</p>\n"
       << "<h3>By train</h3>\n" << bars("drops_by_train", "Dropped copies by sending train", "copies", by_train_bars)
       << "<h3>By cause</h3>\n" << causes.html() << bars("drops_by_cause", "Dropped copies by cause", "copies", by_cause_bars)
       << "<h3>By link</h3>\n" << links.html() << bars("drops_by_link", "Dropped copies by link", "copies", by_link_bars)
       << "<h3>By attack interval</h3>\n" << bars("drops_by_attack", "Dropped copies by attack interval", "copies", by_attack_bars);
  md << "## Packet drops\n\n### By cause\n\n" << causes.md() << "### By link\n\n" << links.md();

  // Time plots from timeseries.csv.
  const Csv ts = read_csv(dir / "timeseries.csv");
  if (!ts.header.empty()) {
    const int ct = ts.col("t_s"), ctr = ts.col("train");
    std::map<int, std::vector<const std::vector<std::string>*>> rows_by_train;
    for (const auto& r : ts.rows) rows_by_train[std::atoi(r[static_cast<std::size_t>(ctr)].c_str())].push_back(&r);
    auto series_of = [&](const std::string& column, bool include_leader) {
      std::vector<Series> out;
      const int c = ts.col(column);
      if (c < 0) return out;
      for (const auto& [train, rows] : rows_by_train) {
        if (train == 0 && !include_leader) continue;
        Series s{train == 0 ? std::string("leader") : "train " + std::to_string(train), {}, {}};
        const std::size_t stride = std::max<std::size_t>(1, rows.size() / 1500);
        for (std::size_t i = 0; i < rows.size(); i += stride) {
          s.x.push_back(to_d((*rows[i])[static_cast<std::size_t>(ct)]));
          s.y.push_back(to_d((*rows[i])[static_cast<std::size_t>(c)]));
        }
        out.push_back(std::move(s));
      }
      return out;
    };
    html << "<h2>Tracking</h2>\n"
         << plot("position_error", "Tracking position error of each train (cf. figs. 5, 10)", "time t [s]",
                 "position error S_i + i s - S_0 [m]", series_of("position_error_m", false), shades, 0, duration)
         << plot("velocity_error", "Tracking velocity error of each train (cf. figs. 4, 9)", "time t [s]",
                 "velocity error v_i - v_0 [m/s]", series_of("velocity_error_mps", false), shades, 0, duration)
         << plot("position", "Position of each train (cf. figs. 6, 8, 12)", "time t [s]", "position S_i [m]",
                 series_of("position_m", true), shades, 0, duration)
         << plot("velocity", "Velocity of each train (cf. figs. 7, 11)", "time t [s]", "velocity v_i [m/s]",
                 series_of("velocity_mps", true), shades, 0, duration)
         << plot("accel_demand", "Acceleration demand u_i of each follower", "time t [s]", "demand u_i [m/s^2]",
                 series_of("accel_demand_mps2", false), shades, 0, duration)
         << "<h2>Triggering and detection</h2>\n"
         << plot("beta", "Attack detector output beta_i (1 = communication interruption)", "time t [s]",
                 "beta_i [0/1]", series_of("beta", false), shades, 0, duration, Style::step)
         << plot("threshold", "Adaptive trigger threshold rho_i(t) (eq. 13)", "time t [s]", "rho_i [-]",
                 series_of("threshold", false), shades, 0, duration);
  }
  const Csv events = read_csv(dir / "events.csv");
  if (!events.header.empty()) {
    const int ct = events.col("t_s"), ctr = events.col("train"), ce = events.col("event"), cv = events.col("value");
    std::map<int, Series> intervals;
    for (const auto& r : events.rows) {
      const std::string& e = r[static_cast<std::size_t>(ce)];
      if ((e != "trigger" && e != "attempt") || r[static_cast<std::size_t>(cv)].empty()) continue;
      const int train = std::atoi(r[static_cast<std::size_t>(ctr)].c_str());
      Series& s = intervals[train];
      s.name = "train " + std::to_string(train);
      s.x.push_back(to_d(r[static_cast<std::size_t>(ct)]));
      s.y.push_back(to_d(r[static_cast<std::size_t>(cv)]));
    }
    std::vector<Series> list;
    for (auto& [k, s] : intervals) list.push_back(std::move(s));
    html << plot("inter_event", "Trigger instants and inter-event intervals (cf. fig. 13)", "trigger time t_k [s]",
                 "interval t_k - t_(k-1) [s]", list, shades, 0, duration, Style::points);
  }
  html << "</body></html>\n";
  write_file_atomically((dir / "report.html").string(), html.str());
  write_file_atomically((dir / "report.md").string(), md.str());
}

}  // namespace railcosim::outputs
