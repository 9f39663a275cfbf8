// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt bench [--model FILE] [--floating-base] [--base LINK --tip LINK] [--trials N]
//              [--solvers a,b,...] [--timeout-ms T] [--eps E] [--seed S] [--json FILE]
//              [--csv FILE] [--svg FILE] [--dump FILE.csv] [--exclude a,b,...]
//              [--markdown FILE] [--quiet]`
// The TRAC-IK protocol, ikopt's solvers and KDL's side by side (bench/harness.h).
// `ikopt bench --collision --model FILE [--obstacles FILE.json] [--margin M] [--collision-level L]
//              [--collision-weight W] [--collision-hard] [the protocol's options] [--package-path DIR]...`:
//              the protocol on collision-free targets with the collision goal, judged by FCL
//              (bench/collision_protocol.h), and the same targets without the goal.
// `ikopt bench --collision-query [--model FILE] [--trials N] [--seed S] [--json FILE]
//              [--package-path DIR]...`: instead, the time of the all-pairs self-distance query
//              with gradients (objectives/collision_goal.h) over N random configurations.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/harness.h"
#ifdef IKOPT_HAVE_FCL
#include "bench/collision_protocol.h"
#endif
#include "io/goal_file.h"
#include "objectives/collision_goal.h"
#include "skeleton/kinematics.h"
#include "tools/cli_support.h"
#include "tools/commands.h"

