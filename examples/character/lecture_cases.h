// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The lecture's character-IK cases on a BVH figure (the CMU skeleton of 131_01, standing at the
// origin, facing +z, y up), each one Zhao–Badler problem built with the C++ API:
//
//   Reach      the right hand to a point in front, low enough that the figure must lean, while
//              the feet stay put (pose goals) and the centre of mass stays over the feet
//              (support-polygon goal). Without the balance goal the same reach tips the centre
//              of mass out of the polygon (the case checks both).
//   Vaulter    both hands on the line from the right shoulder to the vault box on the ground
//              in front (a pole held in both hands), at least 0.25 m apart (distance goal).
//   Glass      the right hand slides along a table top (plane goal for the height, a vertical
//              line goal for the point on the path) in five steps, the glass kept upright
//              (direction goal on the hand axis that is vertical when the hand first touches).
//   Leg length the one knee-flexion channel that gives a requested hip-to-ankle distance
//              (distance goal), every other channel locked; checked against an independent
//              bisection on the leg's own geometry.
// Each case returns its problems, results and checks, and a stick-figure SVG
// (render/stick_figure.h). Used by examples/character/main.cc (the program) and by
// tests/character_cases_test.cc (which writes the SVGs into docs/img/).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "solver/problem.h"
#include "solver/solve_result.h"

namespace ikopt::character {

/// The figure all cases start from.
struct Figure {
  Motion clip;
  FigureSkeleton bvh;  ///< with estimated masses (character/figure_masses.h)
  FigureLimits limits;
  Eigen::VectorXd q_stand;  ///< frame 0 of the clip moved to the origin (root x, z = 0)
};

/// Reads the clip (CMU units) and the limits file; throws std::runtime_error with the reader's
/// message on failure.
Figure LoadFigure(const std::string& bvh_path, const std::string& limits_path);

/// A check of a case: `value` must be ≤ `limit` (units in the label).
struct CaseCheck {
  std::string what;
  double value = 0.0;
  double limit = 0.0;
  bool ok() const { return value <= limit; }
};

/// The outcome of a case.
struct CaseResult {
  std::string name;  ///< "reach", "vaulter", "glass", "leg_length"
  std::string description;
  std::vector<SolveResult> results;  ///< one per solve (the glass has one per step)
  std::vector<CaseCheck> checks;
  std::string svg;  ///< the stick-figure render
  bool ok() const;
};

CaseResult Reach(const Figure& figure);
CaseResult Vaulter(const Figure& figure);
CaseResult Glass(const Figure& figure);
CaseResult LegLength(const Figure& figure);

/// All four, in the order above.
std::vector<CaseResult> AllCases(const Figure& figure);

}  // namespace ikopt::character
