// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "render/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/plot_colors.h"

namespace ikopt {
namespace {

// Ticks of an axis: decades on log axes, 1-2-5 steps on linear ones.
std::vector<double> Ticks(double lo, double hi, bool log) {
  std::vector<double> t;
  if (log) {
    for (double e = std::floor(std::log10(lo)); e <= std::ceil(std::log10(hi)) + 1e-9; e += 1.0) {
      const double v = std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
    }
    return t;
  }
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) {
    t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  }
  return t;
}

std::string TickLabel(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

void Range(const std::vector<PlotSeries>& s, bool x, bool log, double* lo, double* hi) {
  double a = INFINITY, b = -INFINITY;
  for (const PlotSeries& p : s) {
    for (double v : x ? p.x : p.y) {
      if (!std::isfinite(v) || (log && v <= 0)) continue;
      a = std::min(a, v);
      b = std::max(b, v);
    }
  }
  if (!std::isfinite(a)) {
    a = log ? 1.0 : 0.0;
    b = log ? 10.0 : 1.0;
  }
  if (log) {
    a = std::pow(10.0, std::floor(std::log10(a)));
    b = std::pow(10.0, std::ceil(std::log10(b)));
    if (b <= a) b = a * 10;
  } else if (b <= a) {
    b = a + 1.0;
  }
  if (std::isnan(*lo)) *lo = a;
  if (std::isnan(*hi)) *hi = b;
}

}  // namespace

void DrawLinePlot(SvgWriter* svg, double x, double y, double w, double h, const PlotAxes& ax,
                  const std::vector<PlotSeries>& series) {
  double x0 = ax.x_min, x1 = ax.x_max, y0 = ax.y_min, y1 = ax.y_max;
  Range(series, true, ax.log_x, &x0, &x1);
  Range(series, false, ax.log_y, &y0, &y1);
  // Plot area inside the panel: margins for labels and the legend on the right.
  const double left = x + 62, right = x + w - 150, top = y + 28, bottom = y + h - 42;
  auto X = [&](double v) {
    const double t = ax.log_x ? (std::log10(v) - std::log10(x0)) / (std::log10(x1) - std::log10(x0))
                              : (v - x0) / (x1 - x0);
    return left + t * (right - left);
  };
  auto Y = [&](double v) {
    const double t = ax.log_y ? (std::log10(v) - std::log10(y0)) / (std::log10(y1) - std::log10(y0))
                              : (v - y0) / (y1 - y0);
    return bottom - t * (bottom - top);
  };
  SvgStyle frame;
  frame.stroke = "#333";
  SvgStyle grid;
  grid.stroke = "#ddd";
  grid.stroke_width = 0.7;
  SvgTextStyle title;
  title.size = 14;
  title.weight = "bold";
  svg->Text(left, y + 18, ax.title, title);
  SvgTextStyle small;
  small.size = 10;
  small.anchor = "middle";
  for (double t : Ticks(x0, x1, ax.log_x)) {
    svg->Line(X(t), top, X(t), bottom, grid);
    svg->Text(X(t), bottom + 14, TickLabel(t), small);
  }
  small.anchor = "end";
  for (double t : Ticks(y0, y1, ax.log_y)) {
    svg->Line(left, Y(t), right, Y(t), grid);
    svg->Text(left - 4, Y(t) + 3, TickLabel(t), small);
  }
  svg->Rect(left, top, right - left, bottom - top, frame);
  SvgTextStyle label;
  label.size = 11;
  label.anchor = "middle";
  svg->Text(0.5 * (left + right), bottom + 32, ax.x_label, label);
  label.rotate_deg = -90;
  svg->Text(x + 14, 0.5 * (top + bottom), ax.y_label, label);
  auto inside = [&](double vx, double vy) {
    if (!std::isfinite(vx) || !std::isfinite(vy)) return false;
    if ((ax.log_x && vx <= 0) || (ax.log_y && vy <= 0)) return false;
    return vx >= x0 * (1 - 1e-12) - 1e-300 && vx <= x1 * (1 + 1e-12) + 1e-300 &&
           vy >= std::min(y0, y1) - 1e-12 * std::abs(y1 - y0) &&
           vy <= std::max(y0, y1) + 1e-12 * std::abs(y1 - y0);
  };
  SvgTextStyle legend;
  legend.size = 10;
  for (size_t s = 0; s < series.size(); ++s) {
    const PlotSeries& p = series[s];
    SvgStyle st;
    st.stroke = PlotColor(static_cast<int>(s));
    st.stroke_width = 1.6;
    if (s >= 8) st.dash = s >= 16 ? "2 2" : "6 3";  // tell repeated hues apart
    std::vector<Eigen::Vector2d> pts;
    for (size_t i = 0; i < p.x.size() && i < p.y.size(); ++i) {
      if (inside(p.x[i], p.y[i])) pts.emplace_back(X(p.x[i]), Y(p.y[i]));
    }
    svg->Polyline(pts, st);
    if (p.markers && pts.size() <= 40) {
      SvgStyle dot;
      dot.stroke = "none";
      dot.fill = st.stroke;
      for (const auto& q : pts) svg->Circle(q.x(), q.y(), 2.5, dot);
    }
    const double ly = top + 6 + 15 * static_cast<double>(s);
    svg->Line(right + 10, ly, right + 30, ly, st);
    svg->Text(right + 34, ly + 3.5, p.label, legend);
  }
}

}  // namespace ikopt
