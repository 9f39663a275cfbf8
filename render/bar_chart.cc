// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "render/bar_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/plot_colors.h"

namespace ikopt {

void DrawBarChart(SvgWriter* svg, double x, double y, double w, double h, const std::string& title,
                  const std::vector<std::string>& labels, const std::vector<double>& values,
                  const std::string& value_format, bool log_scale) {
  const double left = x + 110, right = x + w - 70, top = y + 28, bottom = y + h - 8;
  SvgTextStyle ts;
  ts.size = 14;
  ts.weight = "bold";
  svg->Text(x + 4, y + 18, title, ts);
  double vmax = 0.0, vmin = INFINITY;
  for (double v : values) {
    if (std::isfinite(v)) vmax = std::max(vmax, v);
    if (std::isfinite(v) && v > 0) vmin = std::min(vmin, v);
  }
  if (!(vmax > 0)) vmax = 1.0;
  double lmin = 0, lmax = 1;
  if (log_scale) {
    lmin = std::floor(std::log10(std::isfinite(vmin) ? vmin : 1.0));
    lmax = std::ceil(std::log10(vmax));
    if (lmax <= lmin) lmax = lmin + 1;
  }
  auto L = [&](double v) {
    if (!std::isfinite(v) || v <= 0) return 0.0;
    if (!log_scale) return (right - left) * v / vmax;
    return (right - left) * std::max(0.0, (std::log10(v) - lmin + 0.15) / (lmax - lmin + 0.15));
  };
  const int n = static_cast<int>(labels.size());
  const double row = n ? (bottom - top) / n : 0.0;
  SvgTextStyle lab;
  lab.size = 10;
  lab.anchor = "end";
  SvgTextStyle val;
  val.size = 10;
  for (int i = 0; i < n; ++i) {
    const double cy = top + row * (i + 0.5);
    SvgStyle bar;
    bar.stroke = "none";
    bar.fill = PlotColor(i);
    const double v = i < static_cast<int>(values.size()) ? values[i] : 0.0;
    svg->Rect(left, cy - 0.35 * row, L(v), 0.7 * row, bar);
    svg->Text(left - 5, cy + 3.5, labels[i], lab);
    char b[64];
    std::snprintf(b, sizeof(b), value_format.c_str(), v);
    svg->Text(left + L(v) + 4, cy + 3.5, b, val);
  }
  SvgStyle axis;
  axis.stroke = "#333";
  svg->Line(left, top, left, bottom, axis);
}

}  // namespace ikopt
