#pragma once
// The SVG charts of both reports (run and campaign) and of the figure files: time plots with
// shaded attack intervals and envelope bands, on/off strips, bar charts, line plots of means with
// confidence bands and stacked share bars. Every chart is one <svg class="plot"> (bar charts:
// class="bars") with axis labels <text class="xlabel">/<text class="ylabel"> that carry their unit
// in brackets, and a <title> per element worth hovering. Colours: the Okabe–Ito palette
// (colour-blind safe). line_plot and stacked_bars return the chart inside a <figure>; the others
// return the bare <svg>, to be wrapped by figure() in a page or standalone() as a file.
#include <string>
#include <vector>

namespace railcosim::outputs::svg {

// Okabe & Ito (2008): blue, orange, bluish green, reddish purple, sky blue, vermillion, yellow, black.
inline constexpr const char* kOkabeIto[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                            "#56B4E9", "#D55E00", "#F0E442", "#000000"};

// The chart inside a <figure> (for an HTML page) / as a standalone SVG file (XML declaration).
std::string figure(const std::string& svg);
std::string standalone(const std::string& svg);

// An interval of the run drawn as a grey band behind a time plot: an attack (darker) or a link
// failure (lighter).
struct Shade {
  double start, end;
  bool failure;
  std::string label;  // hover text
};

// One series of a time plot, in its node's colour.
struct Trace {
  std::string name, color;
  std::vector<double> x, y;
};

// A filled area between low and high (an envelope), drawn under the traces.
struct Band {
  std::string name, color;
  std::vector<double> x, low, high;
  double opacity = 0.25;
};

enum class Style { line, step, points };

struct TimePlot {
  std::string id, title, xlabel, ylabel;  // labels with their unit in brackets: "time t [s]"
  double x0 = 0, x1 = 1;                  // the x range (the run's duration)
  std::vector<Shade> shades;
  std::vector<Band> bands;
  std::vector<Trace> traces;
  Style style = Style::line;
  double y_scale = 1;  // tick labels show y / y_scale (1000 with an ylabel in km for metres)
  std::string note;    // one line under the title (e.g. which trains are drawn)
};

// Legend on the right in the order of bands, then traces.
std::string time_plot(const TimePlot& plot);

// Small multiples: one panel per trace, stacked, on a common y range and one time axis at the
// bottom; the bands (e.g. the envelope of all trains) are drawn behind every panel. For a
// signal that oscillates, where overlaid lines would merge into one band.
std::string panels_plot(const TimePlot& plot);

// One row per node of an on/off signal (the detector output β): a bar where it is on.
struct Strip {
  std::string name, color;
  std::vector<std::pair<double, double>> on;  // [start, end) intervals
};

std::string strip_plot(const std::string& id, const std::string& title, const std::string& xlabel,
                       const std::string& ylabel, const std::vector<Strip>& strips, const std::vector<Shade>& shades,
                       double x0, double x1);

// Horizontal bars of labelled counts; `empty` is shown when there are no values or all are 0.
// Labels with units: xlabel for the counts ("dropped copies [copies]"), ylabel for the bars.
// `colors` (optional, one per value): e.g. each sending node's colour; else one blue.
std::string bar_chart(const std::string& id, const std::string& title, const std::string& xlabel,
                      const std::string& ylabel, const std::vector<std::pair<std::string, double>>& values,
                      const std::string& empty, const std::vector<std::string>& colors = {});

// `v` with `precision` significant digits (whole when larger, never an exponent above 1); "-" when not finite.
std::string number(double v, int precision = 4);

// Round tick values (steps 1, 2, 5 x 10^k) covering [lo, hi], about `target` of them.
std::vector<double> ticks(double lo, double hi, int target = 6);
// A tick label in SI form: 1.5 k, 30 k, 2 M, 0.05 — never 3e+04. `step` is the ticks' spacing
// and fixes the decimals.
std::string tick_label(double v, double step);

// One line: the mean at each x, with its 95 % interval (NaN low/high: none at that x, e.g. n = 1).
struct Line {
  std::string name, color;
  std::vector<double> x, mean, low, high;
  std::vector<std::string> tips;  // per point: hover text (optional)
};

std::string line_plot(const std::string& id, const std::string& title, const std::string& xlabel,
                      const std::string& ylabel, const std::vector<Line>& lines);

struct Category {
  std::string name, color;
};

// One bar: shares per category (same order as the categories, summing to at most 1).
struct StackedRow {
  std::string label;
  std::vector<double> shares;
  std::string tip;    // hover text of the whole bar (segments add their own share)
  std::string empty;  // text shown instead when every share is 0 (e.g. "no drops")
};

std::string stacked_bars(const std::string& id, const std::string& title, const std::vector<Category>& categories,
                         const std::vector<StackedRow>& rows);

// A row of coloured squares naming the categories, `width` wide, starting at (x, y).
std::string legend(const std::vector<Category>& categories, double x, double y, double width);

// A label cut to `max_chars` characters (UTF-8 aware) with an ellipsis.
std::string shorten(const std::string& text, std::size_t max_chars);

}  // namespace railcosim::outputs::svg
