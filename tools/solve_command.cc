// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt solve [--model FILE] [--floating-base] --goals FILE.json [--seed FILE.json]
//              [--solver NAME] [--out FILE.json] [--svg FILE] [--package-path DIR]...`: solves a
//              goal file (docs/goals.md) on a model; --svg draws the seed and solved poses
//              (render/solve_picture.h). A "collision" goal reads the model's collision
//              geometry (io/collision_loader.h; --package-path, --srdf as for `ikopt check`).
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/goal_file.h"
#include "objectives/collision_goal.h"
#include "render/solve_picture.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"
#include "tools/cli_support.h"
#include "tools/commands.h"

namespace ikopt::cli {
namespace {

struct SolveOptions {
  ModelOptions model;
  CollisionCliOptions collision;
  std::string goals_path;
  std::string seed_path;
  std::string solver;      // empty: the goal file's "solver.name" (default "default")
  std::string priorities;  // empty: the goal file's "solver.priorities" (default lexicographic)
  std::string out_path;
  std::string svg_path;  // stick-figure picture of the seed and solved poses
};

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string FormatTime(double seconds) {
  if (seconds < 1e-3) return FormatNumber(seconds * 1e6, 4) + " us";
  if (seconds < 1.0) return FormatNumber(seconds * 1e3, 4) + " ms";
  return FormatNumber(seconds, 4) + " s";
}

void PrintResult(const Skeleton& sk, const SolveResult& result) {
  std::cout << "status:      " << SolveStatusName(result.status) << " (" << result.message << ")\n"
            << "cost:        " << FormatNumber(result.cost) << "   (sum of weight * |r|^2)\n"
            << "iterations:  " << result.iterations << "   evaluations: " << result.evaluations
            << "   restarts: " << result.restarts << "   time: " << FormatTime(result.time_s)
            << '\n'
            << "constraint violation: " << FormatNumber(result.max_constraint_violation)
            << " (bounds and linear constraints)\n\n";

  std::cout << "terms (errors at the returned pose; preferences are minimised, never tested):\n";
  TextTable terms({"term", "type", "level", "weight", "|r|", "position err (m)",
                   "rotation err (rad)", "other err", "satisfied"});
  for (const TermReport& t : result.terms) {
    std::string satisfied = t.satisfied ? "yes" : "NO";
    if (t.preference) satisfied = "preference";
    terms.AddRow({t.name, t.type + (t.hard ? " (hard)" : ""),
                  t.hard ? "all" : std::to_string(t.level),
                  t.hard ? "-" : FormatNumber(t.weight, 4), FormatNumber(t.residual.norm(), 3),
                  FormatNumber(t.error.position, 3), FormatNumber(t.error.rotation, 3),
                  FormatNumber(t.error.other, 3), satisfied});
  }
  terms.Print(std::cout, "  ");
  if (result.levels.size() > 1) {
    std::cout << "\npriority levels (each minimised within the solutions of the levels above):\n";
    TextTable levels({"level", "cost", "kind", "converged", "iterations"});
    for (const LevelReport& l : result.levels) {
      levels.AddRow({std::to_string(l.level), FormatNumber(l.cost, 6),
                     l.has_goals ? "goals" : "preferences",
                     l.converged ? "yes" : (l.has_goals ? "NO" : "not stationary"),
                     std::to_string(l.iterations)});
    }
    levels.Print(std::cout, "  ");
  }

  std::cout << "\njoints (rad for rotations, m for translations):\n";
  TextTable joints({"dof", "value", "lower", "upper", ""});
  const Eigen::VectorXd& q = result.q;
  for (int i = 0; i < sk.num_dofs() && i < q.size(); ++i) {
    const double lo = sk.lower_limits()[i], hi = sk.upper_limits()[i];
    std::string note;
    if (q[i] == lo) note = "at lower limit";
    if (q[i] == hi) note = "at upper limit";
    joints.AddRow(
        {sk.dof_name(i), FormatFixed(q[i], 6), FormatNumber(lo, 5), FormatNumber(hi, 5), note});
  }
  joints.Print(std::cout, "  ");

  if (result.solutions.size() > 1) {
    std::cout << "\n" << result.solutions.size() << " distinct solutions (the first is above):\n";
    for (size_t k = 0; k < result.solutions.size(); ++k) {
      std::ostringstream line;
      line << "  #" << k + 1 << ":";
      for (int i = 0; i < result.solutions[k].size(); ++i) {
        line << ' ' << FormatFixed(result.solutions[k][i], 6);
      }
      std::cout << line.str() << '\n';
    }
  }
}

// True if the file's text names the "collision" goal type (a cheap scan; the parser decides).
bool GoalFileMentionsCollision(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().find("\"collision\"") != std::string::npos;
}

// The closest pair of the collision goals at the returned pose (SolveResult::collision).
void PrintCollisionSummary(const SolveResult& result) {
  if (!result.collision) return;
  const CollisionReport& c = *result.collision;
  auto point = [](const Eigen::Vector3d& p) {
    return "(" + FormatFixed(p.x(), 4) + ", " + FormatFixed(p.y(), 4) + ", " +
           FormatFixed(p.z(), 4) + ")";
  };
  std::cout << "\ncollision '" << c.term << "': closest pair " << c.a << " / " << c.b << " at "
            << FormatFixed(c.distance, 5) << " m (margin " << FormatNumber(c.margin) << " m, "
            << c.num_pairs << " pairs checked); witnesses " << point(c.p_WA) << " / "
            << point(c.p_WB) << " m, world\n";
}

void RunSolve(const SolveOptions& opt) {
  const std::shared_ptr<const Skeleton> model = LoadModel(opt.model);
  const Skeleton& sk = *model;

  // Collision geometry only when the goal file has a "collision" goal: loading meshes (and
  // their errors) must not burden solves that never look at them.
  // A failed load is reported only if a collision goal needed the geometry (the scan may match
  // "collision" in a name or a comment).
  GoalFileOptions goal_options;
  std::string collision_error;
  if (GoalFileMentionsCollision(opt.goals_path)) {
    try {
      CollisionSetup setup = LoadCollision(opt.model, sk, opt.collision);
      goal_options.collision_model = setup.model;
      goal_options.allowed = setup.allowed;
    } catch (const CommandError& e) {
      collision_error = e.what();
    }
  }
  Expected<GoalFile> read = ReadGoalFile(opt.goals_path, model, goal_options);
  if (!read.ok()) {
    if (!collision_error.empty() &&
        read.error().find("no collision geometry") != std::string::npos) {
      throw CommandError(collision_error);
    }
    throw CommandError("--goals " + read.error());
  }
  GoalFile& file = read.value();

  if (!opt.seed_path.empty()) {
    Expected<Eigen::VectorXd> seed = ReadJointValuesFile(opt.seed_path, sk, file.problem.seed());
    if (!seed.ok()) throw CommandError("--seed " + seed.error());
    file.problem.set_seed(seed.value());
  }

  const std::string solver_name = opt.solver.empty() ? file.solver : opt.solver;
  std::unique_ptr<Solver> solver = MakeSolver(solver_name);
  if (!solver) {
    const std::string where =
        opt.solver.empty() ? "--goals " + opt.goals_path + ": solver.name" : "--solver";
    throw CommandError(where + " " + solver_name +
                       ": unknown solver (known: " + JoinNames(SolverNames()) + ")");
  }

  std::cout << "model:       " << ModelLabel(opt.model) << ", " << sk.num_dofs() << " DOF\n"
            << "goals:       " << opt.goals_path << " (" << file.problem.terms().size()
            << " terms)\n"
            << "seed:        " << (opt.seed_path.empty() ? "goal file / mid-limits" : opt.seed_path)
            << '\n'
            << "solver:      " << solver_name << '\n';

  if (!opt.priorities.empty()) ParsePriorities(opt.priorities, &file.options.priorities);
  std::cout << "priorities:  " << PrioritiesName(file.options.priorities)
            << (opt.priorities.empty() ? "" : " (--priorities)") << '\n';
  const SolveResult result = solver->Solve(file.problem, file.options);
  PrintResult(sk, result);
  PrintCollisionSummary(result);

  if (!opt.out_path.empty()) {
    Expected<bool> written = WriteSolvedPoseFile(opt.out_path, sk, result, solver_name);
    if (!written.ok()) throw CommandError("--out " + written.error());
    std::cout << "\nwrote " << opt.out_path << '\n';
  }
  if (!opt.svg_path.empty()) {
    const std::string svg =
        SolveSvg(file.problem, result, "ikopt solve: " + opt.goals_path + " (" + solver_name + ")");
    Expected<bool> written = WriteFileAtomically(opt.svg_path, svg);
    if (!written.ok()) throw CommandError("--svg " + written.error());
    std::cout << "wrote " << opt.svg_path << '\n';
  }

  switch (result.status) {
    case SolveStatus::kConverged:
      return;
    case SolveStatus::kInvalidInput:
      throw CommandError("--goals " + opt.goals_path + ": invalid problem: " + result.message);
    default:
      throw CommandError(std::string("solve did not converge: ") + SolveStatusName(result.status) +
                             ": " + result.message,
                         kExitNotConverged);
  }
}

}  // namespace

void AddSolveCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "solve",
      "Solve a goal file (JSON, docs/goals.md) on a model; print and optionally write the "
      "result");
  cmd->footer(
      "Prints the status, cost, each term's error and satisfied flag, iterations, restarts, time\n"
      "and every joint by name. --goals is required (there is no built-in goal set); an example\n"
      "for the default model is data/goals/panda_reach.json.\n"
      "Exit code: 0 converged; 3 the solve ran but did not converge (the closest pose found is\n"
      "still printed and written to --out); 1 bad input (model, goal, seed file, solver name);\n"
      "2 bad command line.");
  auto opt = std::make_shared<SolveOptions>();
  AddModelOptions(*cmd, &opt->model);
  AddCollisionOptions(*cmd, &opt->collision);
  cmd->add_option("--goals", opt->goals_path, "goal file (JSON, docs/goals.md)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--seed", opt->seed_path,
                  "start configuration: a pose file written by --out, or {\"dof\": value, ...}; "
                  "DOF not named keep the goal file's seed (default: mid-limits)")
      ->type_name("FILE");
  cmd->add_option("--solver", opt->solver,
                  "backend, overriding the goal file's solver.name (default: \"default\"). "
                  "Known: " +
                      JoinNames(SolverNames()))
      ->type_name("NAME");
  AddPrioritiesOption(
      *cmd, &opt->priorities,
      "lexicographic: each priority level (goal field \"priority\"; default goals 0, "
      "preferences 1) is minimised within the solutions of the levels above; "
      "weighted: one weighted sum of every term (overrides solver.priorities)");
  cmd->add_option("--out", opt->out_path,
                  "write the solved pose (JSON: status, joints by name, terms) to this file")
      ->type_name("FILE");
  cmd->add_option("--svg", opt->svg_path,
                  "draw the seed and solved poses (stick figures, front and side views) with the "
                  "goal targets to this SVG file")
      ->type_name("FILE");
  cmd->callback([opt] { RunSolve(*opt); });
}

}  // namespace ikopt::cli
