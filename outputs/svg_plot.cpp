#include "outputs/svg_plot.h"

// GCC 12 reports a false -Wrestrict inside std::string's operator+ (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)  // clang has no -Wrestrict (the fuzz build)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "outputs/general_number.h"
#include "outputs/report_table.h"

namespace railcosim::outputs::svg {
namespace {

using outputs::html_escape;

// 10^k, as std::pow gives it (correctly rounded, exact for k <= 22), without its cost per number.
double power_of_ten(int k) {
  static constexpr double kExact[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  return k >= 0 && k <= 22 ? kExact[k] : std::pow(10.0, k);
}

// number(v, precision) appended to `out`, without a string of its own.
void append_number(std::string& out, double v, int precision) {
  if (!std::isfinite(v)) {
    out += '-';
    return;
  }
  // std::to_chars with a precision prints exactly what printf's %.*g (and %.*f) print, which is
  // what an ostream with that precision (and std::fixed) prints; without a stream per number it
  // is some 20 times cheaper, and a report formats some 50 000 of them (to_chars_general: the
  // same bytes, most of them without libstdc++'s Ryu printf).
  char buf[400];  // %.0f of the largest double has 309 digits
  // Large numbers whole (123457, not 1.235e+05): counts of copies reach millions.
  const bool whole = std::abs(v) >= power_of_ten(precision);
  const auto r = whole ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 0)
                       : to_chars_general(buf, buf + sizeof buf, v, precision < 0 ? 6 : precision);
  out.append(buf, r.ptr);
}

// Coordinates: 6 significant digits keep the text short and the drawing exact to a pixel.
constexpr int kCoordinateDigits = 6;
std::string c(double v) { return number(v, kCoordinateDigits); }

std::string svg_open(const std::string& id, const std::string& title, double w, double h,
                     const char* cls = "plot") {
  std::ostringstream o;
  o << "<svg class=\"" << cls << "\" id=\"" << html_escape(id) << "\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w
    << "\" height=\"" << h << "\" viewBox=\"0 0 " << w << ' ' << h
    << "\" style=\"max-width:100%;height:auto\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" role=\"img\" aria-label=\"" << html_escape(title)
    << "\">\n<title>" << html_escape(title) << "</title>\n<text x=\"4\" y=\"18\" font-size=\"13\" font-weight=\"bold\">"
    << html_escape(title) << "</text>\n";
  return o.str();
}

// The plot area of a chart and its mapping from data to pixels.
struct Frame {
  double W, H, L, R, T, B;  // size and margins
  double x0, x1, y0, y1;    // data range
  double X(double x) const { return L + (x - x0) / (x1 - x0) * (W - L - R); }
  double Y(double y) const { return T + (y1 - y) / (y1 - y0) * (H - T - B); }
};

// The text of the x coordinates of a series, kept for the next series with the same times: the
// series of a run share them, and a coordinate's text (a std::to_chars with a precision) costs
// more than the rest of its point. For one x mapping (a frame's L, R, W, x0, x1).
class XTexts {
 public:
  explicit XTexts(const Frame& f) : f_(f) {}
  const std::vector<std::string>& of(const std::vector<double>& x) {
    if (x != x_) {  // a NaN never compares equal: computed again, as it must be
      x_ = x;
      texts_.clear();
      texts_.reserve(x.size());
      for (double v : x) texts_.push_back(c(f_.X(v)));
    }
    return texts_;
  }

