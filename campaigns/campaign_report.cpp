#include "campaigns/campaign_report.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "outputs/svg_plot.h"
#include "outputs/report_table.h"
#include "scenarios/parameter_docs.h"

namespace railcosim::campaigns {
namespace {

using outputs::html_escape;
using outputs::ReportTable;
namespace svg = outputs::svg;
using svg::number;

constexpr std::size_t kMaxListed = 100;      // failed runs in the table (as summary.json)
constexpr std::size_t kMaxBars = 200;        // points in a per-point bar chart
constexpr std::size_t kMaxLines = 8;         // lines per metric plot: one colour each
constexpr std::size_t kMaxLinkRows = 500;    // rows of the per-link table

// Fixed colour per outcome class (Okabe–Ito); runs without a class (failed) in neutral grey.
const svg::Category kClassCategories[] = {{"non_effective", "#009E73"}, {"negligible", "#56B4E9"},
                                          {"benign", "#E69F00"},        {"severe", "#D55E00"},
                                          {"no class", "#BBBBBB"}};
const svg::Category kCauseCategories[] = {
    {"attack", "#CC79A7"}, {"loss", "#0072B2"}, {"queue", "#F0E442"}, {"failure", "#000000"}};

// The key metrics plotted against the swept value: name, title, axis label with unit.
struct KeyMetric {
  const char *name, *title, *axis;
};
const KeyMetric kKeyMetrics[] = {
    {"max_peak_abs_position_error_m", "Peak |position error| (max over followers)", "peak |position error| [m]"},
    {"min_spacing_m", "Minimum spacing (min over followers)", "min spacing [m]"},
    {"mean_suppressed_ratio", "Share of samples not sent (mean over followers)", "suppressed ratio [-]"},
    {"packets_dropped_attack", "Copies dropped by the attack (sum over followers)", "dropped copies [per run]"},
    {"position_deviation_m", "Position deviation from the golden run (max over followers)", "|attacked - golden| [m]"},
};

std::optional<double> as_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// The unit of a swept key from the scenario's parameter declarations ("attacks[0].end" -> s).
std::string key_unit(const std::string& path, const std::vector<scenarios::ParameterRow>& rows) {
  const std::string bare = std::regex_replace(path, std::regex(R"(\[[0-9]+\])"), "");
  for (const scenarios::ParameterRow& r : rows) {
    if (r.section + "." + r.key == bare) return r.unit;
  }
  // List entries (attacks, failures, gusts) are not declared parameters; their times are in s.
  const std::string last = bare.substr(bare.rfind('.') == std::string::npos ? 0 : bare.rfind('.') + 1);
  if (last == "start" || last == "end") return "s";
  return "";
}

std::string with_unit(const std::string& path, const std::string& unit) {
  return unit.empty() ? path : path + " [" + unit + "]";
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

std::string point_label(const PointStats& p) { return "#" + std::to_string(p.point) + ": " + join(p.values, ", "); }

std::string percent(double share) { return number(100 * share, 3) + " %"; }

// Shares of a point's (or cell's) runs per class, then the unclassified rest.
std::vector<double> class_shares(const std::map<std::string, std::uint64_t>& outcomes, std::uint64_t runs) {
  std::vector<double> shares;
  std::uint64_t classified = 0;
  for (OutcomeClass c : kOutcomeClasses) {
    const auto it = outcomes.find(to_string(c));
    const std::uint64_t n = it == outcomes.end() ? 0 : it->second;
    classified += n;
    shares.push_back(runs ? static_cast<double>(n) / static_cast<double>(runs) : 0.0);
  }
  shares.push_back(runs ? static_cast<double>(runs - std::min(runs, classified)) / static_cast<double>(runs) : 0.0);
  return shares;
}

std::string class_tip(const std::string& what, const std::vector<double>& shares, std::uint64_t runs) {
  std::string tip = what + ": " + std::to_string(runs) + " runs";
  for (std::size_t k = 0; k < shares.size(); ++k) tip += "; " + kClassCategories[k].name + " " + percent(shares[k]);
  return tip;
}

std::string section_campaign(const CampaignData& data, const CampaignStats& stats) {
  std::ostringstream o;
  o << "<h1>railcosim campaign report: " << html_escape(data.name) << "</h1>\n";
  if (!data.description.empty()) o << "<p id=\"description\">" << html_escape(data.description) << "</p>\n";
  std::uint64_t completed = 0, diverged = 0, failed = 0;
  std::map<std::string, std::uint64_t> outcomes;
  for (const RunRow& r : data.runs) {
    if (r.outcome) ++outcomes[to_string(*r.outcome)];
    if (r.status == RunStatus::completed) ++completed;
    if (r.status == RunStatus::diverged) ++diverged;
    if (r.status == RunStatus::failed) ++failed;
  }
  ReportTable facts{{"", ""}, {}};
  facts.rows = {{"campaign file", data.campaign_file},
                {"sha256", data.sha256},
                {"planned runs", std::to_string(data.planned_runs)},
                {"recorded runs", std::to_string(data.runs.size())},
                {"completed", std::to_string(completed)},
                {"diverged", std::to_string(diverged)},
                {"failed", std::to_string(failed)},
                {"points", std::to_string(stats.points.size())}};
  o << "<h2>The campaign</h2>\n" << facts.html("facts");
  if (data.runs.size() < data.planned_runs) {
    o << "<p class=\"note\">" << data.planned_runs - data.runs.size()
      << " planned runs are not recorded yet (an interrupted campaign: rerun it to resume).</p>\n";
  }

  // Swept keys: the point coordinates with their values, the sampled ones with their spread.
  ReportTable keys{{"key", "role", "values"}, {}};
  const std::set<std::string> point_columns(stats.point_columns.begin(), stats.point_columns.end());
  for (std::size_t c = 0; c < data.columns.size(); ++c) {
    std::vector<std::string> distinct;
    std::set<std::string> seen;
    double lo = INFINITY, hi = -INFINITY;
    bool numeric = true;
    for (const RunRow& r : data.runs) {
      if (c >= r.values.size()) continue;
      const std::string& value = r.values[c].text;
      if (seen.insert(value).second) distinct.push_back(value);
      const std::optional<double> v = as_number(value);
      numeric = numeric && v.has_value();
      if (v) lo = std::min(lo, *v), hi = std::max(hi, *v);
    }
    const bool point = point_columns.count(data.columns[c]) > 0;
    std::string text;
    if (point || !numeric || distinct.empty()) {
      const std::size_t shown = std::min<std::size_t>(distinct.size(), 20);
      text = join(std::vector<std::string>(distinct.begin(), distinct.begin() + static_cast<std::ptrdiff_t>(shown)), ", ");
      if (shown < distinct.size()) text += ", … (" + std::to_string(distinct.size()) + " values)";
    } else {
      text = std::to_string(distinct.size()) + " distinct values in [" + number(lo) + ", " + number(hi) + "]";
    }
    keys.rows.push_back({data.columns[c], point ? "point" : "sampled (Monte Carlo)", text});
  }
  o << "<h3>Swept keys</h3>\n";
  if (keys.rows.empty()) {
    o << "<p class=\"note\">No swept keys: every run is the base scenario (replicates only).</p>\n";
  } else {
    o << "<div class=\"scroll\">" << keys.html("swept-keys") << "</div>\n";
  }

  ReportTable classes{{"outcome class", "runs", "share of recorded runs"}, {}};
  const double recorded = static_cast<double>(std::max<std::size_t>(1, data.runs.size()));
  for (OutcomeClass c : kOutcomeClasses) {
    const std::uint64_t n = outcomes[to_string(c)];
    classes.rows.push_back({to_string(c), std::to_string(n), percent(static_cast<double>(n) / recorded)});
  }
  o << "<h3>Outcome classes</h3>\n" << classes.html("outcome-totals");

  o << "<h3>Failed runs</h3>\n";
  std::vector<const RunRow*> failures;
  for (const RunRow& r : data.runs) {
    if (r.status == RunStatus::failed) failures.push_back(&r);
  }
  std::sort(failures.begin(), failures.end(), [](const RunRow* a, const RunRow* b) { return a->run_id < b->run_id; });
  if (failures.empty()) {
    o << "<p class=\"note\">No run failed.</p>\n";
  } else {
    ReportTable table{{"run", "point", "sample", "seed", "error"}, {}};
    for (std::size_t i = 0; i < failures.size() && i < kMaxListed; ++i) {
      const RunRow& r = *failures[i];
      table.rows.push_back({std::to_string(r.run_id), std::to_string(r.point), std::to_string(r.sample),
                            std::to_string(r.seed), r.error});
    }
    o << "<div class=\"scroll\">" << table.html("failures") << "</div>\n";
    if (failures.size() > kMaxListed) {
      o << "<p class=\"note\">The first " << kMaxListed << " of " << failures.size()
        << " failed runs; the database has every message.</p>\n";
    }
  }
  return o.str();
}

std::string section_metrics(const CampaignStats& stats, const std::vector<scenarios::ParameterRow>& parameters) {
  std::ostringstream o;
  o << "<h2>Metric vs swept value</h2>\n";
  // The first point column whose every value is a number is the x axis.
  std::optional<std::size_t> xc;
  for (std::size_t c = 0; c < stats.point_columns.size() && !xc; ++c) {
    bool numeric = !stats.points.empty();
    for (const PointStats& p : stats.points) numeric = numeric && c < p.values.size() && as_number(p.values[c]);
    if (numeric) xc = c;
  }
  if (!xc) {
    o << "<p class=\"note\" id=\"no-metric-plots\">No swept point key has numeric values: nothing to plot a metric "
         "against (the per-point numbers are in summary.json).</p>\n";
    return o.str();
  }
  // One line per combination of the other point columns, in the order the points first show it.
  std::vector<std::string> names;
  std::map<std::string, std::vector<const PointStats*>> groups;
  for (const PointStats& p : stats.points) {
    std::vector<std::string> others;
    for (std::size_t c = 0; c < stats.point_columns.size(); ++c) {
      if (c != *xc) others.push_back(stats.point_columns[c] + "=" + p.values[c]);
    }
    const std::string name = others.empty() ? "all points" : join(others, ", ");
    if (!groups.count(name)) names.push_back(name);
    groups[name].push_back(&p);
  }
  const std::string& xkey = stats.point_columns[*xc];
  o << "<p class=\"note\">Mean over each point's runs (failed runs excluded) against <code>" << html_escape(xkey)
    << "</code>; the shaded band is the 95 % confidence interval of the mean (Student's t; none where a point has a "
       "single run). Hover a marker for n and the interval.</p>\n";
  if (names.size() > kMaxLines) {
    o << "<p class=\"note\">" << names.size() << " combinations of the other point keys: the first " << kMaxLines
      << " are plotted.</p>\n";
    names.resize(kMaxLines);
  }
  const std::string xlabel = with_unit(xkey, key_unit(xkey, parameters));
  for (const KeyMetric& m : kKeyMetrics) {
    std::vector<svg::Line> lines;
    for (std::size_t k = 0; k < names.size(); ++k) {
      std::vector<const PointStats*> points = groups[names[k]];
      std::stable_sort(points.begin(), points.end(), [&](const PointStats* a, const PointStats* b) {
        return *as_number(a->values[*xc]) < *as_number(b->values[*xc]);
      });
      svg::Line line{names[k], svg::kOkabeIto[k % 8], {}, {}, {}, {}, {}};
      for (const PointStats* p : points) {
        const auto it = p->metrics.find(m.name);
        if (it == p->metrics.end()) continue;
        const MetricStats& s = it->second;
        line.x.push_back(*as_number(p->values[*xc]));
        line.mean.push_back(s.mean);
        line.low.push_back(s.ci95_low.value_or(NAN));
        line.high.push_back(s.ci95_high.value_or(NAN));
        std::string tip = xkey + " = " + p->values[*xc] + ": mean " + number(s.mean) + " (n = " + std::to_string(s.n) + ")";
        if (s.ci95_low) tip += ", 95 % CI [" + number(*s.ci95_low) + ", " + number(*s.ci95_high) + "]";
        line.tips.push_back(tip);
      }
      lines.push_back(std::move(line));
    }
    o << svg::line_plot(std::string("metric-") + m.name, m.title, xlabel, m.axis, lines);
  }
  return o.str();
}

// Cells over the first two point columns; each pools the points that share both values.
std::string class_map(const CampaignStats& stats, const std::vector<scenarios::ParameterRow>& parameters) {
  std::vector<std::string> xs, ys;
  struct Cell {
    std::map<std::string, std::uint64_t> outcomes;
    std::uint64_t runs = 0;
  };
  std::map<std::pair<std::string, std::string>, Cell> cells;
  for (const PointStats& p : stats.points) {
    const std::string &a = p.values[0], &b = p.values[1];
    if (std::find(xs.begin(), xs.end(), a) == xs.end()) xs.push_back(a);
    if (std::find(ys.begin(), ys.end(), b) == ys.end()) ys.push_back(b);
    Cell& cell = cells[{a, b}];
    cell.runs += p.runs;
    for (const auto& [k, n] : p.outcomes) cell.outcomes[k] += n;
  }
  const double W = 860, L = 170, R = 20, T = 48, B = 52;
  const double cw = std::min(110.0, (W - L - R) / static_cast<double>(xs.size()));
  const double ch = std::clamp(560.0 / static_cast<double>(ys.size()), 14.0, 40.0);
  const double H = T + ch * static_cast<double>(ys.size()) + B;
  const std::string& xkey = stats.point_columns[0];
  const std::string& ykey = stats.point_columns[1];
  const std::string title = "Outcome classes over " + xkey + " and " + ykey;
  std::ostringstream o;
  o << "<figure><svg class=\"plot\" id=\"class-map\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\""
    << H << "\" viewBox=\"0 0 " << W << ' ' << H << "\" role=\"img\" aria-label=\"" << html_escape(title) << "\">\n<title>"
    << html_escape(title) << "</title>\n<text x=\"4\" y=\"18\" font-size=\"13\" font-weight=\"bold\">" << html_escape(title)
    << "</text>\n";
  const std::vector<svg::Category> categories(std::begin(kClassCategories), std::end(kClassCategories));
  o << svg::legend(categories, L, 26, W - L - R);
  for (std::size_t j = 0; j < ys.size(); ++j) {
    const double y = T + ch * static_cast<double>(j);
    o << "<text x=\"" << L - 6 << "\" y=\"" << number(y + ch / 2 + 4, 6) << "\" text-anchor=\"end\" font-size=\"11\">"
      << html_escape(svg::shorten(ys[j], 22)) << "</text>\n";
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const auto it = cells.find({xs[i], ys[j]});
      const double x = L + cw * static_cast<double>(i);
      if (it == cells.end()) continue;  // a zip: not every pair is a point
      const Cell& cell = it->second;
      const std::vector<double> shares = class_shares(cell.outcomes, cell.runs);
      o << "<g class=\"cell\"><title>"
        << html_escape(class_tip(xkey + " = " + xs[i] + ", " + ykey + " = " + ys[j], shares, cell.runs)) << "</title>";
      // The cell is a small stacked bar: each class's share of its width.
      double at = 0;
      for (std::size_t k = 0; k < shares.size(); ++k) {
        if (shares[k] <= 0) continue;
        o << "<rect x=\"" << number(x + 1 + at * (cw - 2), 6) << "\" y=\"" << number(y + 1, 6) << "\" width=\""
          << number(shares[k] * (cw - 2), 6) << "\" height=\"" << number(ch - 2, 6) << "\" fill=\""
          << kClassCategories[k].color << "\"/>";
        at += shares[k];
      }
      // The majority class and its share; the name too when the cell has room for two lines.
      const auto top = std::max_element(shares.begin(), shares.end());
      if (cw >= 40 && ch >= 16 && cell.runs > 0) {
        const std::string share = std::to_string(std::lround(100 * *top)) + " %";
        const std::string name = svg::shorten(kClassCategories[top - shares.begin()].name,
                                              static_cast<std::size_t>(std::max(3.0, cw / 6.5)));
        const bool two = ch >= 30;
        o << "<text x=\"" << number(x + cw / 2, 6) << "\" y=\"" << number(y + ch / 2 + (two ? -2 : 4), 6)
          << "\" text-anchor=\"middle\" font-size=\"10\" paint-order=\"stroke\" stroke=\"#fff\" stroke-width=\"3\">"
          << html_escape(two ? name : share);
        if (two) o << "<tspan x=\"" << number(x + cw / 2, 6) << "\" dy=\"11\">" << share << "</tspan>";
        o << "</text>";
      }
      o << "</g>\n";
    }
  }
  const double base = T + ch * static_cast<double>(ys.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    o << "<text x=\"" << number(L + cw * (static_cast<double>(i) + 0.5), 6) << "\" y=\"" << base + 14
      << "\" text-anchor=\"middle\" font-size=\"11\">"
      << html_escape(svg::shorten(xs[i], static_cast<std::size_t>(std::max(2.0, cw / 7)))) << "</text>\n";
  }
  o << "<text class=\"xlabel\" x=\"" << number(L + cw * static_cast<double>(xs.size()) / 2, 6) << "\" y=\"" << base + 36
    << "\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(with_unit(xkey, key_unit(xkey, parameters)))
    << "</text>\n<text class=\"ylabel\" x=\"4\" y=\"" << T - 4 << "\" font-size=\"12\">"
    << html_escape(svg::shorten("rows: " + with_unit(ykey, key_unit(ykey, parameters)), 28)) << "</text>\n";
  o << "</svg></figure>\n";
  return o.str();
}

std::string section_outcomes(const CampaignStats& stats, const std::vector<scenarios::ParameterRow>& parameters) {
  std::ostringstream o;
  o << "<h2>Outcome classes</h2>\n<p class=\"note\">Share of each point's runs per outcome class; "
       "<em>no class</em>: failed runs (or runs whose golden run failed).</p>\n";
  if (stats.point_columns.size() >= 2 && !stats.points.empty()) {
    o << "<h3>Class map</h3>\n<p class=\"note\">Each cell is a bar of the class shares of its runs, labelled with the "
         "majority class; hover for every share.";
    if (stats.point_columns.size() > 2) {
      o << " Cells pool the points that differ only in the other point keys ("
        << html_escape(join(std::vector<std::string>(stats.point_columns.begin() + 2, stats.point_columns.end()), ", "))
        << ").";
    }
    o << "</p>\n" << class_map(stats, parameters);
  } else {
    o << "<p class=\"note\" id=\"no-class-map\">No class map: it needs two swept point keys, this campaign has "
      << stats.point_columns.size() << ".</p>\n";
  }
  std::vector<svg::StackedRow> rows;
  for (std::size_t i = 0; i < stats.points.size() && i < kMaxBars; ++i) {
    const PointStats& p = stats.points[i];
    const std::vector<double> shares = class_shares(p.outcomes, p.runs);
    rows.push_back({point_label(p), shares, class_tip(point_label(p), shares, p.runs), "no runs"});
  }
  o << "<h3>Per point</h3>\n<p class=\"note\">Points are labelled <code>#point: "
    << html_escape(join(stats.point_columns, ", ")) << "</code>.</p>\n"
    << svg::stacked_bars("class-shares", "Outcome-class shares per point",
                         std::vector<svg::Category>(std::begin(kClassCategories), std::end(kClassCategories)), rows);
  if (stats.points.size() > kMaxBars) {
    o << "<p class=\"note\">The first " << kMaxBars << " of " << stats.points.size()
      << " points; summary.json has every one.</p>\n";
  }
  return o.str();
}

std::string section_drops(const CampaignStats& stats) {
  std::ostringstream o;
  o << "<h2>Packet drops</h2>\n<p class=\"note\">Dropped copies per run (a copy is one message for one listener), "
       "over the runs that completed or diverged, from the packet accounting's link view.</p>\n";
  std::vector<svg::StackedRow> rows;
  for (std::size_t i = 0; i < stats.points.size() && i < kMaxBars; ++i) {
    const PointStats& p = stats.points[i];
    double total = 0;
    std::vector<double> means;
    for (const svg::Category& cause : kCauseCategories) {
      const auto it = p.drops_by_cause.find(cause.name);
      means.push_back(it == p.drops_by_cause.end() || !std::isfinite(it->second.mean) ? 0.0 : it->second.mean);
      total += means.back();
    }
    std::string tip = point_label(p) + ": mean dropped copies per run " + number(total);
    std::vector<double> shares;
    for (std::size_t k = 0; k < means.size(); ++k) {
      shares.push_back(total > 0 ? means[k] / total : 0.0);
      tip += "; " + kCauseCategories[k].name + " " + number(means[k]);
    }
    rows.push_back({point_label(p), shares, tip, p.drops_by_cause.empty() ? "no run completed" : "no drops"});
  }
  o << svg::stacked_bars("drop-causes", "Share of dropped copies by cause, per point",
                         std::vector<svg::Category>(std::begin(kCauseCategories), std::end(kCauseCategories)), rows);

  ReportTable links{{"point", "link", "mean per run", "sd", "q95", "runs"}, {}};
  std::size_t total_rows = 0;
  for (const PointStats& p : stats.points) {
    for (const auto& [link, s] : p.drops_by_link) {
      if (++total_rows > kMaxLinkRows) continue;
      links.rows.push_back({point_label(p), link, number(s.mean), number(s.sd), number(s.q95), std::to_string(s.n)});
    }
  }
  o << "<h3>Mean drops per link</h3>\n";
  if (links.rows.empty()) {
    o << "<p class=\"note\">No copy was dropped on any link.</p>\n";
  } else {
    o << "<p class=\"note\">Links with a drop in some run of the point; a run without drops there counts as 0.</p>\n"
      << "<div class=\"scroll\">" << links.html("drops-by-link") << "</div>\n";
    if (total_rows > kMaxLinkRows) {
      o << "<p class=\"note\">The first " << kMaxLinkRows << " of " << total_rows << " rows; summary.json has all.</p>\n";
    }
  }
  return o.str();
}

}  // namespace

std::string campaign_report_html(const CampaignData& data, const CampaignStats& stats) {
  const std::vector<scenarios::ParameterRow> parameters = scenarios::parameter_rows();
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>railcosim campaign report: "
    << html_escape(data.name) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:900px;margin:1em auto;padding:0 8px;color:#222}"
       "table{border-collapse:collapse;margin:0.5em 0;font-size:0.8em}td,th{border:1px solid #bbb;padding:2px 6px;"
       "text-align:left;overflow-wrap:anywhere}th{background:#eee}figure{margin:0.5em 0}svg{max-width:100%;height:auto}"
       "h2{border-bottom:1px solid #ccc}.note{color:#555;font-size:0.9em}.scroll{overflow-x:auto;max-width:100%}"
       "code{overflow-wrap:anywhere}</style></head><body>\n"
    << section_campaign(data, stats) << section_metrics(stats, parameters) << section_outcomes(stats, parameters)
    << section_drops(stats) << "</body></html>\n";
  return o.str();
}

}  // namespace railcosim::campaigns
