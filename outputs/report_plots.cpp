#include "outputs/report_plots.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <map>
#include <set>

#include "outputs/svg_plot.h"

namespace railcosim::outputs {
namespace {

// Okabe–Ito without black (the leader's) and with yellow last (hard to see on white).
const char* const kFollowerColors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442"};
constexpr std::size_t kColors = std::size(kFollowerColors);
const char* const kLeaderColor = "#000000";
const char* const kEnvelopeColor = "#888888";

std::string train_name(std::int64_t id) { return id == 0 ? std::string("leader") : "train " + std::to_string(id); }

std::size_t at(Plotted p) { return static_cast<std::size_t>(p); }

// Which paper figure shows this quantity in this kind of run (section 4: figs. 4–7 without
// attack, 9–12 under the communication-interruption attack, 13 the trigger intervals).
std::string figure_file(const std::string& what, bool attacked) {
  static const std::map<std::string, std::pair<const char*, const char*>> kFigures = {
      {"velocity-error", {"fig04", "fig09"}},
      {"position-error", {"fig05", "fig10"}},
      {"position", {"fig06", "fig12"}},
      {"velocity", {"fig07", "fig11"}},
  };
  if (what == "inter-event") return "fig13-trigger-interval";
  const auto it = kFigures.find(what);
  if (it == kFigures.end()) return what;
  return std::string(attacked ? it->second.second : it->second.first) + "-" + what;
}

// The min–max envelope over every follower of one column, point by point (the series of a run
// share their times; a point where they do not is left out).
svg::Band envelope(const ReportSeries& data, Plotted column, std::size_t followers) {
  svg::Band band{"all " + std::to_string(followers) + " (min–max)", kEnvelopeColor, {}, {}, {}, 0.25};
  const ThinnedSeries* first = nullptr;
  for (const auto& [train, s] : data.series()) {
    if (train != 0 && (first == nullptr || s.t.size() > first->t.size())) first = &s;
  }
  if (first == nullptr) return band;
  for (std::size_t i = 0; i < first->t.size(); ++i) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& [train, s] : data.series()) {
      if (train == 0 || i >= s.t.size() || s.t[i] != first->t[i]) continue;
      lo = std::fmin(lo, s.low[at(column)][i]);
      hi = std::fmax(hi, s.high[at(column)][i]);
    }
    if (!(lo <= hi)) continue;
    band.x.push_back(first->t[i]);
    band.low.push_back(lo);
    band.high.push_back(hi);
  }
  return band;
}

// Intervals where a 0/1 column was 1 somewhere in a point's bucket: [t_i, t_{i+1}).
std::vector<std::pair<double, double>> on_intervals(const ThinnedSeries& s, Plotted column, double end) {
  std::vector<std::pair<double, double>> out;
  const std::vector<double>& high = s.high[at(column)];
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (!(high[i] > 0.5)) continue;
    const double b = i + 1 < s.t.size() ? s.t[i + 1] : std::max(end, s.t[i]);
    if (!out.empty() && out.back().second == s.t[i]) out.back().second = b;
    else out.emplace_back(s.t[i], b);
  }
  return out;
}

std::string drawn_note(const NodeColors& colors, std::size_t followers) {
  if (!colors.subset) return "";
  std::string ids;
  for (std::uint32_t id : colors.drawn) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  return "Drawn: trains " + ids + " of " + std::to_string(followers) + "; grey: the envelope of all followers.";
}

}  // namespace

std::string NodeColors::color_of(std::uint32_t id) const {
  if (id == 0) return kLeaderColor;
  const auto it = std::find(drawn.begin(), drawn.end(), id);
  return it == drawn.end() ? kEnvelopeColor : colors[static_cast<std::size_t>(it - drawn.begin())];
}

NodeColors node_colors(const RunRecord& record) {
  NodeColors out;
  const std::size_t n = record.trains.size();
  std::set<std::uint32_t> pick;
  if (n <= kColors) {
    for (const TrainNumbers& t : record.trains) pick.insert(t.id);
  } else {
    out.subset = true;
    const auto worst = std::max_element(record.trains.begin(), record.trains.end(), [](const auto& a, const auto& b) {
      return a.peak_abs_position_error_m < b.peak_abs_position_error_m;  // NaN never wins
    });
    pick.insert(record.trains.front().id);
    pick.insert(record.trains.back().id);
    pick.insert(worst->id);
    // Evenly spaced ones until six are drawn (one colour stays free: yellow, the weakest).
    for (std::size_t k = 1; pick.size() < kColors - 1 && k < kColors - 1; ++k) {
      pick.insert(record.trains[k * (n - 1) / (kColors - 2)].id);
    }
  }
  for (std::uint32_t id : pick) {
    // All drawn: follower i keeps colour i − 1 (ids are 1..N); a subset takes them in id order.
    const std::size_t slot = out.subset ? out.drawn.size() : id + kColors - 1;
    out.colors.push_back(kFollowerColors[slot % kColors]);
    out.drawn.push_back(id);
  }
  return out;
}

// A time plot whose SVG text is still to be drawn (plots[index].svg).
struct PendingPlot {
  std::size_t index;
  svg::TimePlot plot;
  bool panels;
};

