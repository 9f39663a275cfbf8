// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The shared restart driver: seeds, modes, budgets, the success re-check, the SolveResult.
#include "solver/solver.h"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <random>
#include <typeinfo>

#include "objectives/collision_goal.h"
#include "skeleton/kinematics.h"
#include "solver/backends.h"
#include "solver/level_refinement.h"

namespace ikopt {

const char* SolveModeName(SolveMode mode) {
  switch (mode) {
    case SolveMode::kSpeed: return "speed";
    case SolveMode::kDistance: return "distance";
    case SolveMode::kBest: return "best";
  }
  return "unknown";
}

const char* PrioritiesName(Priorities priorities) {
  switch (priorities) {
    case Priorities::kLexicographic: return "lexicographic";
    case Priorities::kWeighted: return "weighted";
  }
  return "unknown";
}

bool ParsePriorities(const std::string& name, Priorities* out) {
  for (Priorities p : {Priorities::kLexicographic, Priorities::kWeighted}) {
    if (name == PrioritiesName(p)) {
      *out = p;
      return true;
    }
  }
  return false;
}

const char* SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kBestEffort: return "best-effort";
    case SolveStatus::kIterationLimit: return "iteration-limit";
    case SolveStatus::kTimeLimit: return "time-limit";
    case SolveStatus::kInvalidInput: return "invalid-input";
    case SolveStatus::kNumericalFailure: return "numerical-failure";
  }
  return "unknown";
}

namespace {

// Random start within the bounds; unbounded DOF draw around the seed (±π rad, ±1 m).
Eigen::VectorXd RandomStart(const ProblemEvaluator& ev, const Eigen::VectorXd& x_seed,
                            std::mt19937_64& rng) {
  Eigen::VectorXd x(ev.num_variables());
  for (int k = 0; k < x.size(); ++k) {
    const double span = ev.skeleton().dof_is_translation(ev.free_dofs()[k]) ? 1.0 : M_PI;
    double lo = ev.lower()[k], hi = ev.upper()[k];
    if (!std::isfinite(lo)) lo = std::isfinite(hi) ? std::min(hi, x_seed[k]) - span : x_seed[k] - span;
    if (!std::isfinite(hi)) hi = std::max(lo, x_seed[k]) + span;
    // uniform_real_distribution is implementation-defined; build it from raw bits instead so
    // results are identical across standard libraries.
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    x[k] = lo + u * (hi - lo);
  }
  return x;
}

// SolveResult::collision: the closest pair over the problem's collision goals at r.q. The pair
// count is summed over every collision goal, whichever goal (if any) reports the closest pair.
// Terms are recognised by typeid (CollisionGoal is final, so this equals the dynamic_cast it
// replaces at the cost of a type_info comparison per term); the Kinematics is built only when a
// collision goal exists.
void ReportCollision(const Problem& problem, SolveResult* r) {
  std::optional<Kinematics> kin;
  int num_pairs = 0;
  for (const Term& t : problem.terms()) {
    const Objective& objective = *t.objective;
    if (typeid(objective) != typeid(CollisionGoal)) continue;
    const auto& goal = static_cast<const CollisionGoal&>(objective);
    if (!kin) {
      if (r->q.size() != problem.skeleton().num_dofs() || !r->q.allFinite()) return;
      kin.emplace(problem.skeleton());
      kin->Update(r->q);
    }
    const CollisionSummary s = goal.Closest(*kin);
    num_pairs += s.num_pairs;
    if (s.pair >= 0 && (!r->collision || s.distance < r->collision->distance)) {
      CollisionReport c;
      c.term = t.name;
      c.a = s.a;
      c.b = s.b;
      c.distance = s.distance;
      c.p_WA = s.p_WA;
      c.p_WB = s.p_WB;
      c.margin = goal.options().margin;
      r->collision = c;
    }
  }
  if (r->collision) r->collision->num_pairs = num_pairs;
}

bool Constrained(const Problem& p) {
  if (!p.linear_constraints().empty()) return true;
  for (const Term& t : p.terms()) {
    if (t.hard) return true;
  }
  return false;
}

}  // namespace

