// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Horizontal bar charts for benchmark reports (solve rate and mean time per solver in
// `ikopt bench --svg`): one bar per label, coloured by render/plot_colors.h, the value printed
// at the bar's end with a printf format; linear or log scale (bars start a little below the
// smallest decade so the smallest value still shows). Drawn into an SvgWriter (render/svg.h).
//
// Thread-safety: reentrant; the SvgWriter is the caller's.
#pragma once

#include <string>
#include <vector>

#include "render/svg.h"

namespace ikopt {

/// Horizontal bar chart into the rectangle (x, y, w, h) of svg. `value_format` is a printf
/// format for one double ("%.2f"). Non-finite or non-positive values draw no bar.
void DrawBarChart(SvgWriter* svg, double x, double y, double w, double h, const std::string& title,
                  const std::vector<std::string>& labels, const std::vector<double>& values,
                  const std::string& value_format, bool log_scale = false);

}  // namespace ikopt