 private:
  Frame f_;
  std::vector<double> x_;
  std::vector<std::string> texts_;
};

// "x,y " of one point of a points attribute, y in pixels.
void add_point(std::string& points, const std::string& x, double y) {
  points += x;
  points += ',';
  append_number(points, y, kCoordinateDigits);
  points += ' ';
}

void draw_frame(std::ostringstream& o, const Frame& f) {
  o << "<rect x=\"" << f.L << "\" y=\"" << f.T << "\" width=\"" << f.W - f.L - f.R << "\" height=\"" << f.H - f.T - f.B
    << "\" fill=\"#fff\" stroke=\"#444\"/>\n";
}

void draw_shades(std::ostringstream& o, const Frame& f, const std::vector<Shade>& shades) {
  for (const Shade& s : shades) {
    const double a = f.X(std::max(f.x0, s.start)), b = f.X(std::min(f.x1, s.end));
    if (!(b > a)) continue;
    o << "<rect class=\"" << (s.failure ? "failure" : "attack") << "\" x=\"" << c(a) << "\" y=\"" << f.T << "\" width=\""
      << c(b - a) << "\" height=\"" << f.H - f.T - f.B << "\" fill=\"#bbb\" fill-opacity=\"" << (s.failure ? "0.25" : "0.5")
      << "\"><title>" << html_escape(s.label) << "</title></rect>\n";
  }
}

void draw_x_axis(std::ostringstream& o, const Frame& f, const std::string& label) {
  const std::vector<double> xt = ticks(f.x0, f.x1);
  const double step = xt.size() > 1 ? xt[1] - xt[0] : 1;
  for (double t : xt) {
    o << "<line x1=\"" << c(f.X(t)) << "\" x2=\"" << c(f.X(t)) << "\" y1=\"" << f.H - f.B << "\" y2=\"" << f.H - f.B + 5
      << "\" stroke=\"#444\"/><text x=\"" << c(f.X(t)) << "\" y=\"" << f.H - f.B + 18
      << "\" text-anchor=\"middle\" font-size=\"11\">" << tick_label(t, step) << "</text>\n";
  }
  o << "<text class=\"xlabel\" x=\"" << (f.L + f.W - f.R) / 2 << "\" y=\"" << f.H - 8
    << "\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(label) << "</text>\n";
}

void draw_y_label(std::ostringstream& o, const Frame& f, const std::string& label) {
  o << "<text class=\"ylabel\" transform=\"translate(14," << (f.T + f.H - f.B) / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(label) << "</text>\n";
}

// Legend entries down the right margin; what does not fit is summed up in a last line.
struct Key {
  std::string name, color;
  bool band;
};

void draw_keys(std::ostringstream& o, const Frame& f, const std::vector<Key>& keys) {
  const double x = f.W - f.R + 10, row = 15;
  const std::size_t fit = static_cast<std::size_t>(std::max(1.0, (f.H - f.T - f.B) / row));
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const double y = f.T + row * static_cast<double>(k);
    if (k + 1 == fit && keys.size() > fit) {
      o << "<text x=\"" << x << "\" y=\"" << y + 8 << "\" font-size=\"11\" fill=\"#555\">… " << keys.size() - k
        << " more</text>\n";
      break;
    }
    if (keys[k].band) {
      o << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"14\" height=\"9\" fill=\"" << keys[k].color
        << "\" fill-opacity=\"0.35\"/>";
    } else {
      o << "<rect x=\"" << x << "\" y=\"" << y + 3 << "\" width=\"14\" height=\"3\" fill=\"" << keys[k].color << "\"/>";
    }
    o << "<text x=\"" << x + 19 << "\" y=\"" << y + 8 << "\" font-size=\"11\"><title>" << html_escape(keys[k].name)
      << "</title>" << html_escape(shorten(keys[k].name, 24)) << "</text>\n";
  }
}

// The y range of a plot's traces and bands (finite values), widened by `margin` of itself on
// each side; a flat range is opened around its value. False if there is no finite value (the
// range is then [0, 1] before the margin).
bool fit_y(Frame& f, const TimePlot& p, double margin) {
  f.y0 = INFINITY, f.y1 = -INFINITY;
  auto widen = [&](double v) {
    if (std::isfinite(v)) f.y0 = std::min(f.y0, v), f.y1 = std::max(f.y1, v);
  };
  for (const Trace& t : p.traces) {
    for (double v : t.y) widen(v);
  }
  for (const Band& b : p.bands) {
    for (std::size_t i = 0; i < b.x.size(); ++i) widen(b.low[i]), widen(b.high[i]);
  }
  const bool any = std::isfinite(f.y0);
  if (!any) f.y0 = 0, f.y1 = 1;
  if (f.y1 - f.y0 <= std::max(std::abs(f.y1), std::abs(f.y0)) * 1e-12) {
    const double pad = std::max(1e-9, std::abs(f.y0) * 0.05 + 0.5);
    f.y0 -= pad, f.y1 += pad;
  }
  const double pad = (f.y1 - f.y0) * margin;
  f.y0 -= pad, f.y1 += pad;
  return any;
}

// The one line under the title (which trains a plot draws).
void draw_note(std::ostringstream& o, const std::string& note) {
  if (note.empty()) return;
  o << "<text class=\"note\" x=\"4\" y=\"33\" font-size=\"11\" fill=\"#555\">" << html_escape(note) << "</text>\n";
}

}  // namespace

