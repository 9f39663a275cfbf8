// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// scaling_study [--out DIR] [--trials N] [--atlas-trials N] [--timeout-ms T] [--atlas FILE]
//               [--y-iterations K] [--solvers a,b,...] [--max-n N]
// Runs the scaling study of bench/scaling.h and writes DIR/scaling.json, DIR/scaling.md,
// DIR/scaling_chains.svg, DIR/scaling_atlas.svg and DIR/y_trees.svg.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <sstream>

#include "bench/scaling.h"

namespace {

bool Write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) {
    std::cerr << "scaling_study: " << path << ": cannot write\n";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The ikopt scaling study: chains of 2..256 DOF, Atlas with 1..5 goals, Y trees"};
  std::string out = ".", solvers;
  ikopt::bench::ScalingOptions o;
  o.atlas_path = std::string(IKOPT_MODELS_DIR) + "/atlas/atlas_minimal_contact.urdf";
  double timeout_ms = o.timeout_s * 1e3;
  int max_n = 256;
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--trials", o.trials, "targets per chain size")->capture_default_str();
  app.add_option("--atlas-trials", o.atlas_trials, "targets per goal count on Atlas")
      ->capture_default_str();
  app.add_option("--timeout-ms", timeout_ms, "cap of one solve, ms")->capture_default_str();
  app.add_option("--atlas", o.atlas_path, "Atlas URDF ('' to skip)")->capture_default_str();
  app.add_option("--y-iterations", o.y_iterations, "iterations tracked on the Y trees")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the targets")->capture_default_str();
  app.add_option("--solvers", solvers, "comma-separated solvers (default: every ikopt solver)");
  app.add_option("--max-n", max_n, "largest chain size")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  o.timeout_s = timeout_ms * 1e-3;
  std::vector<int> sizes;
  for (int n : o.chain_sizes) {
    if (n <= max_n) sizes.push_back(n);
  }
  o.chain_sizes = sizes;
  std::stringstream ss(solvers);
  for (std::string s; std::getline(ss, s, ',');) {
    if (!s.empty()) o.solvers.push_back(s);
  }
  try {
    const ikopt::bench::ScalingReport r = ikopt::bench::RunScaling(o, &std::cerr);
    bool ok = Write(out + "/scaling.json", ikopt::bench::ToJson(r).dump(1) + "\n");
    ok = Write(out + "/scaling.md", ikopt::bench::ToMarkdown(r)) && ok;
    ok = Write(out + "/scaling_chains.svg", ikopt::bench::ChainsSvg(r)) && ok;
    if (!r.atlas.empty()) ok = Write(out + "/scaling_atlas.svg", ikopt::bench::AtlasSvg(r)) && ok;
    ok = Write(out + "/y_trees.svg", ikopt::bench::YTreesSvg(r)) && ok;
    std::cout << ikopt::bench::ToMarkdown(r);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "scaling_study: " << e.what() << "\n";
    return 1;
  }
}