Solver::Solver(std::unique_ptr<LocalSolver> local) : local_(std::move(local)) {}

std::string Solver::name() const { return is_default_ ? "default" : local_->name(); }

SolveResult Solver::Solve(const Problem& problem, const SolverOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  SolveResult result;
  auto finish = [&](SolveResult&& r) {
    if (r.status != SolveStatus::kInvalidInput) ReportCollision(problem, &r);
    r.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return std::move(r);
  };
  try {
    ProblemEvaluator ev(problem, options);
    result.q = problem.seed();
    if (!ev.error().empty()) {
      result.status = SolveStatus::kInvalidInput;
      result.message = ev.error();
      return finish(std::move(result));
    }
    LocalSolver* ls = local_.get();
    if (is_default_ && fallback_ && Constrained(problem)) ls = fallback_.get();
    if (const std::string why = ls->Unsupported(ev); !why.empty()) {
      result.status = SolveStatus::kInvalidInput;
      result.message = why;
      return finish(std::move(result));
    }
    std::string notes;
    const Eigen::VectorXd x_raw = ev.Reduce(problem.seed());
    const Eigen::VectorXd x_seed = x_raw.cwiseMax(ev.lower()).cwiseMin(ev.upper());
    if (x_seed != x_raw) notes = "seed was outside the bounds and was projected onto them; ";

    // Priority levels: the attempts solve level 0 alone (every backend sees only its rows);
    // the chosen answer is refined on the levels below afterwards (solver/level_refinement.h).
    const int num_levels = ev.num_levels();
    const int judged = num_levels > 1 ? 1 : -1;
    if (num_levels > 1) ev.set_active_levels(1);
    ls->Prepare(ev);
    std::mt19937_64 rng(options.seed);
    LocalBudget budget;
    budget.max_iterations = options.max_iterations;
    if (options.time_limit_s > 0.0) {
      budget.deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(options.time_limit_s));
    }

    struct Candidate {
      Eigen::VectorXd q;
      double cost = std::numeric_limits<double>::infinity();
      LocalOutcome::Stop stop = LocalOutcome::Stop::kNumerical;
      std::string message;
    };
    Candidate best_any;            // lowest cost over all attempts (for best-effort)
    std::vector<Candidate> solved;  // distinct feasible solutions, in order found
    bool time_up = false, out_of_evals = false;
    int numerical = 0, attempts = 0;
    LocalOutcome::Stop last_stop = LocalOutcome::Stop::kStationary;
    SolveResult probe;
    for (int a = 0; a <= options.max_restarts; ++a) {
      if (budget.TimeUp() && a > 0) {
        time_up = true;
        break;
      }
      if (options.max_evaluations > 0) {
        const int left = options.max_evaluations - ev.evaluations();
        if (left <= 0) {
          out_of_evals = true;
          break;
        }
        budget.max_evaluations = left;
      }
      const Eigen::VectorXd x0 = a == 0 ? x_seed : RandomStart(ev, x_seed, rng);
      LocalOutcome out = ls->Minimize(ev, x0, budget);
      ++attempts;
      result.iterations += out.iterations;
      last_stop = out.stop;
      if (out.stop == LocalOutcome::Stop::kNumerical || out.x.size() != ev.num_variables() ||
          !out.x.allFinite()) {
        ++numerical;
        if (best_any.message.empty()) best_any.message = out.message;
        continue;
      }
      Candidate c;
      c.q = ev.Full(out.x);
      c.stop = out.stop;
      c.message = out.message;
      const bool feasible = ev.Feasible(c.q, &probe, judged);
      c.cost = probe.levels.front().cost;
      if (!(c.cost >= best_any.cost)) best_any = c;
      if (feasible) {
        bool distinct = true;
        for (const Candidate& s : solved) {
          if ((s.q - c.q).cwiseAbs().maxCoeff() < options.distinct_tolerance) distinct = false;
        }
        if (distinct) solved.push_back(c);
        if (options.mode == SolveMode::kSpeed &&
            static_cast<int>(solved.size()) >= options.num_solutions) {
          break;
        }
      }
      if (out.stop == LocalOutcome::Stop::kTime) {
        time_up = true;
        break;
      }
    }
    // Best effort, polished: the stall test gives attempts up early so that restarts can look
    // elsewhere; when none met the goals, finish the best one into its minimum (the closest
    // pose, e.g. the arm stretched toward an unreachable target) with the stall test off.
    if (solved.empty() && best_any.q.size() > 0 && !time_up && options.stall_steps > 0 &&
        best_any.stop == LocalOutcome::Stop::kStationary &&
        (options.max_evaluations == 0 || ev.evaluations() < options.max_evaluations)) {
      SolverOptions polish = options;
      polish.stall_steps = 0;
      ev.set_options(polish);
      if (options.max_evaluations > 0) {
        budget.max_evaluations = options.max_evaluations - ev.evaluations();
      }
      LocalOutcome out = ls->Minimize(ev, ev.Reduce(best_any.q), budget);
      ev.set_options(options);
      result.iterations += out.iterations;
      if (out.stop != LocalOutcome::Stop::kNumerical && out.x.allFinite()) {
        Candidate c;
        c.q = ev.Full(out.x);
        c.stop = LocalOutcome::Stop::kStationary;  // the attempts already ended stationary
        const bool feasible = ev.Feasible(c.q, &probe, judged);
        c.cost = probe.levels.front().cost;
        if (feasible) {
          solved.push_back(c);
        } else if (c.cost <= best_any.cost) {
          best_any = c;
        }
        if (out.stop == LocalOutcome::Stop::kTime) time_up = true;
      }
    }
    result.restarts = std::max(0, attempts - 1);

    if (!solved.empty()) {
      size_t pick = 0;
      const Eigen::VectorXd& q_seed = problem.seed();
      for (size_t i = 1; i < solved.size(); ++i) {
        if (options.mode == SolveMode::kDistance &&
            (solved[i].q - q_seed).norm() < (solved[pick].q - q_seed).norm()) {
          pick = i;
        }
        if (options.mode == SolveMode::kBest && solved[i].cost < solved[pick].cost) pick = i;
      }
      if (options.mode == SolveMode::kDistance) {
        std::stable_sort(solved.begin(), solved.end(), [&](const Candidate& x, const Candidate& y) {
          return (x.q - q_seed).norm() < (y.q - q_seed).norm();
        });
        pick = 0;
      } else if (options.mode == SolveMode::kBest) {
        std::stable_sort(solved.begin(), solved.end(),
                         [](const Candidate& x, const Candidate& y) { return x.cost < y.cost; });
        pick = 0;
      }
      result.q = solved[pick].q;
      result.status = SolveStatus::kConverged;
      for (size_t i = 0; i < solved.size() && static_cast<int>(i) < options.num_solutions; ++i) {
        result.solutions.push_back(solved[i].q);
      }
      result.message = notes + "converged after " + std::to_string(attempts) + " attempt(s)";
    } else if (best_any.q.size() == 0) {
      result.q = problem.seed();
      result.status = time_up ? SolveStatus::kTimeLimit : SolveStatus::kNumericalFailure;
      result.message = notes + (time_up ? "time limit before any attempt finished"
                                        : "every attempt failed numerically: " + best_any.message);
      if (numerical == 0 && !time_up) {
        result.status = SolveStatus::kIterationLimit;
        result.message = notes + "no attempt could run within the budget";
      }
      result.q = ev.Full(x_seed);
    } else {
      result.q = best_any.q;
      if (time_up) {
        result.status = SolveStatus::kTimeLimit;
        result.message = notes + "time limit reached; closest pose found returned";
      } else if (best_any.stop == LocalOutcome::Stop::kIterations || out_of_evals ||
                 (last_stop == LocalOutcome::Stop::kIterations &&
                  best_any.stop != LocalOutcome::Stop::kStationary)) {
        result.status = SolveStatus::kIterationLimit;
        result.message = notes + "iteration/evaluation budget used up before the goals were met";
      } else {
        result.status = SolveStatus::kBestEffort;
        result.message = notes + "goals not met after " + std::to_string(attempts) +
                         " attempt(s) (unreachable or conflicting): closest pose found";
      }
      if (!best_any.message.empty()) result.message += " [" + best_any.message + "]";
    }
    std::vector<int> level_iterations(num_levels, 0);
    std::vector<bool> level_stationary(num_levels, true);
    level_iterations[0] = result.iterations;
    bool reported = false;  // result holds Report(result.q)
    if (num_levels > 1) {
      ev.set_active_levels(num_levels);
      const bool have_point = result.status == SolveStatus::kConverged ||
                              result.status == SolveStatus::kBestEffort ||
                              result.status == SolveStatus::kIterationLimit;
      if (have_point) {
        const Eigen::VectorXd q_level0 = result.q;
        // Converged: level 0 (with the hard terms and constraints) holds at q_level0.
        const bool level0_feasible = result.status == SolveStatus::kConverged;
        const LevelRefinement ref = RefineLevels(ev, ev.Reduce(result.q), budget);
        result.q = ev.Full(ref.x);
        ev.Report(result.q, &result);
        reported = true;
        // The refinement holds the levels above by construction; should it ever fail to (a
        // restoration that could not converge), the level-0 answer stands unrefined.
        if (level0_feasible && !ev.Satisfies(result.q, result, 1)) {
          result.q = q_level0;
          reported = false;
          result.message += "; the refinement of the lower levels was undone (it lost level 0)";
        }
        for (int l = 1; l < num_levels; ++l) {
          level_iterations[l] = ref.iterations[l];
          level_stationary[l] = ref.stationary[l];
          result.iterations += ref.iterations[l];
        }
        if (ref.time_up && result.status == SolveStatus::kConverged) {
          result.message += "; time limit during the refinement of the lower levels";
        }
      } else {
        std::fill(level_stationary.begin() + 1, level_stationary.end(), false);
      }
    }
    result.evaluations = ev.evaluations();
    if (!reported) ev.Report(result.q, &result);
    for (int l = 0; l < num_levels; ++l) {
      LevelReport& lr = result.levels[l];
      lr.iterations = level_iterations[l];
      if (!lr.has_goals) lr.converged = level_stationary[l];
    }
    if (result.status == SolveStatus::kConverged) {
      for (int l = 1; l < num_levels; ++l) {
        if (result.levels[l].has_goals && !result.levels[l].converged) {
          result.status = SolveStatus::kBestEffort;
          result.message += "; the goals of level " + std::to_string(result.levels[l].level) +
                            " are not all met (best within the levels above)";
          break;
        }
      }
    }
    if (result.status == SolveStatus::kConverged) {
      result.solutions.front() = result.q;
    }
    return finish(std::move(result));
  } catch (const std::exception& e) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = std::string("internal error: ") + e.what();
  } catch (...) {
    result.status = SolveStatus::kNumericalFailure;
    result.message = "internal error (unknown exception)";
  }
  if (result.q.size() != problem.skeleton().num_dofs()) result.q = problem.seed();
  return finish(std::move(result));
}

std::unique_ptr<Solver> MakeSolver(const std::string& name) {
  if (name == "default") {
    auto s = std::make_unique<Solver>(MakeLocalSolver("lm"));
    s->fallback_ = MakeLocalSolver("nlopt");
    s->is_default_ = true;
    return s;
  }
  auto local = MakeLocalSolver(name);
  if (!local) return nullptr;
  return std::make_unique<Solver>(std::move(local));
}

std::vector<std::string> SolverNames() {
  std::vector<std::string> names = {"default"};
  for (const std::string& n : LocalSolverNames()) names.push_back(n);
  return names;
}

}  // namespace ikopt
