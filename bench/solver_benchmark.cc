// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Solver micro-benchmarks on Panda pose goals (panda_link8, 7 arm joints; the finger slide is
// locked, as in the TRAC-IK protocol which solves the chain only):
//   BM_Solve/near/<solver>   seed = a random configuration q_s within the limits, target =
//                            FK(q_s + δ), δ uniform in ±0.1 rad per joint (projected onto the
//                            limits): the tracking / warm-start case;
//   BM_Solve/mid/<solver>    seed = the mid-limit configuration, target = FK of a random
//                            configuration: the TRAC-IK protocol case (restarts included);
//   BM_Solve/at/<solver>     seed already meets the goal (target = FK(seed)): the fixed cost of
//                            a Solve call (driver + backend set-up + one evaluation);
//   BM_AttemptOverhead/<solver>  Prepare() once, then Minimize() from a start point that meets
//                            the goal: the fixed cost of one attempt of the backend;
//   BM_Evaluate/<jacobian|residual>  one ProblemEvaluator::Evaluate (forward kinematics over
//                            the active segments + the pose goal; with its Jacobian or without)
//                            at the near set's 256 seeds in turn: the unit of the time-based
//                            overhead factor (scripts/overhead-time);
//   BM_Attempt/<set>/<lm|ceres|tiny>  one local attempt from the seed, no restarts, no driver:
//                            LocalSolver::Prepare + Minimize for lm and ceres, and, as a
//                            measured experiment only, ceres::TinySolver (dense LM with no
//                            bounds: `bounds_violated` counts answers outside the limits —
//                            that is why ikopt does not ship it).
// 256 problems per set are prepared before the timed loop and cycled through; `success_rate`
// is the fraction of solves that converged (goals within 1e-5 m / 1e-5 rad and within the
// limits; for BM_Attempt judged after the loop on the first pass over the problems).
//
// Run: solver_benchmark --benchmark_min_time=0.5
//      solver_benchmark --iterations=2560   (every benchmark runs exactly that many times, once:
//      whole passes over the 256 problems, for instruction counts that do not depend on how
//      many partial passes the timing runs made; scripts/profile-solve uses it)
#include <benchmark/benchmark.h>
#include <ceres/tiny_solver.h>

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/allocation_counter.h"
#include "io/urdf_loader.h"
#include "objectives/pose_goal.h"
#include "solver/backends.h"
#include "solver/problem_evaluator.h"
#include "solver/solver.h"

#ifndef IKOPT_MODELS_DIR
#error "IKOPT_MODELS_DIR (the shared models folder) must be defined by the build"
#endif

