// The text of the report's charts: svg::number is printf's %.*g (as an ostream with that
// precision prints it) below 10^precision and whole above, and a trace's points do not depend on
// which traces come before it (time_plot and panels_plot reuse the x text of equal times).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "outputs/svg_plot.h"

namespace railcosim::outputs::svg {
namespace {

std::string stream_text(double v, int precision, bool fixed) {
  std::ostringstream o;
  if (fixed) o.setf(std::ios::fixed);
  o.precision(precision);
  o << v;
  return o.str();
}

// number()'s definition, by a stream.
std::string reference(double v, int precision) {
  if (!std::isfinite(v)) return "-";
  if (std::abs(v) >= std::pow(10.0, precision)) return stream_text(v, 0, true);
  return stream_text(v, precision, false);
}

TEST(SvgNumber, IsTheStreamsTextBelowTenToThePrecisionAndWholeAbove) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mantissa(-10, 10);
  std::uniform_int_distribution<int> exponent(-8, 25);
  for (int precision = 1; precision <= 17; ++precision) {
    const double limit = std::pow(10.0, precision);
    for (double v : {limit, -limit, std::nextafter(limit, 0.0), -std::nextafter(limit, 0.0), 0.0, -0.0, 0.5, 1e-300,
                     std::numeric_limits<double>::max(), std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
      EXPECT_EQ(number(v, precision), reference(v, precision)) << v << " at " << precision;
    }
    for (int i = 0; i < 2000; ++i) {
      const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
      ASSERT_EQ(number(v, precision), reference(v, precision)) << v << " at " << precision;
    }
  }
}

// The points attribute of each <polyline>, by its <title> (the trace's name).
std::map<std::string, std::string> polylines(const std::string& svg) {
  std::map<std::string, std::string> out;
  const std::regex re("<polyline[^>]* points=\"([^\"]*)\"><title>([^<]*)</title>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it) {
    out[(*it)[2]] = (*it)[1];
  }
  return out;
}

// Three traces: b has times of its own (as many as a's), c the same times as a in a vector of
// its own; one time is NaN in a.
TimePlot plot_of(const std::vector<std::string>& order) {
  const std::map<std::string, Trace> traces{
      {"a", {"a", "#000", {0, 1.5, 3, 4.25, std::nan("")}, {1, 2, 3, 2, 1}}},
      {"b", {"b", "#111", {0.5, 1, 2.75, 4, 6}, {3, 1, 2, 5, 4}}},
      {"c", {"c", "#222", {0, 1.5, 3, 4.25, std::nan("")}, {0, 4, 1, 3, 2}}},
  };
  TimePlot p;
  p.id = "x";
  p.x0 = 0;
  p.x1 = 6;
  for (const std::string& name : order) p.traces.push_back(traces.at(name));
  return p;
}

// The x of each point ("x,y x,y ...").
std::map<std::string, std::vector<std::string>> xs_of(const std::map<std::string, std::string>& lines) {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& [name, points] : lines) {
    std::istringstream in(points);
    for (std::string point; in >> point;) out[name].push_back(point.substr(0, point.find(',')));
  }
  return out;
}

TEST(SvgPlot, ATracesPointsDoNotDependOnTheTracesDrawnBeforeIt) {
  const auto abc = polylines(time_plot(plot_of({"a", "b", "c"})));
  ASSERT_EQ(abc.size(), 3u);
  EXPECT_EQ(abc, polylines(time_plot(plot_of({"b", "c", "a"}))));
  EXPECT_EQ(abc, polylines(time_plot(plot_of({"c", "a", "b"}))));
  EXPECT_NE(xs_of(abc).at("a"), xs_of(abc).at("b"));
  EXPECT_EQ(xs_of(abc).at("a"), xs_of(abc).at("c"));
}

TEST(SvgPlot, APanelsTimesDoNotDependOnThePanelsAboveIt) {
  // Each panel has its own y position: only the x of its points must not change.
  const auto abc = xs_of(polylines(panels_plot(plot_of({"a", "b", "c"}))));
  ASSERT_EQ(abc.size(), 3u);
  EXPECT_EQ(abc, xs_of(polylines(panels_plot(plot_of({"b", "c", "a"})))));
  EXPECT_EQ(abc, xs_of(polylines(panels_plot(plot_of({"c", "a", "b"})))));
  EXPECT_NE(abc.at("a"), abc.at("b"));
}

}  // namespace
}  // namespace railcosim::outputs::svg