// About the numbers a plot's SVG text formats, its cost: two per point of a points plot; a line's
// x coordinates are formatted once for the traces that share them (svg_plot.cpp), so there one
// per time and one per point; a band's two per time, behind each panel of a panels plot.
std::size_t numbers_of(const svg::TimePlot& p, bool panels) {
  std::size_t n = 0, longest = 0;
  for (const svg::Trace& t : p.traces) {
    n += p.style == svg::Style::points ? 2 * t.x.size() : t.x.size();
    longest = std::max(longest, t.x.size());
  }
  if (p.style != svg::Style::points) n += longest;
  for (const svg::Band& b : p.bands) n += 2 * b.x.size() * (panels ? std::max<std::size_t>(1, p.traces.size()) : 1);
  return n;
}

// The time plots' SVG text is most of a report's work (34 M of the paper case's 41 M
// instructions: some 50 000 numbers formatted), so they are shared out between this thread and
// a second one, the costliest first, each to the one with less work so far (numbers_of). Each
// text depends on its own TimePlot only: the report is the same byte for byte.
void draw_pending(std::vector<ReportPlot>& plots, const std::vector<PendingPlot>& pending) {
  std::vector<std::size_t> order(pending.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::vector<std::size_t> cost(pending.size());
  for (std::size_t k = 0; k < cost.size(); ++k) cost[k] = numbers_of(pending[k].plot, pending[k].panels);
  std::stable_sort(order.begin(), order.end(), [&cost](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<std::size_t> mine, other;
  std::size_t my_work = 0, other_work = 0;
  for (std::size_t k : order) {
    const std::size_t n = cost[k];
    if (my_work <= other_work) {
      mine.push_back(k);
      my_work += n;
    } else {
      other.push_back(k);
      other_work += n;
    }
  }
  const auto draw = [&plots, &pending](const std::vector<std::size_t>& which) {
    for (std::size_t k : which) {
      const PendingPlot& p = pending[k];
      plots[p.index].svg = p.panels ? svg::panels_plot(p.plot) : svg::time_plot(p.plot);
    }
  };
  if (other.empty()) return draw(mine);
  std::future<void> second = std::async(std::launch::async, draw, std::cref(other));  // waited for also if draw(mine) throws
  draw(mine);
  second.get();
}

std::vector<ReportPlot> report_plots(const RunRecord& record, const ReportSeries& data, bool packets_recorded) {
  std::vector<ReportPlot> plots;
  std::vector<PendingPlot> pending;
  const NodeColors colors = node_colors(record);
  const std::size_t followers = record.trains.size();
  const double duration = record.duration_s;
  bool attacked = false;
  std::vector<svg::Shade> shades;
  for (const AttackNumbers& a : record.attacks) {
    attacked = attacked || (a.cause == "attack" && a.classification != "jamming");
    shades.push_back({a.start_s, a.end_s, a.cause == "failure", a.target + " " + a.classification});
  }
  const std::string note = drawn_note(colors, followers);
  const std::set<std::uint32_t> drawn(colors.drawn.begin(), colors.drawn.end());

  // A time plot of one column: the leader (if asked), the drawn followers, and the envelope of
  // all when only some are drawn. `panels`: one panel per train (an oscillating signal, the
  // acceleration demand, overlaid would be one solid band of zigzags).
  auto time_plot = [&](const std::string& id, const std::string& file, const std::string& title, const std::string& ylabel,
                       Plotted column, bool leader, bool panels) {
    svg::TimePlot p;
    p.id = id;
    p.title = title;
    p.xlabel = "time t [s]";
    p.ylabel = ylabel;
    p.x0 = 0;
    p.x1 = duration;
    p.shades = shades;
    p.note = note;
    if (colors.subset) p.bands.push_back(envelope(data, column, followers));
    for (const auto& [train, s] : data.series()) {
      if (train == 0 ? !leader : drawn.count(static_cast<std::uint32_t>(train)) == 0) continue;
      const std::string color = colors.color_of(static_cast<std::uint32_t>(train));
      p.traces.push_back({train_name(train), color, s.t, s.y[at(column)]});
    }
    // Metres along the line read better in km once they span more than 10 km.
    if (ylabel.find("[m]") != std::string::npos && id == "position") {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& t : p.traces) {
        for (double v : t.y) {
          if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
        }
      }
      if (hi - lo > 1e4) {
        p.y_scale = 1000;
        p.ylabel.replace(p.ylabel.find("[m]"), 3, "[km]");
      }
    }
    pending.push_back({plots.size(), std::move(p), panels});
    plots.push_back({id, figure_file(file, attacked), "Tracking", ""});
  };

  if (data.has_timeseries) {
    time_plot("position_error", "position-error", "Tracking position error of each train (cf. figs. 5, 10)",
              "position error S_i + i s − S_0 [m]", Plotted::position_error, false, false);
    time_plot("velocity_error", "velocity-error", "Tracking velocity error of each train (cf. figs. 4, 9)",
              "velocity error v_i − v_0 [m/s]", Plotted::velocity_error, false, false);
    time_plot("position", "position", "Position of each train (cf. figs. 6, 8, 12)", "position S_i [m]", Plotted::position,
              true, false);
    time_plot("velocity", "velocity", "Velocity of each train (cf. figs. 7, 11)", "velocity v_i [m/s]", Plotted::velocity,
              true, false);
    time_plot("accel_demand", "accel-demand", "Acceleration demand u_i of each follower (eq. 19)",
              "demand u_i [m/s²]", Plotted::accel_demand, false, true);
    // β of every follower, one row each: a line per train would overlap beyond a few trains.
    std::vector<svg::Strip> strips;
    for (const auto& [train, s] : data.series()) {
      if (train == 0) continue;
      strips.push_back({train_name(train), colors.color_of(static_cast<std::uint32_t>(train)),
                        on_intervals(s, Plotted::beta, duration)});
    }
    plots.push_back({"beta", "detector-beta", "Triggering and detection",
                     svg::strip_plot("beta", "Attack detector output β_i = 1 (communication interruption detected)",
                                     "time t [s]", "follower [-]", strips, shades, 0, duration)});
    time_plot("threshold", "trigger-threshold", "Adaptive trigger threshold ϱ_i(t) (eq. 13)", "threshold ϱ_i [-]",
              Plotted::threshold, false, false);
    plots.back().section = "Triggering and detection";
  }
  if (data.has_events) {
    svg::TimePlot p;
    p.id = "inter_event";
    p.title = "Trigger instants and inter-event intervals (cf. fig. 13)";
    p.xlabel = "trigger time t_k [s]";
    p.ylabel = "interval t_k − t_(k−1) [s]";
    p.x1 = duration;
    p.shades = shades;
    p.style = svg::Style::points;
    p.note = note;
    for (const auto& [train, pts] : data.inter_event()) {
      if (drawn.count(static_cast<std::uint32_t>(train)) == 0) continue;
      p.traces.push_back({train_name(train), colors.color_of(static_cast<std::uint32_t>(train)), pts.x, pts.y});
    }
    pending.push_back({plots.size(), std::move(p), false});
    plots.push_back({"inter_event", figure_file("inter-event", attacked), "Triggering and detection", ""});
  }
  draw_pending(plots, pending);

  // Drop charts: by sending node (leader first), by cause, by link, by attack interval.
  const std::string none = packets_recorded ? "no copy was dropped"
                                            : "not recorded: this folder has neither the packet accounting nor packets.csv";
  std::vector<std::pair<std::string, double>> by_train, by_cause, by_link, by_attack;
  by_train.emplace_back("leader", static_cast<double>(record.leader.packets_dropped.total()));
  std::map<std::string, double> causes{{"attack", 0}, {"failure", 0}, {"loss", 0}, {"queue", 0}};
  for (const TrainNumbers& t : record.trains) {
    by_train.emplace_back(train_name(t.id), static_cast<double>(t.packets_dropped.total()));
    causes["attack"] += static_cast<double>(t.packets_dropped.attack);
    causes["failure"] += static_cast<double>(t.packets_dropped.failure);
    causes["loss"] += static_cast<double>(t.packets_dropped.loss);
    causes["queue"] += static_cast<double>(t.packets_dropped.queue);
  }
  if (record.packets) {
    const DropCounts& d = record.packets->by_cause;
    causes = {{"attack", static_cast<double>(d.attack)}, {"failure", static_cast<double>(d.failure)},
              {"loss", static_cast<double>(d.loss)}, {"queue", static_cast<double>(d.queue)}};
  }
  for (const auto& [cause, n] : causes) by_cause.emplace_back(cause, n);
  for (const LinkDrops& l : record.link_drops) by_link.emplace_back(l.link, static_cast<double>(l.dropped.total()));
  for (std::size_t i = 0; i < record.attacks.size(); ++i) {
    by_attack.emplace_back("#" + std::to_string(i) + " " + record.attacks[i].target,
                           static_cast<double>(record.attacks[i].packets_dropped));
  }
  const std::string section = "Packet drops";
  const std::string copies = "dropped copies [copies]";
  std::vector<std::string> node_colors_list{kLeaderColor};
  for (const TrainNumbers& t : record.trains) node_colors_list.push_back(colors.color_of(t.id));
  plots.push_back({"drops_by_train", "drops-by-train", section,
                   svg::bar_chart("drops_by_train", "Dropped copies by sending node", copies, "sending node [-]", by_train,
                                  none, node_colors_list)});
  plots.push_back({"drops_by_cause", "drops-by-cause", section,
                   svg::bar_chart("drops_by_cause", "Dropped copies by cause", copies, "cause [-]", by_cause, none)});
  plots.push_back({"drops_by_link", "drops-by-link", section,
                   svg::bar_chart("drops_by_link", "Dropped copies by link", copies, "link [-]", by_link, none)});
  plots.push_back({"drops_by_attack", "drops-by-attack", section,
                   svg::bar_chart("drops_by_attack", "Dropped copies by attack interval", copies, "interval [#]", by_attack,
                                  record.attacks.empty() ? "the run had no attack or failure interval" : none)});
  return plots;
}

}  // namespace railcosim::outputs