namespace ikopt {
namespace {

constexpr int kProblems = 256;

enum class Set { kNear, kMid, kAt };

std::shared_ptr<const Skeleton> Panda() {
  static const std::shared_ptr<const Skeleton> sk = [] {
    auto loaded = LoadUrdfFile(std::string(IKOPT_MODELS_DIR) + "/panda/panda.urdf");
    if (!loaded.ok()) {
      std::fprintf(stderr, "%s\n", loaded.error().c_str());
      std::exit(1);
    }
    return std::make_shared<const Skeleton>(std::move(loaded).value());
  }();
  return sk;
}

Eigen::VectorXd Uniform(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                        std::mt19937_64& rng) {
  Eigen::VectorXd q(lo.size());
  for (int i = 0; i < q.size(); ++i) {
    q[i] = lo[i] + (hi[i] - lo[i]) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  }
  return q;
}

const std::vector<Problem>& Problems(Set set) {
  static std::vector<Problem> sets[3];
  std::vector<Problem>& out = sets[static_cast<int>(set)];
  if (!out.empty()) return out;
  auto sk = Panda();
  const FrameId tip = sk->GetFrame("panda_link8");
  Kinematics kin(*sk);
  std::mt19937_64 rng(20240611 + static_cast<int>(set));
  for (int i = 0; i < kProblems; ++i) {
    Problem p(sk);
    p.bounds().Lock(*sk, "panda_finger_joint1", p.seed()[sk->GetDof("panda_finger_joint1")]);
    const Eigen::VectorXd& lo = p.bounds().lower();
    const Eigen::VectorXd& hi = p.bounds().upper();
    Eigen::VectorXd q_target = Uniform(lo, hi, rng);
    if (set == Set::kNear) {
      const Eigen::VectorXd q_seed = q_target;
      const Eigen::VectorXd delta = Uniform(Eigen::VectorXd::Constant(lo.size(), -0.1),
                                            Eigen::VectorXd::Constant(lo.size(), 0.1), rng);
      q_target = p.bounds().Project(q_seed + delta);
      p.set_seed(q_seed);
    } else if (set == Set::kAt) {
      p.set_seed(q_target);
    }
    kin.Update(q_target);
    p.AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
    out.push_back(std::move(p));
  }
  return out;
}

// reuse: Solver::Solve(problem, options, &result) into one SolveResult (BM_SolveInto), else the
// by-value Solve (a fresh SolveResult per call). `allocs`: heap allocations per solve.
void BM_Solve(benchmark::State& state, Set set, const std::string& solver_name,
              bool reuse = false) {
  const std::vector<Problem>& problems = Problems(set);
  auto solver = MakeSolver(solver_name);
  const SolverOptions options;
  size_t i = 0;
  int64_t solved = 0, solves = 0, restarts = 0, evaluations = 0;
  SolveResult r;
  if (reuse) {  // one pass sizes the buffers (the steady state starts after it)
    for (const Problem& p : problems) solver->Solve(p, options, &r);
  }
  const int64_t allocations_before = AllocationCount();
  for (auto _ : state) {
    if (reuse) {
      solver->Solve(problems[i], options, &r);
    } else {
      r = solver->Solve(problems[i], options);
    }
    benchmark::DoNotOptimize(r.q.data());
    solved += r.converged();
    restarts += r.restarts;
    evaluations += r.evaluations;
    ++solves;
    i = (i + 1) % problems.size();
  }
  state.counters["success_rate"] = static_cast<double>(solved) / static_cast<double>(solves);
  state.counters["restarts"] = static_cast<double>(restarts) / static_cast<double>(solves);
  state.counters["evaluations"] =
      static_cast<double>(evaluations) / static_cast<double>(solves);
  state.counters["allocs"] =
      static_cast<double>(AllocationCount() - allocations_before) / static_cast<double>(solves);
}

// One evaluation of the first near problem, at the 256 near seeds in turn (a new θ each time,
// so the evaluator never skips its forward-kinematics pass), with or without the Jacobian.
void BM_Evaluate(benchmark::State& state, bool jacobian) {
  const std::vector<Problem>& problems = Problems(Set::kNear);
  const SolverOptions options;
  ProblemEvaluator ev(problems.front(), options);
  std::vector<Eigen::VectorXd> xs;
  for (const Problem& p : problems) xs.push_back(ev.Reduce(p.seed()));
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  size_t i = 0;
  int64_t finite = 0, n = 0;
  for (auto _ : state) {
    finite += ev.Evaluate(xs[i], &r, jacobian ? &J : nullptr);
    benchmark::DoNotOptimize(r.data());
    ++n;
    i = (i + 1) % xs.size();
  }
  state.counters["finite"] = static_cast<double>(finite) / static_cast<double>(n);
}

// ceres::TinySolver over the same stacked residual (fixed 6 × 7: its best case). No bounds.
struct TinyPose {
  using Scalar = double;
  enum { NUM_RESIDUALS = 6, NUM_PARAMETERS = 7 };
  ProblemEvaluator* ev;
  mutable Eigen::VectorXd r;
  mutable Eigen::MatrixXd J;
  bool operator()(const double* x, double* residuals, double* jacobian) const {
    if (!ev->Evaluate(Eigen::Map<const Eigen::VectorXd>(x, NUM_PARAMETERS), &r,
                      jacobian ? &J : nullptr)) {
      return false;
    }
    Eigen::Map<Eigen::Matrix<double, 6, 1>> r_out(residuals);
    r_out = r;
    if (jacobian) {
      Eigen::Map<Eigen::Matrix<double, 6, 7>> J_out(jacobian);  // column-major, as TinySolver
      J_out = J;
    }
    return true;
  }
};

void BM_Attempt(benchmark::State& state, Set set, const std::string& backend) {
  const std::vector<Problem>& problems = Problems(set);
  const SolverOptions options;
  std::vector<std::unique_ptr<ProblemEvaluator>> evs;
  for (const Problem& p : problems) evs.push_back(std::make_unique<ProblemEvaluator>(p, options));
  std::unique_ptr<LocalSolver> local = backend == "tiny" ? nullptr : MakeLocalSolver(backend);
  LocalBudget budget;
  budget.max_iterations = options.max_iterations;
  std::vector<Eigen::VectorXd> answers(problems.size());
  size_t i = 0;
  for (auto _ : state) {
    ProblemEvaluator& ev = *evs[i];
    const Eigen::VectorXd x0 = ev.Reduce(problems[i].seed());
    Eigen::VectorXd x;
    if (local) {
      local->Prepare(ev);
      x = local->Minimize(ev, x0, budget).x;
    } else {
      using Tiny = ceres::TinySolver<TinyPose>;
      Tiny tiny;
      tiny.options.max_num_iterations = options.max_iterations;
      tiny.options.gradient_tolerance = options.gradient_tolerance;
      tiny.options.parameter_tolerance = options.step_tolerance;
      tiny.options.function_tolerance = 1e-16;
      // ½|r|² below this implies |p| ≤ 1e-5 m and |L φ| ≤ 1e-5·L (L = 0.2 m/rad): goals met.
      tiny.options.cost_threshold = 0.5 * (0.2e-5 * 0.2e-5);
      TinyPose f{&ev, {}, {}};
      Tiny::Parameters xt = x0;
      tiny.Solve(f, &xt);
      x = xt;
    }
    benchmark::DoNotOptimize(x.data());
    if (answers[i].size() == 0) answers[i] = x;
    i = (i + 1) % problems.size();
  }
  int judged = 0, solved = 0, outside = 0;
  for (size_t k = 0; k < problems.size(); ++k) {
    if (answers[k].size() == 0) continue;
    ++judged;
    const Eigen::VectorXd q = evs[k]->Full(answers[k]);
    const bool inside = problems[k].bounds().Violation(q) == 0.0;
    outside += !inside;
    solved += inside && evs[k]->Feasible(q);
  }
  state.counters["success_rate"] = judged ? static_cast<double>(solved) / judged : 0.0;
  if (!local)
    state.counters["bounds_violated"] = judged ? static_cast<double>(outside) / judged : 0.0;
}

// The per-attempt overhead: Prepare() once (as the driver does before the restarts), then
// Minimize() from a start point that already meets the goal: the backend's fixed cost per
// attempt (for ceres: the whole ceres::Solve preprocessing) plus one evaluation.
void BM_AttemptOverhead(benchmark::State& state, const std::string& backend) {
  const Problem& problem = Problems(Set::kAt).front();
  const SolverOptions options;
  ProblemEvaluator ev(problem, options);
  std::unique_ptr<LocalSolver> local = MakeLocalSolver(backend);
  local->Prepare(ev);
  LocalBudget budget;
  const Eigen::VectorXd x0 = ev.Reduce(problem.seed());
  int64_t met = 0, n = 0;
  for (auto _ : state) {
    const LocalOutcome out = local->Minimize(ev, x0, budget);
    benchmark::DoNotOptimize(out.x.data());
    met += out.stop == LocalOutcome::Stop::kGoalsMet;
    ++n;
  }
  state.counters["success_rate"] = static_cast<double>(met) / static_cast<double>(n);
}

void RegisterAll(int64_t iterations) {
  // Every benchmark in µs; with --iterations, run exactly that many times, once.
  auto add = [iterations](const std::string& name, auto fn) {
    benchmark::internal::Benchmark* b = benchmark::RegisterBenchmark(name.c_str(), fn);
    b->Unit(benchmark::kMicrosecond);
    if (iterations > 0) b->Iterations(iterations);
  };
  const std::pair<Set, const char*> sets[] = {{Set::kNear, "near"}, {Set::kMid, "mid"}};
  for (const char* solver : {"default", "lm", "ceres", "nlopt"}) {
    for (const auto& [set, set_name] : sets) {
      add(std::string("BM_Solve/") + set_name + "/" + solver,
          [set = set, solver = std::string(solver)](benchmark::State& st) {
            BM_Solve(st, set, solver);
          });
    }
  }
  const std::pair<Set, const char*> all_sets[] = {
      {Set::kNear, "near"}, {Set::kMid, "mid"}, {Set::kAt, "at"}};
  for (const auto& [set, set_name] : all_sets) {
    add(std::string("BM_SolveInto/") + set_name + "/default",
        [set = set](benchmark::State& st) { BM_Solve(st, set, "default", true); });
  }
  for (const bool jacobian : {true, false}) {
    add(jacobian ? "BM_Evaluate/jacobian" : "BM_Evaluate/residual",
        [jacobian](benchmark::State& st) { BM_Evaluate(st, jacobian); });
  }
  for (const char* solver : {"lm", "ceres", "nlopt"}) {
    add(std::string("BM_Solve/at/") + solver,
        [solver = std::string(solver)](benchmark::State& st) { BM_Solve(st, Set::kAt, solver); });
    add(std::string("BM_AttemptOverhead/") + solver,
        [solver = std::string(solver)](benchmark::State& st) { BM_AttemptOverhead(st, solver); });
  }
  for (const auto& [set, set_name] : sets) {
    for (const char* backend : {"lm", "ceres", "tiny"}) {
      add(std::string("BM_Attempt/") + set_name + "/" + backend,
          [set = set, backend = std::string(backend)](benchmark::State& st) {
            BM_Attempt(st, set, backend);
          });
    }
  }
}

}  // namespace
}  // namespace ikopt

int main(int argc, char** argv) {
  // --iterations=N (ours, taken out before Google Benchmark reads the flags).
  int64_t iterations = 0;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--iterations=", 0) == 0) {
      char* end = nullptr;
      iterations = std::strtoll(a.c_str() + 13, &end, 10);
      if (*end != '\0' || iterations <= 0) {
        std::fprintf(stderr, "solver_benchmark: --iterations needs a positive integer, got '%s'\n",
                     a.c_str() + 13);
        return 1;
      }
      continue;
    }
    argv[kept++] = argv[i];
  }
  argc = kept;
  ikopt::RegisterAll(iterations);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