std::string figure(const std::string& svg) { return "<figure>" + svg + "</figure>\n"; }

std::string standalone(const std::string& svg) { return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg; }

std::string time_plot(const TimePlot& p) {
  Frame f{860, 310, 72, 170, p.note.empty() ? 30.0 : 42.0, 45, p.x0, p.x1, INFINITY, -INFINITY};
  const bool empty = !fit_y(f, p, 0.05);
  if (!(f.x1 > f.x0)) f.x1 = f.x0 + 1;

  std::ostringstream o;
  o << svg_open(p.id, p.title, f.W, f.H);
  draw_note(o, p.note);
  draw_frame(o, f);
  draw_shades(o, f, p.shades);
  const std::vector<double> yt = ticks(f.y0 / p.y_scale, f.y1 / p.y_scale, 5);
  const double ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  for (double t : yt) {
    const double y = f.Y(t * p.y_scale);
    o << "<line x1=\"" << f.L - 5 << "\" x2=\"" << f.W - f.R << "\" y1=\"" << c(y) << "\" y2=\"" << c(y)
      << "\" stroke=\"#eee\"/><text x=\"" << f.L - 8 << "\" y=\"" << c(y + 4) << "\" text-anchor=\"end\" font-size=\"11\">"
      << tick_label(t, ys) << "</text>\n";
  }
  draw_x_axis(o, f, p.xlabel);
  draw_y_label(o, f, p.ylabel);
  if (empty) {
    o << "<text x=\"" << (f.L + f.W - f.R) / 2 << "\" y=\"" << (f.T + f.H - f.B) / 2
      << "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#555\">no data</text>\n";
  }
  std::vector<Key> keys;
  XTexts x_texts(f);
  std::string points;  // one element's points attribute, inserted at once
  for (const Band& b : p.bands) {
    keys.push_back({b.name, b.color, true});
    const std::vector<std::string>& xs = x_texts.of(b.x);
    // One polygon per stretch of points with finite bounds.
    for (std::size_t i = 0; i < b.x.size();) {
      std::size_t j = i;
      while (j < b.x.size() && std::isfinite(b.low[j]) && std::isfinite(b.high[j])) ++j;
      if (j > i) {
        points.clear();
        for (std::size_t a = i; a < j; ++a) add_point(points, xs[a], f.Y(b.high[a]));
        for (std::size_t a = j; a-- > i;) add_point(points, xs[a], f.Y(b.low[a]));
        o << "<polygon class=\"band\" fill=\"" << b.color << "\" fill-opacity=\"" << b.opacity << "\" stroke=\"none\" points=\""
          << points << "\"><title>" << html_escape(b.name) << "</title></polygon>\n";
      }
      i = std::max(j, i + 1);
    }
  }
  for (const Trace& t : p.traces) {
    keys.push_back({t.name, t.color, false});
    if (p.style == Style::points) {
      o << "<g class=\"series\" fill=\"" << t.color << "\"><title>" << html_escape(t.name) << "</title>";
      for (std::size_t i = 0; i < t.x.size(); ++i) {
        if (std::isfinite(t.y[i])) o << "<circle cx=\"" << c(f.X(t.x[i])) << "\" cy=\"" << c(f.Y(t.y[i])) << "\" r=\"1.8\"/>";
      }
      o << "</g>\n";
      continue;
    }
    const std::vector<std::string>& xs = x_texts.of(t.x);
    points.clear();
    for (std::size_t i = 0; i < t.x.size(); ++i) {
      if (!std::isfinite(t.y[i])) continue;
      if (p.style == Style::step && i > 0 && std::isfinite(t.y[i - 1])) add_point(points, xs[i], f.Y(t.y[i - 1]));
      add_point(points, xs[i], f.Y(t.y[i]));
    }
    o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << t.color << "\" stroke-width=\"1.3\" points=\"" << points
      << "\"><title>" << html_escape(t.name) << "</title></polyline>\n";
  }
  draw_keys(o, f, keys);
  o << "</svg>";
  return o.str();
}

