// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The colours of plot series (render/line_plot.h, render/bar_chart.h): a fixed palette of 16
// SVG colours, so that a solver keeps its colour across the plots of one report.
//
// Thread-safety: pure function.
#pragma once

#include <string>

namespace ikopt {

/// Colour of series i ("#rrggbb"); i wraps around the palette (negative i too).
std::string PlotColor(int i);

}  // namespace ikopt
