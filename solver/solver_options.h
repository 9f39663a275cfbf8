// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SolverOptions: tolerances, budgets, restarts and the solve mode, shared by every backend.
// Determinism: iteration, evaluation and restart limits are the default stop; restarts draw
// from std::mt19937_64(seed); a wall-clock limit is optional (off by default) and is the only
// option that can make results depend on the machine's speed.
#pragma once

#include <cstdint>
#include <string>

namespace ikopt {

/// What to return when several attempts (restarts) are made.
enum class SolveMode {
  kSpeed,     ///< the first solution within tolerance
  kDistance,  ///< within the restart budget, the solution closest to the seed (|θ − θ₀|₂)
  kBest,      ///< within the restart budget, the solution of lowest total cost
};

const char* SolveModeName(SolveMode mode);

/// How the priority levels of the terms (Term::priority) are treated.
enum class Priorities {
  kLexicographic,  ///< level k minimised over the minimisers of levels < k (the default)
  kWeighted,       ///< every term in one weighted sum, whatever its level (Zhao–Badler)
};

const char* PrioritiesName(Priorities priorities);
/// "lexicographic" / "weighted" → *out; false (out untouched) for any other text.
bool ParsePriorities(const std::string& name, Priorities* out);
/// Largest level number a term may have (Term::priority).
constexpr int kMaxPriority = 1000;

struct SolverOptions {
  // Success test (re-checked by ikopt for every goal term; preference terms are never tested).
  double position_tolerance = 1e-5;    ///< m, per goal
  double rotation_tolerance = 1e-5;    ///< rad, per goal
  double other_tolerance = 1e-6;       ///< |r| of goals whose residual is neither m nor rad
  double constraint_tolerance = 1e-9;  ///< largest allowed linear-constraint violation

  // Budgets.
  int max_iterations = 100;    ///< per attempt (local solve)
  int max_evaluations = 0;     ///< over the whole solve, 0 = no limit
  int max_restarts = 100;      ///< random restarts after the first attempt from the seed
  double time_limit_s = 0.0;   ///< wall-clock limit of the whole solve, 0 = none (optional)
  std::uint64_t seed = 0;      ///< seed of the restart generator (std::mt19937_64)

  SolveMode mode = SolveMode::kSpeed;
  /// Priority levels: with kLexicographic, the attempts (restarts) solve level 0; the answer is
  /// then refined level by level, each in the solution set of the ones above (solver/
  /// level_refinement.h). Problems with one level solve exactly as with kWeighted.
  Priorities priorities = Priorities::kLexicographic;
  int max_refine_iterations = 50;  ///< per level below 0, in the refinement
  int num_solutions = 1;            ///< > 1: collect up to K distinct converged solutions
  double distinct_tolerance = 1e-3;  ///< solutions closer than this (|Δθ|∞, rad or m) are one

  // Local-solver knobs (each backend documents which it reads).
  double gradient_tolerance = 1e-12;  ///< stop an attempt when the projected gradient is below
  double step_tolerance = 1e-12;      ///< stop an attempt when the step is below (relative)
  /// Stall test (lm, ceres): an attempt that makes `stall_steps` accepted steps in a row each removing
  /// less than `stall_ratio` of the cost is at a local minimum with goals unmet and is given up
  /// (the driver restarts). Set stall_steps = 0 to let attempts crawl to the minimum (e.g. when
  /// warm-starting animation frames with preference terms and no restarts). When no attempt
  /// meets the goals, the driver finishes the best one with the stall test off (best effort).
  double stall_ratio = 0.05;
  int stall_steps = 3;
  bool dogleg = false;                ///< Ceres: dogleg instead of Levenberg–Marquardt
  double huber_loss = 0.0;            ///< Ceres: Huber loss scale on goal terms, 0 = none
};

}  // namespace ikopt