std::string panels_plot(const TimePlot& p) {
  const double panel = 72, gap = 8;
  const double n = static_cast<double>(std::max<std::size_t>(1, p.traces.size()));
  const double top = p.note.empty() ? 30.0 : 42.0;
  Frame whole{860, top + n * (panel + gap) - gap + 45, 72, 170, top, 45, p.x0, p.x1 > p.x0 ? p.x1 : p.x0 + 1, INFINITY, -INFINITY};
  fit_y(whole, p, 0.08);

  std::ostringstream o;
  o << svg_open(p.id, p.title, whole.W, whole.H);
  draw_note(o, p.note);
  const std::vector<double> yt = ticks(whole.y0 / p.y_scale, whole.y1 / p.y_scale, 3);
  const double ys = yt.size() > 1 ? yt[1] - yt[0] : 1;
  XTexts x_texts(whole);  // a panel's x mapping is the whole plot's
  std::string points;
  for (std::size_t k = 0; k < p.traces.size(); ++k) {
    const Trace& t = p.traces[k];
    Frame f = whole;
    f.T = top + static_cast<double>(k) * (panel + gap);
    f.B = whole.H - f.T - panel;
    draw_frame(o, f);
    draw_shades(o, f, p.shades);
    for (double v : yt) {
      const double y = f.Y(v * p.y_scale);
      o << "<line x1=\"" << f.L - 4 << "\" x2=\"" << f.W - f.R << "\" y1=\"" << c(y) << "\" y2=\"" << c(y)
        << "\" stroke=\"#eee\"/><text x=\"" << f.L - 7 << "\" y=\"" << c(y + 4) << "\" text-anchor=\"end\" font-size=\"10\">"
        << tick_label(v, ys) << "</text>\n";
    }
    for (const Band& b : p.bands) {
      const std::vector<std::string>& xs = x_texts.of(b.x);
      points.clear();
      for (std::size_t a = 0; a < b.x.size(); ++a) {
        if (std::isfinite(b.high[a])) add_point(points, xs[a], f.Y(b.high[a]));
      }
      for (std::size_t a = b.x.size(); a-- > 0;) {
        if (std::isfinite(b.low[a])) add_point(points, xs[a], f.Y(b.low[a]));
      }
      o << "<polygon class=\"band\" fill=\"" << b.color << "\" fill-opacity=\"" << b.opacity << "\" stroke=\"none\" points=\""
        << points << "\"><title>" << html_escape(b.name) << "</title></polygon>\n";
    }
    const std::vector<std::string>& xs = x_texts.of(t.x);
    points.clear();
    for (std::size_t i = 0; i < t.x.size(); ++i) {
      if (std::isfinite(t.y[i])) add_point(points, xs[i], f.Y(t.y[i]));
    }
    o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << t.color << "\" stroke-width=\"1.1\" points=\"" << points
      << "\"><title>" << html_escape(t.name) << "</title></polyline>\n";
    o << "<rect x=\"" << f.W - f.R + 10 << "\" y=\"" << f.T + panel / 2 - 2 << "\" width=\"14\" height=\"3\" fill=\"" << t.color
      << "\"/><text x=\"" << f.W - f.R + 29 << "\" y=\"" << f.T + panel / 2 + 3 << "\" font-size=\"11\">"
      << html_escape(shorten(t.name, 24)) << "</text>\n";
  }
  if (p.traces.empty()) {
    o << "<text x=\"" << (whole.L + whole.W - whole.R) / 2 << "\" y=\"" << top + panel / 2
      << "\" text-anchor=\"middle\" font-size=\"12\" fill=\"#555\">no data</text>\n";
  }
  if (!p.bands.empty()) {
    const double y = top + n * (panel + gap) - gap - 12;
    o << "<rect x=\"" << whole.W - whole.R + 10 << "\" y=\"" << y << "\" width=\"14\" height=\"9\" fill=\"" << p.bands[0].color
      << "\" fill-opacity=\"0.35\"/><text x=\"" << whole.W - whole.R + 29 << "\" y=\"" << y + 8 << "\" font-size=\"10\">"
      << html_escape(shorten(p.bands[0].name, 26)) << "</text>\n";
  }
  draw_x_axis(o, whole, p.xlabel);
  draw_y_label(o, whole, p.ylabel);
  o << "</svg>";
  return o.str();
}

