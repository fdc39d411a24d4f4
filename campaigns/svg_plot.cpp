#include "campaigns/svg_plot.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <cmath>
#include <sstream>

#include "outputs/report_table.h"

namespace railcosim::campaigns::svg {
namespace {

using outputs::html_escape;

// Coordinates: 6 significant digits keep the text short and the drawing exact to a pixel.
std::string c(double v) { return number(v, 6); }

std::string svg_open(const std::string& id, const std::string& title, double w, double h) {
  std::ostringstream o;
  o << "<figure><svg class=\"plot\" id=\"" << html_escape(id) << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w
    << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << ' ' << h << "\" role=\"img\" aria-label=\"" << html_escape(title)
    << "\">\n<title>" << html_escape(title) << "</title>\n<text x=\"4\" y=\"18\" font-size=\"13\" font-weight=\"bold\">"
    << html_escape(title) << "</text>\n";
  return o.str();
}

}  // namespace

std::string number(double v, int precision) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream o;
  // Large numbers whole (123457, not 1.235e+05): counts of copies reach millions.
  if (std::abs(v) >= std::pow(10.0, precision)) o.setf(std::ios::fixed), precision = 0;
  o.precision(precision);
  o << v;
  return o.str();
}

std::vector<double> ticks(double lo, double hi, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  std::vector<double> out;
  // Multiples of step by index, not by repeated addition, so that 0.1 + 0.2 does not drift.
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) out.push_back(k * step);
  return out;
}

std::string tick_label(double v, double step) {
  if (!std::isfinite(v)) return "-";
  if (std::abs(v) < std::abs(step) * 1e-9) return "0";
  static const struct {
    double scale;
    const char* prefix;
  } kPrefixes[] = {{1e12, " T"}, {1e9, " G"}, {1e6, " M"}, {1e3, " k"}};
  double scale = 1;
  const char* prefix = "";
  for (const auto& p : kPrefixes) {
    if (std::abs(v) >= p.scale) {
      scale = p.scale;
      prefix = p.prefix;
      break;
    }
  }
  // As many decimals as the step needs at this scale (step 500 at k: one; step 0.02: two).
  const double s = std::abs(step) / scale;
  const int decimals = s > 0 ? std::clamp(static_cast<int>(std::ceil(-std::log10(s) - 1e-9)), 0, 9) : 0;
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(decimals);
  o << v / scale;
  std::string text = o.str();
  if (text.find('.') != std::string::npos) {
    text.erase(text.find_last_not_of('0') + 1);
    if (text.back() == '.') text.pop_back();
  }
  return text + prefix;
}

std::string shorten(const std::string& text, std::size_t max_chars) {
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;  // a UTF-8 continuation byte
    if (++chars > max_chars) return text.substr(0, i) + "…";
  }
  return text;
}

std::string legend(const std::vector<Category>& categories, double x, double y, double width) {
  std::ostringstream o;
  double at = x;
  for (const Category& k : categories) {
    const double w = 22 + 6.5 * static_cast<double>(k.name.size());
    if (at + w > x + width && at > x) break;  // keep inside the chart
    o << "<rect class=\"key\" x=\"" << c(at) << "\" y=\"" << c(y) << "\" width=\"10\" height=\"10\" fill=\"" << k.color
      << "\" stroke=\"#444\" stroke-width=\"0.5\"/><text x=\"" << c(at + 14) << "\" y=\"" << c(y + 9)
      << "\" font-size=\"11\">" << html_escape(k.name) << "</text>\n";
    at += w;
  }
  return o.str();
}