namespace ikopt::cli {
namespace {

struct BenchArgs {
  ModelOptions model;
  std::string base, tip;
  int trials = 1000;
  std::string solvers = "default,kdl-nr-jl,kdl-lma,kdl-rr";
  double timeout_ms = 5.0;
  double eps = 1e-5;
  double posture = 0.0;    // --posture: stiffness of a posture preference, 0 = none
  std::string priorities;  // --priorities: empty = lexicographic
  std::uint64_t seed = 0;
  std::string exclude;
  std::string json, csv, svg, dump, markdown;
  bool quiet = false;
  bool solvers_given = false;
  bool collision = false;        // --collision: the protocol on collision-free targets
  bool collision_query = false;  // --collision-query: time the self-distance query instead
  std::string obstacles;         // --obstacles FILE.json
  // Defaults: the best of the measured settings (docs/benchmarks.md, collision-free targets).
  double margin = 0.0;           // --margin (m)
  double collision_weight = 1.0;
  int collision_level = 1;
  bool collision_hard = false;
  CollisionCliOptions collision_options;
};

void WriteText(const std::string& path, const std::string& option, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw CommandError(option + " " + path + ": cannot open for writing");
  f << text;
  f.close();
  if (!f) throw CommandError(option + " " + path + ": write failed");
}

// ---- --collision ----------------------------------------------------------------------------
// Times CollisionGoal::Evaluate with the Jacobian (FK outside the timed region) at N random
// configurations, twice: with a margin so large that every checked pair runs the narrow phase,
// and as the goal is used (margin 0.01 m, band 0.005 m: the broad phase skips far pairs).
void RunCollisionBench(const BenchArgs& a) {
  if (a.trials <= 0) throw CommandError("--trials: must be > 0");
  const std::shared_ptr<const Skeleton> model = LoadModel(a.model);
  const Skeleton& sk = *model;
  const CollisionSetup setup = LoadCollision(a.model, sk, a.collision_options);
  if (setup.allowed.CheckedPairs().empty()) {
    throw CommandError("--model " + ModelLabel(a.model) +
                       ": no self pair to check (no "
                       "<collision> elements, or every pair disabled)");
  }
  std::mt19937_64 rng(a.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Kinematics> kins;
  for (int t = 0; t < a.trials; ++t) {
    Eigen::VectorXd q(sk.num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      const double span = sk.dof_is_translation(i) ? 1.0 : M_PI;
      const double lo = std::isfinite(sk.lower_limits()[i]) ? sk.lower_limits()[i] : -span;
      const double hi = std::isfinite(sk.upper_limits()[i]) ? sk.upper_limits()[i] : span;
      q[i] = lo + (hi - lo) * u(rng);
    }
    kins.emplace_back(sk);
    kins.back().Update(q);
  }
  nlohmann::json results = nlohmann::json::array();
  TextTable table({"query", "pairs", "mean_us", "median_us", "p99_us", "per_pair_us", "active"});
  for (const double margin : {1e3, 0.01}) {
    CollisionGoalOptions o;
    o.margin = margin;
    o.smoothing = 0.005;
    const CollisionGoal goal(sk, setup.model, setup.allowed, o);
    const int m = goal.num_residuals();
    Eigen::VectorXd r(m);
    Eigen::MatrixXd J(m, sk.num_dofs());
    std::vector<double> us;
    long active = 0;
    for (const Kinematics& kin : kins) {
      J.setZero();
      Eigen::Ref<Eigen::MatrixXd> Jr(J);
      const auto t0 = std::chrono::steady_clock::now();
      goal.Evaluate(kin, r, &Jr);
      const auto t1 = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      active += (r.array() > 0.0).count();
    }
    std::vector<double> sorted = us;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0.0;
    for (double x : us) mean += x / static_cast<double>(us.size());
    const double median = sorted[sorted.size() / 2];
    const double p99 = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
    const std::string name = margin > 1.0 ? "all pairs, narrow phase" : "margin 0.01 m";
    table.AddRow({name, std::to_string(m), FormatNumber(mean, 4), FormatNumber(median, 4),
                  FormatNumber(p99, 4), FormatNumber(mean / m, 4),
                  FormatNumber(static_cast<double>(active) / a.trials, 4)});
    results.push_back({{"query", name},
                       {"margin", margin},
                       {"pairs", m},
                       {"mean_us", mean},
                       {"median_us", median},
                       {"p99_us", p99},
                       {"per_pair_us", mean / m},
                       {"mean_active_pairs", static_cast<double>(active) / a.trials}});
  }
  std::cout << "collision self-distance query with gradients: " << ModelLabel(a.model) << ", "
            << setup.model->num_links() << " links with geometry, " << a.trials
            << " random configurations (FK not timed)\n";
  table.Print(std::cout, "  ");
  if (!a.json.empty()) {
    const nlohmann::json doc = {{"model", ModelLabel(a.model)},
                                {"trials", a.trials},
                                {"seed", a.seed},
                                {"results", results}};
    WriteText(a.json, "--json", doc.dump(2) + "\n");
  }
}

bench::BenchOptions ToBenchOptions(const BenchArgs& a);

// ---- --collision ----------------------------------------------------------------------------
void RunCollisionProtocolCommand(const BenchArgs& a) {
#ifndef IKOPT_HAVE_FCL
  (void)a;
  throw CommandError(
      "--collision: this ikopt was built without FCL (libfcl-dev), which judges the answers; "
      "--collision-query times the distance query without it");
#else
  if (a.model.path.empty()) {
    throw CommandError("--collision: needs --model FILE with <collision> elements (the embedded "
                       "model has none)");
  }
  const std::shared_ptr<const Skeleton> model = LoadModel(a.model);
  const CollisionSetup setup = LoadCollision(a.model, *model, a.collision_options);
  bench::CollisionBenchOptions o;
  o.bench = ToBenchOptions(a);
  if (!a.solvers_given) o.bench.solvers = {"default"};
  o.bench.keep_answers = !a.dump.empty();
  o.model = setup.model;
  o.allowed = setup.allowed;
  if (!a.obstacles.empty()) {
    auto obs = ReadObstacleFile(a.obstacles, model);
    if (!obs.ok()) throw CommandError("--obstacles " + OneLine(obs.error()));
    o.obstacles = std::move(obs).value();
  }
  if (!std::isfinite(a.margin) || a.margin < 0.0) throw CommandError("--margin: must be >= 0");
  o.margin = a.margin;
  o.weight = a.collision_weight;
  o.level = a.collision_level;
  o.hard = a.collision_hard;
  auto report = bench::RunCollisionProtocol(o, model, a.quiet ? nullptr : &std::cerr);
  if (!report.ok()) throw CommandError(OneLine(report.error()));
  std::cout << bench::ToTable(*report);
  if (!a.json.empty()) WriteText(a.json, "--json", bench::ToJson(*report).dump(2) + "\n");
  if (!a.dump.empty()) WriteText(a.dump, "--dump", bench::ToDumpCsv(report->with_goal));
#endif
}

void RunBenchCommand(const BenchArgs& a) {
  if (a.collision && a.collision_query) {
    throw CommandError("--collision: give --collision or --collision-query, not both");
  }
  if (a.collision_query) {
    RunCollisionBench(a);
    return;
  }
  if (a.collision) {
    RunCollisionProtocolCommand(a);
    return;
  }
  bench::BenchOptions o = ToBenchOptions(a);
  o.keep_answers = !a.dump.empty();
  auto report = bench::RunBench(o, a.quiet ? nullptr : &std::cerr);
  if (!report.ok()) throw CommandError(OneLine(report.error()));
  std::cout << bench::ToTable(*report);
  if (!a.json.empty()) WriteText(a.json, "--json", bench::ToJson(*report).dump(2) + "\n");
  if (!a.csv.empty()) WriteText(a.csv, "--csv", bench::ToSummaryCsv(*report));
  if (!a.svg.empty()) WriteText(a.svg, "--svg", bench::ToSvg(*report));
  if (!a.dump.empty()) WriteText(a.dump, "--dump", bench::ToDumpCsv(*report));
  if (!a.markdown.empty()) WriteText(a.markdown, "--markdown", bench::ToMarkdown(*report));
}

bench::BenchOptions ToBenchOptions(const BenchArgs& a) {
  bench::BenchOptions o;
  o.model_path = a.model.path;
  o.floating_base = a.model.floating_base;
  o.base = a.base;
  o.tip = a.tip;
  o.trials = a.trials;
  o.solvers.clear();
  std::stringstream ss(a.solvers);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (!name.empty()) o.solvers.push_back(name);
  }
  std::stringstream ex(a.exclude);
  while (std::getline(ex, name, ',')) {
    if (!name.empty()) o.exclude.push_back(name);
  }
  o.timeout_s = a.timeout_ms * 1e-3;
  o.eps = a.eps;
  o.posture_weight = a.posture;
  if (!a.priorities.empty()) ParsePriorities(a.priorities, &o.priorities);
  o.seed = a.seed;
  return o;
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Solve rate and time on the TRAC-IK protocol: N random configurations within the limits, "
      "target = FK of the tip in the base frame, every solve from the mid-limit seed, success = "
      "position and rotation error both < eps; ikopt's solvers and KDL's side by side");
  AddModelOptions(*cmd, &args->model);
  cmd->add_option("--base", args->base,
                  "base link of the chain (default panda_link0 when the model has it)");
  cmd->add_option("--tip", args->tip,
                  "tip link of the chain (default panda_link8 when the model has it)");
  // Ranges are checked by the harness, whose messages name the option ("--trials: must be > 0").
  cmd->add_option("--trials", args->trials, "number of random targets N")->capture_default_str();
  cmd->add_option("--solvers", args->solvers,
                  "comma-separated solver names; 'default' = ikopt's default solver (always "
                  "run), 'all' = every ikopt solver plus kdl-nr-jl, kdl-lma, kdl-rr")
      ->capture_default_str();
  cmd->add_option("--exclude", args->exclude,
                  "comma-separated solver names to leave out (e.g. after 'all'; never 'default')");
  cmd->add_option("--timeout-ms", args->timeout_ms, "cap of one solve, ms")->capture_default_str();
  cmd->add_option("--eps", args->eps, "success threshold, m and rad")->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the random configurations and restarts")
      ->capture_default_str();
  cmd->add_option("--posture", args->posture,
                  "add a posture preference (rest = the mid-limit seed) of this stiffness; at "
                  "priority level 1 it never disturbs the pose (0 = none)")
      ->capture_default_str();
  AddPrioritiesOption(*cmd, &args->priorities,
                      "lexicographic (default) or weighted: how ikopt's solvers treat the levels");
  cmd->add_option("--json", args->json, "write the summary as JSON");
  cmd->add_option("--csv", args->csv, "write the summary as CSV (one row per solver)");
  cmd->add_option("--svg", args->svg, "write bar charts and solve-time curves as SVG");
  cmd->add_option("--dump", args->dump,
                  "write one CSV row per solve: solver,trial,success,x,y,z,qx,qy,qz,qw,<joints>");
  cmd->add_option("--markdown", args->markdown, "write the summary as a Markdown table");
  cmd->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  cmd->add_flag("--collision", args->collision,
                "the protocol on collision-free targets (FCL on the original meshes judges the "
                "targets and the answers) with a collision goal in the problem; success = strict "
                "AND collision-free; then the same targets without the goal (needs FCL)");
  cmd->add_option("--obstacles", args->obstacles,
                  "with --collision: obstacles, {\"obstacles\": [...]} as in a collision goal");
  cmd->add_option("--margin", args->margin, "with --collision: the goal's margin, m")
      ->capture_default_str();
  cmd->add_option("--collision-level", args->collision_level,
                  "with --collision: priority level of the collision goal (0: with the pose; 1: "
                  "refined in the pose's null space)")
      ->capture_default_str();
  cmd->add_option("--collision-weight", args->collision_weight,
                  "with --collision: weight of the collision goal")
      ->capture_default_str();
  cmd->add_flag("--collision-hard", args->collision_hard,
                "with --collision: the goal as a hard constraint d >= margin per pair (the default "
                "solver then runs NLopt SLSQP) instead of a soft goal at --collision-level");
  cmd->add_flag("--collision-query", args->collision_query,
                "instead of solving: time the all-pairs self-distance query with gradients (the "
                "collision goal) at --trials random configurations; --json writes the numbers");
  AddCollisionOptions(*cmd, &args->collision_options);
  cmd->callback([args, cmd] {
    args->solvers_given = cmd->count("--solvers") > 0;
    RunBenchCommand(*args);
  });
}

}  // namespace ikopt::cli
