// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The scaling study (bench/scaling_main.cc runs it; results in docs/benchmarks.md):
//
//  1. Spatial serial chains of n = 2, 4, 8, ..., 256 revolute DOF (SkeletonBuilder; links of
//     1/n m along x, joint axes cycling z, y, x; limits ±π/2), targets = FK of random
//     configurations within the limits (reachable by construction); a position goal on the tip
//     for n < 6, a pose goal for n ≥ 6; every solve from the mid-limit seed (the straight
//     chain) with the shared restart driver and a time cap. Median time per solve and per iteration
//     against n per solver, and the growth exponent p of time ≈ c·nᵖ (least squares on
//     log time against log n).
//  2. The Atlas tree (floating base + 30 DOF) with k = 1..5 simultaneous pose goals (l_foot,
//     r_foot, l_hand, r_hand, head, in that order), targets from FK of random configurations
//     (floating base within ±0.1 m, ±0.3 rad of the origin): time per solve and per iteration
//     against k, exponent as above.
//  3. Buss & Kim's (2005) "Y" and "double-Y" trees, position targets on every leaf (2 and 4),
//     every method run ONCE from the same start with restarts and the stall test disabled
//     (SolverOptions::stall_steps = 0: the curve is the method's own), recording the total
//     position error |r| after each iteration: error against iteration per method, the median
//     over a few targets. The per-iteration error is obtained without touching the solvers: a
//     method's k-th iterate is the answer of the same deterministic attempt with a budget of k
//     iterations (a harness-only re-implementation of an iteration callback; O(K²) iterations,
//     cheap on these small trees).
//
// Thread-safety: single-threaded, no shared state.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "skeleton/skeleton.h"

namespace ikopt::bench {

/// Spatial chain of n ≥ 1 revolute DOF as described above; tip frame "tip". Throws
/// std::invalid_argument naming "n" if n < 1.
std::shared_ptr<const Skeleton> MakeSpatialChain(int n);
/// Buss & Kim's Y tree (levels = 1: a trunk splitting into 2 branches) or double-Y (levels = 2:
/// each branch splitting again, 4 leaves); every segment has `joints_per_segment` revolute
/// joints (axes cycling z, y, x, limits ±π, 0.25 m apart). Leaf frames "leaf0", "leaf1", ...
/// Throws std::invalid_argument naming the field for levels ∉ {1, 2} or joints_per_segment < 1.
std::shared_ptr<const Skeleton> MakeYTree(int levels, int joints_per_segment);

/// Least-squares slope of log(y) against log(x) over the points with x, y > 0 and finite
/// (NaN if fewer than two such points).
double FitGrowthExponent(const std::vector<double>& x, const std::vector<double>& y);

struct ScalingOptions {
  std::vector<std::string> solvers;  ///< empty: every ikopt solver but "default" (= "lm" here)
  std::vector<int> chain_sizes = {2, 4, 8, 16, 32, 64, 128, 256};
  int trials = 20;          ///< targets per chain size
  int atlas_trials = 100;   ///< targets per goal count on Atlas (part 2)
  double timeout_s = 0.02;  ///< cap of one solve
  std::uint64_t seed = 1;
  std::string atlas_path;  ///< Atlas URDF; empty: skip part 2
  int y_iterations = 150;  ///< K of part 3
  int y_targets = 5;       ///< targets per tree in part 3 (median error reported)
};

/// Time of one solver at one size.
struct ScalingPoint {
  double n = 0;  ///< DOF (chains) or number of goals (Atlas)
  int dof = 0;   ///< variables of the problem
  int trials = 0, solved = 0;
  double mean_us = 0.0;  ///< mean time per solve (failures included)
  /// Median time per solve: what the plots and fits use (robust to the preemptions of a
  /// shared machine).
  double median_us = 0.0;
  double mean_iterations = 0.0;   ///< mean iterations per solve (over all attempts)
  double us_per_iteration = 0.0;  ///< median over solves of time / iterations
};

struct ScalingSeries {
  std::string solver;
  std::vector<ScalingPoint> points;
  double exponent_solve = NAN;      ///< growth exponent of median_us
  double exponent_iteration = NAN;  ///< growth exponent of us_per_iteration
};

struct ErrorCurve {
  std::string solver;
  std::vector<double> error;  ///< median |r| (m) after 0, 1, ..., K iterations
};

struct ScalingReport {
  ScalingOptions options;
  std::vector<ScalingSeries> chains, atlas;
  std::vector<ErrorCurve> y_tree, double_y_tree;
  int y_dofs = 0, double_y_dofs = 0;
};

/// Runs the three parts. `progress` (optional) gets a line per finished series.
ScalingReport RunScaling(const ScalingOptions& options, std::ostream* progress = nullptr);

nlohmann::ordered_json ToJson(const ScalingReport& report);
/// Log-log plots of time per solve and per iteration against n (chains).
std::string ChainsSvg(const ScalingReport& report);
/// The same against the number of goals (Atlas).
std::string AtlasSvg(const ScalingReport& report);
/// Error against iteration, one line per method, Y and double-Y panels.
std::string YTreesSvg(const ScalingReport& report);
/// Markdown tables of the three parts (for docs/benchmarks.md).
std::string ToMarkdown(const ScalingReport& report);

}  // namespace ikopt::bench
