// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "bench/collision_protocol.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "bench/fcl_collision_check.h"
#include "skeleton/kinematics.h"

namespace ikopt::bench {
namespace {

std::vector<CollisionSolverNumbers> Numbers(const BenchReport& r) {
  std::vector<CollisionSolverNumbers> out;
  for (const SolverReport& s : r.results) {
    CollisionSolverNumbers n;
    n.solver = s.solver;
    for (const SolveRecord& rec : s.records) {
      if (rec.position_error < r.eps && rec.rotation_error < r.eps) ++n.strict;
      if (rec.rejected) ++n.in_collision;
    }
    n.solved = s.solved;
    n.solve_rate = s.solve_rate;
    n.mean_us = s.mean_us;
    n.median_us = s.median_us;
    n.p99_us = s.p99_us;
    out.push_back(n);
  }
  return out;
}

double DefaultMean(const std::vector<CollisionSolverNumbers>& v) {
  for (const auto& n : v) {
    if (n.solver == "default") return n.mean_us;
  }
  return 0.0;
}

}  // namespace

Expected<CollisionBenchReport> RunCollisionProtocol(const CollisionBenchOptions& o,
                                                    std::shared_ptr<const Skeleton> skeleton,
                                                    std::ostream* progress) {
  using E = Expected<CollisionBenchReport>;
  if (!skeleton || !o.model) return E::Error("collision protocol: no model given");
  if (!(o.weight > 0.0) || !std::isfinite(o.weight)) return E::Error("--collision-weight: must be > 0");
  if (o.level < 0) return E::Error("--collision-level: must be >= 0");
  std::shared_ptr<const CollisionGoal> goal;
  try {
    CollisionGoalOptions go;
    go.margin = o.margin;
    go.smoothing = o.smoothing;
    go.obstacles = o.obstacles;
    goal = std::make_shared<const CollisionGoal>(*skeleton, o.model, o.allowed, go);
  } catch (const std::invalid_argument& e) {
    return E::Error(std::string("collision goal: ") + e.what());
  }
  auto check = FclCollisionCheck::Make(o.model, o.allowed, o.obstacles);
  if (!check.ok()) return E::Error(check.error());
  const auto fcl = std::make_shared<const FclCollisionCheck>(std::move(check).value());
  auto kin = std::make_shared<Kinematics>(*skeleton);
  // "No judged pair collides or is closer than `clearance` by FCL" at q; else `why` names the
  // first such pair.
  const auto clear_by = [fcl, kin](double clearance) {
    return [fcl, kin, clearance](const Eigen::VectorXd& q, std::string* why) {
      kin->Update(q);
      std::string pair;
      if (!fcl->InCollision(*kin, &pair, clearance)) return true;
      if (why) {
        *why = pair + (clearance > 0.0 ? " closer than the margin" : " in collision");
      }
      return false;
    };
  };

  CollisionBenchReport report;
  report.goal_pairs = goal->num_residuals();
  report.fcl_self_pairs = fcl->num_self_pairs();
  report.fcl_obstacle_pairs = fcl->num_obstacle_pairs();
  report.margin = o.margin;
  report.smoothing = o.smoothing;
  report.weight = o.weight;
  report.level = o.level;
  report.hard = o.hard;
  report.num_obstacles = static_cast<int>(o.obstacles.size());

  BenchOptions with = o.bench;
  // Targets satisfy the goal themselves: every judged pair at least the margin apart (a target
  // closer than the margin is one no answer may meet). Answers: collision-free.
  with.accept_target = clear_by(o.margin);
  with.accept_answer = [clear = clear_by(0.0)](const Eigen::VectorXd& q) {
    return clear(q, nullptr);
  };
  const double weight = o.weight;
  const int level = o.level;
  if (o.hard) {
    with.extend_problem = [goal](Problem* p) {
      p->AddHardGoal(goal, goal->ExactMarginTolerance(), "collision");
    };
  } else {
    with.extend_problem = [goal, weight, level](Problem* p) {
      p->AddGoal(goal, weight, "collision").priority = level;
    };
  }
  if (progress) *progress << "with the collision goal:\n";
  auto r1 = RunBench(with, progress);
  if (!r1.ok()) return E::Error(r1.error());
  report.with_goal = std::move(r1).value();

  BenchOptions without = with;
  without.extend_problem = nullptr;
  if (progress) *progress << "without it (same targets):\n";
  auto r2 = RunBench(without, progress);
  if (!r2.ok()) return E::Error(r2.error());
  report.without_goal = std::move(r2).value();
  report.with_numbers = Numbers(report.with_goal);
  report.without_numbers = Numbers(report.without_goal);
  return report;
}

nlohmann::ordered_json ToJson(const CollisionBenchReport& r) {
  using ojson = nlohmann::ordered_json;
  const BenchReport& w = r.with_goal;
  ojson j;
  j["model"] = w.model;
  j["base"] = w.base;
  j["tip"] = w.tip;
  j["dof"] = w.dof;
  j["trials"] = w.trials;
  j["eps"] = w.eps;
  j["timeout_s"] = w.timeout_s;
  j["seed"] = w.seed;
  j["target_draws"] = w.target_draws;
  j["margin"] = r.margin;
  j["smoothing"] = r.smoothing;
  j["weight"] = r.weight;
  j["level"] = r.level;
  j["hard"] = r.hard;
  j["obstacles"] = r.num_obstacles;
  j["goal_pairs"] = r.goal_pairs;
  j["fcl_self_pairs"] = r.fcl_self_pairs;
  j["fcl_obstacle_pairs"] = r.fcl_obstacle_pairs;
  auto list = [](const std::vector<CollisionSolverNumbers>& v) {
    ojson a = ojson::array();
    for (const auto& n : v) {
      ojson e;
      e["solver"] = n.solver;
      e["strict"] = n.strict;
      e["solved"] = n.solved;
      e["solve_rate"] = n.solve_rate;
      e["in_collision"] = n.in_collision;
      e["mean_us"] = n.mean_us;
      e["median_us"] = n.median_us;
      e["p99_us"] = n.p99_us;
      a.push_back(e);
    }
    return a;
  };
  j["with_goal"] = list(r.with_numbers);
  j["without_goal"] = list(r.without_numbers);
  const double base = DefaultMean(r.without_numbers);
  j["mean_time_ratio"] = base > 0.0 ? DefaultMean(r.with_numbers) / base : 0.0;
  return j;
}

std::string ToTable(const CollisionBenchReport& r) {
  const BenchReport& w = r.with_goal;
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof(line),
                "collision protocol: %s %s -> %s (%d DOF), N=%d collision-free targets (%ld "
                "drawn), eps=%g, cap %g ms; goal margin %g m, band %g m, %s, %d pairs; "
                "judged by FCL on the original geometry (%d self + %d obstacle pairs)\n",
                w.model.c_str(), w.base.c_str(), w.tip.c_str(), w.dof, w.trials, w.target_draws,
                w.eps, w.timeout_s * 1e3, r.margin, r.smoothing,
                r.hard ? "hard (d >= margin)" : ("level " + std::to_string(r.level)).c_str(),
                r.goal_pairs, r.fcl_self_pairs, r.fcl_obstacle_pairs);
  out << line;
  std::snprintf(line, sizeof(line), "  %-14s %-14s %8s %8s %9s %12s %10s %10s %10s\n", "solver",
                "run", "strict", "solved", "rate_%", "in_collision", "mean_us", "median_us",
                "p99_us");
  out << line;
  auto rows = [&](const std::vector<CollisionSolverNumbers>& v, const char* run) {
    for (const auto& n : v) {
      std::snprintf(line, sizeof(line), "  %-14s %-14s %8d %8d %9.2f %12d %10.1f %10.1f %10.1f\n",
                    n.solver.c_str(), run, n.strict, n.solved, 100.0 * n.solve_rate,
                    n.in_collision, n.mean_us, n.median_us, n.p99_us);
      out << line;
    }
  };
  rows(r.with_numbers, "collision goal");
  rows(r.without_numbers, "without");
  const double base = DefaultMean(r.without_numbers);
  if (base > 0.0) {
    std::snprintf(line, sizeof(line), "  mean time ratio (default, with / without): %.2f\n",
                  DefaultMean(r.with_numbers) / base);
    out << line;
  }
  return out.str();
}

}  // namespace ikopt::bench