std::string strip_plot(const std::string& id, const std::string& title, const std::string& xlabel,
                       const std::string& ylabel, const std::vector<Strip>& strips, const std::vector<Shade>& shades,
                       double x0, double x1) {
  const double n = static_cast<double>(std::max<std::size_t>(1, strips.size()));
  const double row = std::clamp(240.0 / n, 4.0, 18.0);
  // The same plot area as a time plot's, so that the time axes of the report line up.
  Frame f{860, 30 + 45 + row * n, 72, 170, 30, 45, x0, x1 > x0 ? x1 : x0 + 1, 0, n};
  // Label every row when there is room, else every k-th (always the first and the last).
  const std::size_t every = row >= 11 ? 1 : static_cast<std::size_t>(std::ceil(11.0 / row));
  std::ostringstream o;
  o << svg_open(id, title, f.W, f.H);
  draw_frame(o, f);
  draw_shades(o, f, shades);
  for (std::size_t k = 0; k < strips.size(); ++k) {
    const Strip& s = strips[k];
    const double top = f.T + row * static_cast<double>(k);
    const bool last = k + 1 == strips.size() && k % every >= (every + 1) / 2;
    if (k % every == 0 || last) {
      o << "<text x=\"" << f.L - 6 << "\" y=\"" << c(top + row / 2 + 4) << "\" text-anchor=\"end\" font-size=\"11\">"
        << html_escape(shorten(s.name, 14)) << "</text>\n";
    }
    o << "<g class=\"series\" fill=\"" << s.color << "\"><title>" << html_escape(s.name) << "</title>";
    for (const auto& [a, b] : s.on) {
      const double xa = f.X(std::max(a, f.x0)), xb = f.X(std::min(b, f.x1));
      // At least a pixel, so that a short detection stays visible.
      o << "<rect x=\"" << c(xa) << "\" y=\"" << c(top + row * 0.15) << "\" width=\"" << c(std::max(1.0, xb - xa))
        << "\" height=\"" << c(row * 0.7) << "\"/>";
    }
    o << "</g>\n";
  }
  draw_x_axis(o, f, xlabel);
  draw_y_label(o, f, ylabel);
  o << "</svg>";
  return o.str();
}

std::string bar_chart(const std::string& id, const std::string& title, const std::string& xlabel,
                      const std::string& ylabel, const std::vector<std::pair<std::string, double>>& values,
                      const std::string& empty, const std::vector<std::string>& colors) {
  const double W = 860, row = 20, L = 200, R = 90, top = 28;
  double vmax = 0;
  for (const auto& [k, v] : values) vmax = std::max(vmax, v);
  const bool none = !(vmax > 0);
  const double rows = static_cast<double>(none ? 1 : values.size());
  const double H = top + row * rows + 40;
  std::ostringstream o;
  o << svg_open(id, title, W, H, "bars");
  if (none) {
    o << "<text x=\"" << L << "\" y=\"" << top + 13 << "\" font-size=\"11\" fill=\"#555\">" << html_escape(empty) << "</text>\n";
  } else {
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double y = top + row * static_cast<double>(i);
      const double w = values[i].second / vmax * (W - L - R);
      const std::string& fill = i < colors.size() ? colors[i] : std::string("#0072B2");
      o << "<text x=\"" << L - 6 << "\" y=\"" << y + 13 << "\" text-anchor=\"end\" font-size=\"11\">"
        << html_escape(shorten(values[i].first, 30)) << "</text><rect x=\"" << L << "\" y=\"" << y + 2 << "\" width=\"" << c(w)
        << "\" height=\"" << row - 6 << "\" fill=\"" << fill << "\"/><text x=\"" << c(L + w + 6) << "\" y=\"" << y + 13
        << "\" font-size=\"11\">" << number(values[i].second, 10) << "</text>\n";
    }
  }
  o << "<text class=\"xlabel\" x=\"" << L + (W - L - R) / 2 << "\" y=\"" << H - 10
    << "\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(xlabel) << "</text>\n"
    << "<text class=\"ylabel\" transform=\"translate(14," << top + row * rows / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(ylabel) << "</text>\n";
  o << "</svg>";
  return o.str();
}

std::string number(double v, int precision) {
  std::string text;
  append_number(text, v, precision);
  return text;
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
  o << "<figure>" << svg_open(id, title, W, H);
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
  o << "<figure>" << svg_open(id, title, W, H) << legend(categories, L, 26, width);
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

}  // namespace railcosim::outputs::svg
