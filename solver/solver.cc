// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The shared restart driver: seeds, modes, budgets, the success re-check, the SolveResult.
#include "solver/solver.h"

#include <chrono>
#include <cmath>
#include <charconv>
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
void RandomStart(const ProblemEvaluator& ev, const Eigen::VectorXd& x_seed, std::mt19937_64& rng,
                 Eigen::VectorXd* out) {
  Eigen::VectorXd& x = *out;
  x.resize(ev.num_variables());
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
}

// Appends the decimal digits of n (std::to_string's text) without a heap allocation.
void AppendInt(std::string* s, int n) {
  char buf[16];
  const std::to_chars_result end = std::to_chars(buf, buf + sizeof buf, n);
  s->append(buf, static_cast<size_t>(end.ptr - buf));
}

// SolveResult::collision: the closest pair over the problem's collision goals at r.q. The pair
// count is summed over every collision goal, whichever goal (if any) reports the closest pair.
// Terms are recognised by typeid (CollisionGoal is final, so this equals the dynamic_cast it
// replaces at the cost of a type_info comparison per term); the Kinematics is built only when a
// collision goal exists.
void ReportCollision(const Problem& problem, SolveResult* r) {
  // Most problems have no collision goal: found out before the workspace is set up.
  const std::vector<Term>& terms = problem.terms();
  size_t first = 0;
  while (first < terms.size() && typeid(*terms[first].objective) != typeid(CollisionGoal)) {
    ++first;
  }
  if (first == terms.size()) return;
  std::optional<Kinematics> kin;
  int num_pairs = 0;
  for (size_t i = first; i < terms.size(); ++i) {
    const Term& t = terms[i];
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

// An attempt whose point cannot be used: a numerical failure or a non-finite / missized x.
bool Unusable(const LocalOutcome& lo, const ProblemEvaluator& ev) {
  return lo.stop == LocalOutcome::Stop::kNumerical || lo.x.size() != ev.num_variables() ||
         !lo.x.allFinite();
}

// With SolverOptions::max_evaluations set, gives the next attempt the evaluations left; false
// when none are.
bool LimitEvaluations(const SolverOptions& options, const ProblemEvaluator& ev,
                      LocalBudget* budget) {
  if (options.max_evaluations <= 0) return true;
  const int left = options.max_evaluations - ev.evaluations();
  if (left <= 0) return false;
  budget->max_evaluations = left;
  return true;
}

// Moves a report made at the answer (a feasibility check's) into the result.
void TakeReport(SolveResult* report, SolveResult* result) {
  result->terms.swap(report->terms);
  result->levels.swap(report->levels);
  result->cost = report->cost;
  result->max_constraint_violation = report->max_constraint_violation;
}

// A result without a report (invalid input, an internal error): no term, level or solution.
void ClearReports(SolveResult* r) {
  r->terms.clear();
  r->levels.clear();
  r->solutions.clear();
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
  SolveResult result;
  Solve(problem, options, &result);
  return result;
}

void Solver::Solve(const Problem& problem, const SolverOptions& options, SolveResult* out) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  SolveResult& result = *out;
  // Every field is written below; the vectors of reports keep their elements (and so their
  // storage) because Report() overwrites them in place.
  result.status = SolveStatus::kInvalidInput;
  result.message.clear();
  result.cost = 0.0;
  result.max_constraint_violation = 0.0;
  result.iterations = result.evaluations = result.restarts = 0;
  result.time_s = 0.0;
  result.collision.reset();
  bool reported = false;  // result.terms / levels hold a Report
  try {
    SolveImpl(problem, options, t0, &result);
    reported = true;
  } catch (const std::exception& e) {
    result.status = SolveStatus::kNumericalFailure;
    result.message.assign("internal error: ").append(e.what());
  } catch (...) {
    result.status = SolveStatus::kNumericalFailure;
    result.message.assign("internal error (unknown exception)");
  }
  if (!reported) {
    ClearReports(&result);
    if (result.q.size() != problem.skeleton().num_dofs()) result.q = problem.seed();
  }
  if (result.status != SolveStatus::kInvalidInput) ReportCollision(problem, &result);
  result.time_s = std::chrono::duration<double>(Clock::now() - t0).count();
}

// The body of Solve: on return, result holds the answer and (unless invalid input, where
// terms, levels and solutions are emptied here) a Report() of it.
void Solver::SolveImpl(const Problem& problem, const SolverOptions& options,
                       std::chrono::steady_clock::time_point t0, SolveResult* out) {
  using Clock = std::chrono::steady_clock;
  SolveResult& result = *out;
  if (ev_ && ev_->CanReset(problem)) {
    ev_->Reset(problem, options);
  } else {
    ev_ = std::make_unique<ProblemEvaluator>(problem, options);
  }
  ProblemEvaluator& ev = *ev_;
  result.q = problem.seed();
  auto invalid = [&](const std::string& why) {
    result.status = SolveStatus::kInvalidInput;
    result.message = why;
    ClearReports(&result);
  };
  if (!ev.error().empty()) return invalid(ev.error());
  LocalSolver* ls = local_.get();
  if (is_default_ && fallback_ && Constrained(problem)) ls = fallback_.get();
  if (const std::string why = ls->Unsupported(ev); !why.empty()) return invalid(why);
  std::string& notes = notes_;
  notes.clear();
  ev.ReduceInto(problem.seed(), &x_raw_);
  x_seed_ = x_raw_.cwiseMax(ev.lower()).cwiseMin(ev.upper());
  const Eigen::VectorXd& x_seed = x_seed_;
  if (x_seed != x_raw_) notes = "seed was outside the bounds and was projected onto them; ";

  // Priority levels: the attempts solve level 0 alone (every backend sees only its rows);
  // the chosen answer is refined on the levels below afterwards (solver/level_refinement.h).
  const int num_levels = ev.num_levels();
  const int judged = num_levels > 1 ? 1 : -1;
  if (num_levels > 1) ev.set_active_levels(1);
  ls->Prepare(ev);
  // The restart generator, seeded on first use: seeding a mt19937_64 fills its 312-word state
  // (~2.5k instructions), more than a solve at the goal costs otherwise. Same sequence as
  // seeding it here.
  bool rng_seeded = false;
  auto rng = [&]() -> std::mt19937_64& {
    if (!rng_seeded) {
      rng_.seed(options.seed);
      rng_seeded = true;
    }
    return rng_;
  };
  LocalBudget budget;
  budget.max_iterations = options.max_iterations;
  if (options.time_limit_s > 0.0) {
    budget.deadline = t0 + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(options.time_limit_s));
  }

  // best_any: lowest cost over all attempts (for best-effort); solved_[0, num_solved): the
  // distinct feasible solutions, in the order found.
  Candidate& best_any = best_any_;
  bool have_best = false;  // best_any.q holds a point
  best_any.cost = std::numeric_limits<double>::infinity();
  best_any.stop = LocalOutcome::Stop::kNumerical;
  best_any.message.clear();
  Candidate& c = candidate_;
  bool have_probe = false;  // probe_ holds Report(c.q)
  int num_solved = 0;
  auto keep_solved = [&](const Candidate& s) {
    if (static_cast<int>(solved_.size()) <= num_solved) solved_.emplace_back();
    solved_[num_solved++] = s;
  };
  bool time_up = false, out_of_evals = false;
  int numerical = 0, attempts = 0;
  LocalOutcome::Stop last_stop = LocalOutcome::Stop::kStationary;
  LocalOutcome& lo = outcome_;
  for (int a = 0; a <= options.max_restarts; ++a) {
    if (budget.TimeUp() && a > 0) {
      time_up = true;
      break;
    }
    if (!LimitEvaluations(options, ev, &budget)) {
      out_of_evals = true;
      break;
    }
    if (a > 0) RandomStart(ev, x_seed, rng(), &x0_);
    ls->MinimizeInto(ev, a == 0 ? x_seed : x0_, budget, &lo);
    ++attempts;
    result.iterations += lo.iterations;
    last_stop = lo.stop;
    if (Unusable(lo, ev)) {
      ++numerical;
      if (best_any.message.empty()) best_any.message = lo.message;
      continue;
    }
    ev.FullInto(lo.x, &c.q);
    c.stop = lo.stop;
    c.message = lo.message;
    const bool feasible = ev.Feasible(c.q, &probe_, judged);
    have_probe = true;
    c.cost = probe_.levels.front().cost;
    // best_any serves only while nothing is solved: a feasible candidate is kept in solved_
    // instead (the copy of q and the message was ~0.1k instructions of a solve at the goal).
    if (!feasible && !(c.cost >= best_any.cost)) {
      best_any = c;
      have_best = best_any.q.size() > 0;
    }
    if (feasible) {
      bool distinct = true;
      for (int i = 0; i < num_solved; ++i) {
        if ((solved_[i].q - c.q).cwiseAbs().maxCoeff() < options.distinct_tolerance) {
          distinct = false;
        }
      }
      if (distinct) keep_solved(c);
      if (options.mode == SolveMode::kSpeed && num_solved >= options.num_solutions) break;
    }
    if (lo.stop == LocalOutcome::Stop::kTime) {
      time_up = true;
      break;
    }
  }
  // Best effort, polished: the stall test gives attempts up early so that restarts can look
  // elsewhere; when none met the goals, finish the best one into its minimum (the closest
  // pose, e.g. the arm stretched toward an unreachable target) with the stall test off.
  if (num_solved == 0 && have_best && !time_up && options.stall_steps > 0 &&
      best_any.stop == LocalOutcome::Stop::kStationary &&
      (options.max_evaluations == 0 || ev.evaluations() < options.max_evaluations)) {
    polish_ = options;
    polish_.stall_steps = 0;
    ev.set_options(polish_);
    if (options.max_evaluations > 0) {
      budget.max_evaluations = options.max_evaluations - ev.evaluations();
    }
    ev.ReduceInto(best_any.q, &x0_);
    ls->MinimizeInto(ev, x0_, budget, &lo);
    ev.set_options(options);
    result.iterations += lo.iterations;
    if (lo.stop != LocalOutcome::Stop::kNumerical && lo.x.allFinite()) {
      ev.FullInto(lo.x, &c.q);
      c.stop = LocalOutcome::Stop::kStationary;  // the attempts already ended stationary
      c.message.clear();
      const bool feasible = ev.Feasible(c.q, &probe_, judged);
      have_probe = true;
      c.cost = probe_.levels.front().cost;
      if (feasible) {
        keep_solved(c);
      } else if (c.cost <= best_any.cost) {
        best_any = c;
      }
      if (lo.stop == LocalOutcome::Stop::kTime) time_up = true;
    }
  }
  result.restarts = std::max(0, attempts - 1);

  if (num_solved > 0) {
    // The mode's order, stable (insertion sort over indices: no allocation, a handful of
    // solutions): speed keeps the order found; distance sorts by |q − seed|, best by cost.
    const Eigen::VectorXd& q_seed = problem.seed();
    order_.resize(num_solved);
    for (int i = 0; i < num_solved; ++i) order_[i] = i;
    auto before = [&](int x, int y) {
      if (options.mode == SolveMode::kDistance) {
        return (solved_[x].q - q_seed).norm() < (solved_[y].q - q_seed).norm();
      }
      if (options.mode == SolveMode::kBest) return solved_[x].cost < solved_[y].cost;
      return false;
    };
    for (int i = 1; i < num_solved; ++i) {
      const int v = order_[i];
      int j = i;
      for (; j > 0 && before(v, order_[j - 1]); --j) order_[j] = order_[j - 1];
      order_[j] = v;
    }
    result.q = solved_[order_[0]].q;
    result.status = SolveStatus::kConverged;
    const int kept = std::min(num_solved, options.num_solutions);
    result.solutions.resize(kept);
    for (int i = 0; i < kept; ++i) result.solutions[i] = solved_[order_[i]].q;
    if (notes.empty() && attempts == 1) {
      // The common case as one string: its three appends were ~0.15k instructions of a solve
      // at the goal (callgrind).
      result.message.assign("converged after 1 attempt(s)");
    } else {
      result.message.assign(notes).append("converged after ");
      AppendInt(&result.message, attempts);
      result.message.append(" attempt(s)");
    }
  } else {
    result.solutions.clear();
    if (!have_best) {
      result.status = time_up ? SolveStatus::kTimeLimit : SolveStatus::kNumericalFailure;
      result.message.assign(notes).append(time_up ? "time limit before any attempt finished"
                                                  : "every attempt failed numerically: ");
      if (!time_up) result.message.append(best_any.message);
      if (numerical == 0 && !time_up) {
        result.status = SolveStatus::kIterationLimit;
        result.message.assign(notes).append("no attempt could run within the budget");
      }
      ev.FullInto(x_seed, &result.q);
    } else {
      result.q = best_any.q;
      if (time_up) {
        result.status = SolveStatus::kTimeLimit;
        result.message.assign(notes).append("time limit reached; closest pose found returned");
      } else if (best_any.stop == LocalOutcome::Stop::kIterations || out_of_evals ||
                 (last_stop == LocalOutcome::Stop::kIterations &&
                  best_any.stop != LocalOutcome::Stop::kStationary)) {
        result.status = SolveStatus::kIterationLimit;
        result.message.assign(notes).append(
            "iteration/evaluation budget used up before the goals were met");
      } else {
        result.status = SolveStatus::kBestEffort;
        result.message.assign(notes).append("goals not met after ");
        AppendInt(&result.message, attempts);
        result.message.append(" attempt(s) (unreachable or conflicting): closest pose found");
      }
      if (!best_any.message.empty()) result.message.append(" [").append(best_any.message).append("]");
    }
  }
  std::vector<int>& level_iterations = level_iterations_;
  std::vector<char>& level_stationary = level_stationary_;
  level_iterations.assign(num_levels, 0);
  level_stationary.assign(num_levels, 1);
  level_iterations[0] = result.iterations;
  bool reported = false;  // result holds Report(result.q)
  if (num_levels > 1) {
    ev.set_active_levels(num_levels);
    const bool have_point = result.status == SolveStatus::kConverged ||
                            result.status == SolveStatus::kBestEffort ||
                            result.status == SolveStatus::kIterationLimit;
    if (have_point) {
      Eigen::VectorXd& q_level0 = q_level0_;
      q_level0 = result.q;
      // Converged: level 0 (with the hard terms and constraints) holds at q_level0.
      const bool level0_feasible = result.status == SolveStatus::kConverged;
      ev.ReduceInto(result.q, &x_refine_);
      LevelRefinement& ref = refined_;
      RefineLevels(ev, x_refine_, budget, &refine_ws_, &ref);
      ev.FullInto(ref.x, &result.q);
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
      // Restarts per level: a lower level's goals (e.g. a collision goal at level 1) that the
      // refinement of this level-0 solution could not meet may be met from another one (another
      // branch of the inverse kinematics). While restarts and time are left, solve level 0 from
      // further random starts and refine each; the first refined answer that meets the goals of
      // every level is taken. None: the answer above stands.
      if (level0_feasible && reported && !ref.time_up && !ev.Satisfies(result.q, result)) {
        int more = 0;
        for (; attempts <= options.max_restarts; ++attempts) {
          if (budget.TimeUp() || !LimitEvaluations(options, ev, &budget)) break;
          ++more;
          ev.set_active_levels(1);
          RandomStart(ev, x_seed, rng(), &x0_);
          ls->MinimizeInto(ev, x0_, budget, &lo);
          result.iterations += lo.iterations;
          level_iterations[0] += lo.iterations;
          if (Unusable(lo, ev)) {
            ev.set_active_levels(num_levels);
            continue;
          }
          ev.FullInto(lo.x, &c.q);
          const bool feasible = ev.Feasible(c.q, &probe_, judged);
          ev.set_active_levels(num_levels);
          if (!feasible) continue;
          ev.ReduceInto(c.q, &x_refine_);
          LevelRefinement& again = refined_;  // the first refinement's report is read already
          RefineLevels(ev, x_refine_, budget, &refine_ws_, &again);
          ev.FullInto(again.x, &c.q);
          for (int l = 1; l < num_levels; ++l) result.iterations += again.iterations[l];
          if (!ev.Feasible(c.q, &probe_)) continue;
          result.q = c.q;
          TakeReport(&probe_, &result);
          for (int l = 1; l < num_levels; ++l) {
            level_iterations[l] = again.iterations[l];
            level_stationary[l] = again.stationary[l];
          }
          result.message += "; every level's goals met after ";
          AppendInt(&result.message, more);
          result.message.append(" more attempt(s)");
          ++attempts;
          break;
        }
        result.restarts = std::max(0, attempts - 1);
      }
    } else {
      std::fill(level_stationary.begin() + 1, level_stationary.end(), 0);
    }
  }
  result.evaluations = ev.evaluations();
  if (!reported) {
    // probe_ holds Report(c.q) once a feasibility check ran; the answer is usually that point
    // (speed mode stops at the first solution): take its report instead of making it again.
    if (have_probe && SameBits(c.q, result.q)) {
      TakeReport(&probe_, &result);
    } else {
      ev.Report(result.q, &result);
    }
  }
  for (int l = 0; l < num_levels; ++l) {
    LevelReport& lr = result.levels[l];
    lr.iterations = level_iterations[l];
    if (!lr.has_goals) lr.converged = level_stationary[l] != 0;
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
  // The refinement of the lower levels moved the answer (one level: solutions[0] is it).
  if (result.status == SolveStatus::kConverged && num_levels > 1) {
    result.solutions.front() = result.q;
  }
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