std::string line_plot(const std::string& id, const std::string& title, const std::string& xlabel,
                      const std::string& ylabel, const std::vector<Line>& lines) {
  const double W = 860, H = 320, L = 72, R = 230, T = 30, B = 48;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Line& l : lines) {
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      if (!std::isfinite(l.mean[i])) continue;
      x0 = std::min(x0, l.x[i]);
      x1 = std::max(x1, l.x[i]);
      for (double v : {l.mean[i], l.low[i], l.high[i]}) {
        if (std::isfinite(v)) y0 = std::min(y0, v), y1 = std::max(y1, v);
      }
    }
  }
  const bool empty = !std::isfinite(x0);
  if (empty) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 <= 0) {  // one x value: centre it
    const double pad = std::max(1e-9, std::abs(x0) * 0.1 + (x0 == 0 ? 1 : 0));
    x0 -= pad, x1 += pad;
  }
  if (y1 - y0 <= std::abs(y1) * 1e-12) {
    const double pad = std::max(1e-9, std::abs(y0) * 0.05 + (y0 == 0 ? 0.5 : 0));
    y0 -= pad, y1 += pad;
  }
  const double xpad = (x1 - x0) * 0.04, ypad = (y1 - y0) * 0.06;
  x0 -= xpad, x1 += xpad, y0 -= ypad, y1 += ypad;
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double y) { return T + (y1 - y) / (y1 - y0) * (H - T - B); };

  std::ostringstream o;
  o << svg_open(id, title, W, H);
  o << "<rect x=\"" << L << "\" y=\"" << T << "\" width=\"" << W - L - R << "\" height=\"" << H - T - B
    << "\" fill=\"#fff\" stroke=\"#444\"/>\n";
  const std::vector<double> xt = ticks(x0, x1), yt = ticks(y0, y1, 5);
  const double xs = xt.size() > 1 ? xt[1] - xt[0] : 1, ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double t : xt) {
    o << "<line x1=\"" << c(X(t)) << "\" x2=\"" << c(X(t)) << "\" y1=\"" << H - B << "\" y2=\"" << H - B + 5
      << "\" stroke=\"#444\"/><text x=\"" << c(X(t)) << "\" y=\"" << H - B + 18 << "\" text-anchor=\"middle\" font-size=\"11\">"
      << tick_label(t, xs) << "</text>\n";
  }
  for (double t : yt) {
    o << "<line x1=\"" << L - 5 << "\" x2=\"" << W - R << "\" y1=\"" << c(Y(t)) << "\" y2=\"" << c(Y(t))
      << "\" stroke=\"#eee\"/><text x=\"" << L - 8 << "\" y=\"" << c(Y(t) + 4) << "\" text-anchor=\"end\" font-size=\"11\">"
      << tick_label(t, ys) << "</text>\n";
  }
  o << "<text class=\"xlabel\" x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 10
    << "\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(xlabel) << "</text>\n"
    << "<text class=\"ylabel\" transform=\"translate(16," << (T + H - B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(ylabel) << "</text>\n";
  if (empty) {
    o << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << (T + H - B) / 2
      << "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#555\">no run has this metric</text>\n";
  }
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const Line& l = lines[k];
    // Band: one polygon per stretch of consecutive points that have an interval.
    for (std::size_t i = 0; i < l.x.size();) {
      std::size_t j = i;
      while (j < l.x.size() && std::isfinite(l.low[j]) && std::isfinite(l.high[j])) ++j;
      if (j > i) {
        o << "<polygon class=\"ci\" fill=\"" << l.color << "\" fill-opacity=\"0.18\" stroke=\"none\" points=\"";
        for (std::size_t a = i; a < j; ++a) o << c(X(l.x[a])) << ',' << c(Y(l.high[a])) << ' ';
        for (std::size_t a = j; a-- > i;) o << c(X(l.x[a])) << ',' << c(Y(l.low[a])) << ' ';
        o << "\"/>\n";
      }
      i = std::max(j, i + 1);
    }
    o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << l.color << "\" stroke-width=\"1.8\" points=\"";
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      if (std::isfinite(l.mean[i])) o << c(X(l.x[i])) << ',' << c(Y(l.mean[i])) << ' ';
    }
    o << "\"/>\n<g fill=\"" << l.color << "\">";
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      if (!std::isfinite(l.mean[i])) continue;
      o << "<circle cx=\"" << c(X(l.x[i])) << "\" cy=\"" << c(Y(l.mean[i])) << "\" r=\"3\">";
      if (i < l.tips.size()) o << "<title>" << html_escape(l.tips[i]) << "</title>";
      o << "</circle>";
    }
    o << "</g>\n";
    const double ly = T + 18 * static_cast<double>(k);
    o << "<rect x=\"" << W - R + 12 << "\" y=\"" << ly << "\" width=\"14\" height=\"10\" fill=\"" << l.color
      << "\" fill-opacity=\"0.35\"/><line x1=\"" << W - R + 12 << "\" x2=\"" << W - R + 26 << "\" y1=\"" << ly + 5
      << "\" y2=\"" << ly + 5 << "\" stroke=\"" << l.color << "\" stroke-width=\"1.8\"/><text x=\"" << W - R + 32
      << "\" y=\"" << ly + 9 << "\" font-size=\"11\"><title>" << html_escape(l.name) << "</title>"
      << html_escape(shorten(l.name, 32)) << "</text>\n";
  }
  o << "</svg></figure>\n";
  return o.str();
}

