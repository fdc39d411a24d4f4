#pragma once
// Inline SVG charts of the campaign report: a line plot of means with shaded confidence bands and
// stacked horizontal share bars. Same look as the run report's plots (outputs/report.cpp), whose
// helpers are private to it; every chart is an <svg class="plot"> inside a <figure>, with a
// <title> per element worth hovering. Colours: the Okabe–Ito palette (colour-blind safe).
#include <string>
#include <vector>

namespace railcosim::campaigns::svg {

// Okabe & Ito (2008): blue, orange, bluish green, reddish purple, sky blue, vermillion, yellow, black.
inline constexpr const char* kOkabeIto[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                            "#56B4E9", "#D55E00", "#F0E442", "#000000"};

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

}  // namespace railcosim::campaigns::svg
