// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Line plots for benchmark reports (the solve-time curves of `ikopt bench`, the scaling study,
// the Y-tree convergence curves): a panel with a frame, grid and tick labels (decades on log
// axes, 1-2-5 steps on linear ones), axis labels, a title, one polyline per series in the
// palette of render/plot_colors.h (series 8-15 dashed, 16+ dotted, to tell repeated hues apart)
// and a legend on the right. Drawn into an SvgWriter (render/svg.h) in its user units (y down).
//
// Thread-safety: reentrant; the SvgWriter is the caller's.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "render/svg.h"

namespace ikopt {

/// One data series of a line plot.
struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  bool markers = true;  ///< dots at the points (only for series of at most 40 points)
};

/// Axes of a plot panel.
struct PlotAxes {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  /// Ranges; NaN = from the data (log axes round to decades).
  double x_min = NAN, x_max = NAN, y_min = NAN, y_max = NAN;
};

/// Draws a line plot with axes, ticks, grid and a legend into the rectangle (x, y, w, h) of svg.
/// Points that are not finite, outside the ranges, or non-positive on a log axis are skipped.
void DrawLinePlot(SvgWriter* svg, double x, double y, double w, double h, const PlotAxes& axes,
                  const std::vector<PlotSeries>& series);

}  // namespace ikopt
