// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// `ikopt bench [--model FILE] [--floating-base] [--base LINK --tip LINK] [--trials N]
//              [--solvers a,b,...] [--timeout-ms T] [--eps E] [--seed S] [--json FILE]
//              [--csv FILE] [--svg FILE] [--dump FILE.csv] [--exclude a,b,...]
//              [--markdown FILE] [--quiet]`
// The TRAC-IK protocol, ikopt's solvers and KDL's side by side (bench/harness.h).
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/harness.h"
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
  double posture = 0.0;     // --posture: stiffness of a posture preference, 0 = none
  std::string priorities;  // --priorities: empty = lexicographic
  std::uint64_t seed = 0;
  std::string exclude;
  std::string json, csv, svg, dump, markdown;
  bool quiet = false;
};

void WriteText(const std::string& path, const std::string& option, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw CommandError(option + " " + path + ": cannot open for writing");
  f << text;
  f.close();
  if (!f) throw CommandError(option + " " + path + ": write failed");
}

void RunBenchCommand(const BenchArgs& a) {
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
  cmd->add_option("--priorities", args->priorities,
                  "lexicographic (default) or weighted: how ikopt's solvers treat the levels")
      ->check(CLI::IsMember({"lexicographic", "weighted"}))
      ->type_name("MODE");
  cmd->add_option("--json", args->json, "write the summary as JSON");
  cmd->add_option("--csv", args->csv, "write the summary as CSV (one row per solver)");
  cmd->add_option("--svg", args->svg, "write bar charts and solve-time curves as SVG");
  cmd->add_option("--dump", args->dump,
                  "write one CSV row per solve: solver,trial,success,x,y,z,qx,qy,qz,qw,<joints>");
  cmd->add_option("--markdown", args->markdown, "write the summary as a Markdown table");
  cmd->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  cmd->callback([args] { RunBenchCommand(*args); });
}

}  // namespace ikopt::cli