std::string stacked_bars(const std::string& id, const std::string& title, const std::vector<Category>& categories,
                         const std::vector<StackedRow>& rows) {
  const double W = 860, L = 250, R = 60, row = 22, top = 48;
  const double H = top + row * static_cast<double>(std::max<std::size_t>(1, rows.size())) + 24;
  const double width = W - L - R;
  std::ostringstream o;
  o << svg_open(id, title, W, H) << legend(categories, L, 26, width);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const StackedRow& s = rows[r];
    const double y = top + row * static_cast<double>(r);
    o << "<g class=\"bar\"><title>" << html_escape(s.tip) << "</title><text x=\"" << L - 6 << "\" y=\"" << y + 14
      << "\" text-anchor=\"end\" font-size=\"11\">" << html_escape(shorten(s.label, 40)) << "</text>";
    double at = 0, total = 0;
    for (std::size_t k = 0; k < s.shares.size() && k < categories.size(); ++k) {
      const double share = std::isfinite(s.shares[k]) ? std::max(0.0, s.shares[k]) : 0.0;
      total += share;
      if (share <= 0) continue;
      const double w = std::min(share, 1.0 - at) * width;
      o << "<rect x=\"" << c(L + at * width) << "\" y=\"" << y + 3 << "\" width=\"" << c(w) << "\" height=\"" << row - 6
        << "\" fill=\"" << categories[k].color << "\"><title>" << html_escape(s.label) << ": " << html_escape(categories[k].name)
        << " " << number(100 * share, 3) << " %</title></rect>";
      at += share;
    }
    if (total <= 0) {
      o << "<text x=\"" << L + 4 << "\" y=\"" << y + 14 << "\" font-size=\"11\" fill=\"#555\">"
        << html_escape(s.empty.empty() ? "none" : s.empty) << "</text>";
    } else {
      o << "<rect x=\"" << L << "\" y=\"" << y + 3 << "\" width=\"" << width << "\" height=\"" << row - 6
        << "\" fill=\"none\" stroke=\"#444\" stroke-width=\"0.5\"/>";
    }
    o << "</g>\n";
  }
  // Share axis under the bars.
  const double base = top + row * static_cast<double>(std::max<std::size_t>(1, rows.size()));
  for (int p = 0; p <= 100; p += 25) {
    const double x = L + p / 100.0 * width;
    o << "<line x1=\"" << c(x) << "\" x2=\"" << c(x) << "\" y1=\"" << base << "\" y2=\"" << base + 4
      << "\" stroke=\"#444\"/><text x=\"" << c(x) << "\" y=\"" << base + 16 << "\" text-anchor=\"middle\" font-size=\"10\">"
      << p << " %</text>\n";
  }
  o << "</svg></figure>\n";
  return o.str();
}

}  // namespace railcosim::campaigns::svg
