// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SolveSvg: the `ikopt solve --svg` picture of one solve: the seed pose (grey, dashed) and the
// solved pose (blue) of the model as stick figures (render/stick_figure.h), front and side
// views, with the goals' target points as markers: position goals (their target), pose goals
// (the target's position) and aim goals (the point looked at), labelled with the term name.
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <string>

#include "render/stick_figure.h"
#include "solver/problem.h"
#include "solver/solve_result.h"

namespace ikopt {

/// Markers for the targets of a problem's terms (the goal types listed above; others have no
/// single target point and are skipped).
std::vector<StickFigureMarker> ProblemMarkers(const Problem& problem);

/// The SVG of a solve. `up_W` / `forward_W`: the model's world up and forward axes (URDF robots
/// are z-up: the defaults). Throws std::invalid_argument if result.q does not fit the problem's
/// skeleton, and as RenderStickFigures.
std::string SolveSvg(const Problem& problem, const SolveResult& result, const std::string& title,
                     const Eigen::Vector3d& up_W = Eigen::Vector3d::UnitZ(),
                     const Eigen::Vector3d& forward_W = Eigen::Vector3d::UnitX());

}  // namespace ikopt
