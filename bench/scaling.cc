// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "bench/scaling.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>

#include "bench/harness.h"
#include "io/urdf_loader.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "render/line_plot.h"
#include "skeleton/kinematics.h"
#include "solver/backends.h"
#include "solver/problem_evaluator.h"
#include "solver/solver.h"

namespace ikopt::bench {
namespace {

using Clock = std::chrono::steady_clock;

const Eigen::Vector3d kAxes[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                  Eigen::Vector3d::UnitX()};

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + u * (hi - lo);
}

Eigen::VectorXd RandomWithin(const Skeleton& sk, std::mt19937_64& rng) {
  Eigen::VectorXd q(sk.num_dofs());
  for (int i = 0; i < sk.num_dofs(); ++i) {
    double lo = sk.lower_limits()[i], hi = sk.upper_limits()[i];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      // Floating base: near the origin.
      const double span = sk.dof_is_translation(i) ? 0.1 : 0.3;
      lo = -span;
      hi = span;
    }
    q[i] = Uniform(rng, lo, hi);
  }
  return q;
}

JointSpec Revolute(const std::string& name, const std::string& parent, const std::string& child,
                   const Eigen::Vector3d& offset, const Eigen::Vector3d& axis, double limit) {
  JointSpec j;
  j.name = name;
  j.type = JointType::kRevolute;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ.translation() = offset;
  j.axis = axis;
  j.lower = -limit;
  j.upper = limit;
  return j;
}

std::vector<std::string> ScalingSolvers(const ScalingOptions& o) {
  if (!o.solvers.empty()) return o.solvers;
  std::vector<std::string> out;
  for (const std::string& n : SolverNames()) {
    if (n != "default") out.push_back(n);
  }
  return out;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t m = v.size();
  return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

// Times `trials` solves of problems made by make_problem(t) with solver `name`.
ScalingPoint TimeSolves(const std::string& name, double n,
                        const std::vector<std::unique_ptr<Problem>>& problems,
                        const ScalingOptions& o) {
  ScalingPoint p;
  p.n = n;
  p.trials = static_cast<int>(problems.size());
  std::unique_ptr<Solver> solver = MakeSolver(name);
  if (!solver) throw std::invalid_argument("solvers: unknown solver '" + name + "'");
  SolverOptions so;
  so.time_limit_s = o.timeout_s;
  double total_us = 0.0, total_it = 0.0;
  std::vector<double> times, per_it;
  for (size_t t = 0; t < problems.size(); ++t) {
    so.seed = o.seed + t;
    const auto t0 = Clock::now();
    const SolveResult r = solver->Solve(*problems[t], so);
    const auto t1 = Clock::now();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    total_us += us;
    total_it += r.iterations;
    times.push_back(us);
    if (r.iterations > 0) per_it.push_back(us / r.iterations);
    if (r.converged()) ++p.solved;
  }
  p.mean_us = total_us / std::max(1, p.trials);
  p.median_us = Median(times);
  p.mean_iterations = total_it / std::max(1, p.trials);
  p.us_per_iteration = Median(per_it);
  return p;
}

void Fit(ScalingSeries* s) {
  std::vector<double> x, ys, yi;
  for (const ScalingPoint& p : s->points) {
    x.push_back(p.n);
    ys.push_back(p.median_us);
    yi.push_back(p.us_per_iteration);
  }
  s->exponent_solve = FitGrowthExponent(x, ys);
  s->exponent_iteration = FitGrowthExponent(x, yi);
}

// Median over targets of |r| after k = 0..K iterations of one attempt of `name`.
ErrorCurve TrackError(const std::string& name,
                      const std::vector<std::unique_ptr<Problem>>& problems, int K) {
  ErrorCurve c;
  c.solver = name;
  std::vector<std::vector<double>> per_target;
  SolverOptions so;
  // The curve is the method's own convergence: no stall test (lm, ceres), which would end a
  // slowly converging attempt early so that the restart driver tries another start.
  so.stall_steps = 0;
  for (const auto& problem : problems) {
    std::unique_ptr<LocalSolver> ls = MakeLocalSolver(name);
    if (!ls) throw std::invalid_argument("solvers: unknown local solver '" + name + "'");
    ProblemEvaluator ev(*problem, so);
    ls->Prepare(ev);
    const Eigen::VectorXd x0 = ev.Reduce(problem->seed());
    std::vector<double> err(K + 1);
    Eigen::VectorXd r;
    ev.Evaluate(x0, &r, nullptr);
    err[0] = r.norm();
    for (int k = 1; k <= K; ++k) {
      LocalBudget b;
      b.max_iterations = k;
      const LocalOutcome out = ls->Minimize(ev, x0, b);
      ev.Evaluate(out.x, &r, nullptr);
      err[k] = r.norm();
      if (out.iterations < k && out.stop != LocalOutcome::Stop::kIterations) {
        for (int j = k + 1; j <= K; ++j) err[j] = err[k];  // stopped: stays there
        break;
      }
    }
    per_target.push_back(std::move(err));
  }
  c.error.resize(K + 1);
  for (int k = 0; k <= K; ++k) {
    std::vector<double> v;
    for (const auto& e : per_target) v.push_back(e[k]);
    std::sort(v.begin(), v.end());
    const size_t m = v.size();
    c.error[k] = m == 0 ? NAN : (m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]));
  }
  return c;
}

}  // namespace

std::shared_ptr<const Skeleton> MakeSpatialChain(int n) {
  if (n < 1) throw std::invalid_argument("n: a chain needs at least one DOF");
  SkeletonBuilder b("chain" + std::to_string(n));
  const double len = 1.0 / n;
  b.AddLink("l0");
  for (int i = 0; i < n; ++i) {
    b.AddLink("l" + std::to_string(i + 1));
    b.AddJoint(Revolute("j" + std::to_string(i), "l" + std::to_string(i),
                        "l" + std::to_string(i + 1), Eigen::Vector3d(i == 0 ? 0.0 : len, 0, 0),
                        kAxes[i % 3], M_PI / 2));
  }
  b.AddFrame("tip", "l" + std::to_string(n), Eigen::Isometry3d(Eigen::Translation3d(len, 0, 0)));
  return std::make_shared<const Skeleton>(b.Build());
}

std::shared_ptr<const Skeleton> MakeYTree(int levels, int joints_per_segment) {
  if (levels != 1 && levels != 2) throw std::invalid_argument("levels: must be 1 or 2");
  if (joints_per_segment < 1) throw std::invalid_argument("joints_per_segment: must be >= 1");
  SkeletonBuilder b(levels == 1 ? "y_tree" : "double_y_tree");
  b.AddLink("root");
  int joint = 0, leaf = 0;
  // Adds a segment of joints below `parent` (lateral offset dy at its first joint); returns the
  // last link.
  auto segment = [&](const std::string& parent, double dy) {
    std::string prev = parent;
    for (int k = 0; k < joints_per_segment; ++k) {
      const std::string link = "s" + std::to_string(joint);
      b.AddLink(link);
      const Eigen::Vector3d off(0, k == 0 ? dy : 0.0, prev == "root" ? 0.0 : 0.25);
      b.AddJoint(Revolute("q" + std::to_string(joint), prev, link, off, kAxes[joint % 3], M_PI));
      ++joint;
      prev = link;
    }
    return prev;
  };
  const std::string trunk = segment("root", 0.0);
  for (double dy : {0.15, -0.15}) {
    const std::string branch = segment(trunk, dy);
    if (levels == 1) {
      b.AddFrame("leaf" + std::to_string(leaf++), branch,
                 Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.25)));
      continue;
    }
    for (double dy2 : {0.1, -0.1}) {
      const std::string twig = segment(branch, dy2);
      b.AddFrame("leaf" + std::to_string(leaf++), twig,
                 Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.25)));
    }
  }
  return std::make_shared<const Skeleton>(b.Build());
}

double FitGrowthExponent(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!(x[i] > 0) || !(y[i] > 0) || !std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
    ++m;
  }
  if (m < 2) return NAN;
  const double den = m * sxx - sx * sx;
  if (!(std::abs(den) > 1e-300)) return NAN;
  return (m * sxy - sx * sy) / den;
}

ScalingReport RunScaling(const ScalingOptions& o, std::ostream* progress) {
  ScalingReport rep;
  rep.options = o;
  const std::vector<std::string> solvers = ScalingSolvers(o);
  auto say = [&](const std::string& what, const ScalingSeries& s) {
    if (!progress) return;
    char b[200];
    std::snprintf(b, sizeof(b), "%s %-14s exponent(solve) %.2f exponent(iteration) %.2f\n",
                  what.c_str(), s.solver.c_str(), s.exponent_solve, s.exponent_iteration);
    *progress << b << std::flush;
  };

  // 1. Chains: the same targets for every solver.
  std::vector<std::vector<std::unique_ptr<Problem>>> chain_problems;
  std::vector<int> chain_dofs;
  for (int n : o.chain_sizes) {
    auto sk = MakeSpatialChain(n);
    Kinematics kin(*sk);
    std::mt19937_64 rng(o.seed + static_cast<std::uint64_t>(n));
    const FrameId tip = sk->GetFrame("tip");
    std::vector<std::unique_ptr<Problem>> ps;
    for (int t = 0; t < o.trials; ++t) {
      kin.Update(RandomWithin(*sk, rng));
      auto p = std::make_unique<Problem>(sk);
      if (n >= 6) {
        p->AddGoal(std::make_shared<PoseGoal>(*sk, tip, kin.FramePose(tip)));
      } else {
        p->AddGoal(std::make_shared<PositionGoal>(*sk, tip, kin.FramePosition(tip)));
      }
      ps.push_back(std::move(p));
    }
    chain_problems.push_back(std::move(ps));
    chain_dofs.push_back(n);
  }
  for (const std::string& s : solvers) {
    ScalingSeries series;
    series.solver = s;
    for (size_t i = 0; i < chain_problems.size(); ++i) {
      ScalingPoint p = TimeSolves(s, chain_dofs[i], chain_problems[i], o);
      p.dof = chain_dofs[i];
      series.points.push_back(p);
    }
    Fit(&series);
    say("chains", series);
    rep.chains.push_back(std::move(series));
  }

  // 2. Atlas with 1..5 goals.
  if (!o.atlas_path.empty()) {
    UrdfOptions uo;
    uo.floating_base = true;
    auto loaded = LoadUrdfFile(o.atlas_path, uo);
    if (!loaded.ok()) throw std::invalid_argument("atlas_path: " + loaded.error());
    auto sk = std::make_shared<const Skeleton>(std::move(loaded).value());
    const std::vector<std::string> effectors = {"l_foot", "r_foot", "l_hand", "r_hand", "head"};
    Kinematics kin(*sk);
    std::vector<std::vector<std::unique_ptr<Problem>>> problems(effectors.size());
    std::mt19937_64 rng(o.seed + 1000);
    for (int t = 0; t < o.atlas_trials; ++t) {
      kin.Update(RandomWithin(*sk, rng));
      for (size_t k = 1; k <= effectors.size(); ++k) {
        auto p = std::make_unique<Problem>(sk);
        for (size_t e = 0; e < k; ++e) {
          const FrameId f = sk->GetFrame(effectors[e]);
          p->AddGoal(std::make_shared<PoseGoal>(*sk, f, kin.FramePose(f)), 1.0, effectors[e]);
        }
        problems[k - 1].push_back(std::move(p));
      }
    }
    for (const std::string& s : solvers) {
      ScalingSeries series;
      series.solver = s;
      for (size_t k = 0; k < problems.size(); ++k) {
        ScalingPoint p = TimeSolves(s, static_cast<double>(k + 1), problems[k], o);
        p.dof = sk->num_dofs();
        series.points.push_back(p);
      }
      Fit(&series);
      say("atlas ", series);
      rep.atlas.push_back(std::move(series));
    }
  }

  // 3. Y and double-Y trees: error against iteration.
  for (int levels : {1, 2}) {
    auto sk = MakeYTree(levels, 4);
    Kinematics kin(*sk);
    std::mt19937_64 rng(o.seed + 2000 + levels);
    const int leaves = levels == 1 ? 2 : 4;
    std::vector<std::unique_ptr<Problem>> ps;
    for (int t = 0; t < o.y_targets; ++t) {
      Eigen::VectorXd q(sk->num_dofs());
      for (int i = 0; i < q.size(); ++i) q[i] = Uniform(rng, -1.0, 1.0);
      kin.Update(q);
      auto p = std::make_unique<Problem>(sk);
      for (int l = 0; l < leaves; ++l) {
        const FrameId f = sk->GetFrame("leaf" + std::to_string(l));
        p->AddGoal(std::make_shared<PositionGoal>(*sk, f, kin.FramePosition(f)));
      }
      ps.push_back(std::move(p));
    }
    (levels == 1 ? rep.y_dofs : rep.double_y_dofs) = sk->num_dofs();
    for (const std::string& s : solvers) {
      ErrorCurve c = TrackError(s, ps, o.y_iterations);
      if (progress) {
        *progress << (levels == 1 ? "y-tree   " : "double-y ") << s << ": error after "
                  << o.y_iterations << " iterations " << c.error.back() << "\n";
      }
      (levels == 1 ? rep.y_tree : rep.double_y_tree).push_back(std::move(c));
    }
  }
  return rep;
}

namespace {

nlohmann::ordered_json SeriesJson(const std::vector<ScalingSeries>& all, const char* x_name) {
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const ScalingSeries& s : all) {
    nlohmann::ordered_json e;
    e["solver"] = s.solver;
    e["exponent_solve"] = std::isfinite(s.exponent_solve) ? nlohmann::ordered_json(s.exponent_solve)
                                                          : nlohmann::ordered_json(nullptr);
    e["exponent_iteration"] = std::isfinite(s.exponent_iteration)
                                  ? nlohmann::ordered_json(s.exponent_iteration)
                                  : nlohmann::ordered_json(nullptr);
    e["points"] = nlohmann::ordered_json::array();
    for (const ScalingPoint& p : s.points) {
      nlohmann::ordered_json q;
      q[x_name] = p.n;
      q["dof"] = p.dof;
      q["trials"] = p.trials;
      q["solved"] = p.solved;
      q["mean_us"] = p.mean_us;
      q["median_us"] = p.median_us;
      q["mean_iterations"] = p.mean_iterations;
      q["us_per_iteration"] = std::isfinite(p.us_per_iteration)
                                  ? nlohmann::ordered_json(p.us_per_iteration)
                                  : nlohmann::ordered_json(nullptr);
      e["points"].push_back(q);
    }
    arr.push_back(e);
  }
  return arr;
}

nlohmann::ordered_json CurvesJson(const std::vector<ErrorCurve>& all) {
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const ErrorCurve& c : all) {
    nlohmann::ordered_json e;
    e["solver"] = c.solver;
    e["error"] = c.error;
    arr.push_back(e);
  }
  return arr;
}

std::vector<PlotSeries> Plot(const std::vector<ScalingSeries>& all, bool per_iteration) {
  std::vector<PlotSeries> out;
  for (const ScalingSeries& s : all) {
    PlotSeries p;
    p.label = s.solver;
    for (const ScalingPoint& q : s.points) {
      p.x.push_back(q.n);
      p.y.push_back(per_iteration ? q.us_per_iteration : q.median_us);
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::string TwoPanels(const std::string& title, const std::vector<ScalingSeries>& all,
                      const std::string& x_label) {
  SvgWriter svg(980, 860);
  SvgStyle bg;
  bg.stroke = "none";
  bg.fill = "white";
  svg.Rect(0, 0, 980, 860, bg);
  SvgTextStyle head;
  head.size = 15;
  head.weight = "bold";
  svg.Text(10, 22, title, head);
  PlotAxes a;
  a.log_x = a.log_y = true;
  a.x_label = x_label;
  a.title = "median time per solve (us)";
  a.y_label = "us per solve";
  DrawLinePlot(&svg, 0, 30, 980, 410, a, Plot(all, false));
  a.title = "time per iteration (us)";
  a.y_label = "us per iteration";
  DrawLinePlot(&svg, 0, 445, 980, 410, a, Plot(all, true));
  return svg.str();
}

std::string Num(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

}  // namespace

nlohmann::ordered_json ToJson(const ScalingReport& r) {
  nlohmann::ordered_json j;
  j["trials"] = r.options.trials;
  j["atlas_trials"] = r.options.atlas_trials;
  j["timeout_ms"] = r.options.timeout_s * 1e3;
  j["seed"] = r.options.seed;
  j["chains"] = SeriesJson(r.chains, "n");
  j["atlas"] = SeriesJson(r.atlas, "goals");
  j["y_tree"] = {{"dof", r.y_dofs}, {"curves", CurvesJson(r.y_tree)}};
  j["double_y_tree"] = {{"dof", r.double_y_dofs}, {"curves", CurvesJson(r.double_y_tree)}};
  return j;
}

std::string ChainsSvg(const ScalingReport& r) {
  return TwoPanels(
      "spatial chains of n revolute DOF (position goal for n < 6, pose goal for n >= 6)", r.chains,
      "n (DOF, log scale)");
}

std::string AtlasSvg(const ScalingReport& r) {
  return TwoPanels("Atlas (floating base + 30 DOF) with k simultaneous pose goals", r.atlas,
                   "k (goals: l_foot, r_foot, l_hand, r_hand, head; log scale)");
}

std::string YTreesSvg(const ScalingReport& r) {
  SvgWriter svg(980, 860);
  SvgStyle bg;
  bg.stroke = "none";
  bg.fill = "white";
  svg.Rect(0, 0, 980, 860, bg);
  auto series = [](const std::vector<ErrorCurve>& cs) {
    std::vector<PlotSeries> out;
    for (const ErrorCurve& c : cs) {
      PlotSeries p;
      p.label = c.solver;
      p.markers = false;
      for (size_t k = 0; k < c.error.size(); ++k) {
        p.x.push_back(static_cast<double>(k));
        p.y.push_back(std::max(c.error[k], 1e-12));
      }
      out.push_back(std::move(p));
    }
    return out;
  };
  PlotAxes a;
  a.log_y = true;
  a.x_label = "iteration (one attempt, no restarts)";
  a.y_label = "median total position error |r| (m)";
  a.title = "Buss & Kim Y tree (" + std::to_string(r.y_dofs) + " DOF, 2 position targets)";
  DrawLinePlot(&svg, 0, 5, 980, 420, a, series(r.y_tree));
  a.title = "double-Y tree (" + std::to_string(r.double_y_dofs) + " DOF, 4 position targets)";
  DrawLinePlot(&svg, 0, 435, 980, 420, a, series(r.double_y_tree));
  return svg.str();
}

std::string ToMarkdown(const ScalingReport& r) {
  std::ostringstream md;
  auto table = [&](const std::vector<ScalingSeries>& all, const std::string& x_name) {
    if (all.empty()) return;
    md << "| solver |";
    for (const ScalingPoint& p : all.front().points) md << " " << x_name << " = " << p.n << " |";
    md << " exponent (solve) | exponent (iteration) |\n|---|";
    for (size_t i = 0; i < all.front().points.size() + 2; ++i) md << "---|";
    md << "\n";
    for (const ScalingSeries& s : all) {
      md << "| " << s.solver << " |";
      for (const ScalingPoint& p : s.points) {
        md << " " << Num("%.0f", p.median_us) << " / " << Num("%.0f", p.mean_us) << " us, "
           << Num("%.2f", p.us_per_iteration) << " us/it, " << p.solved << "/" << p.trials << " |";
      }
      md << " " << Num("%.2f", s.exponent_solve) << " | " << Num("%.2f", s.exponent_iteration)
         << " |\n";
    }
  };
  md << "### Chains of n revolute DOF\n\n"
     << "Median / mean time per solve (a failure counts at the time it stopped, about the "
     << Num("%g", r.options.timeout_s * 1e3)
     << " ms cap), median time per iteration, solved/trials; growth exponent p of "
        "time ~ c n^p (least squares in log-log over the sizes).\n\n";
  table(r.chains, "n");
  if (!r.atlas.empty()) {
    md << "\n### Atlas with k simultaneous pose goals\n\n"
       << "Goals in order l_foot, r_foot, l_hand, r_hand, head; floating base + 30 DOF; "
          "exponent against k; "
       << (r.atlas.front().points.empty() ? 0 : r.atlas.front().points.front().trials)
       << " targets per k. Cells as above.\n\n";
    table(r.atlas, "k");
  }
  auto curves = [&](const std::vector<ErrorCurve>& cs, const std::string& name, int dof) {
    if (cs.empty()) return;
    const size_t K = cs.front().error.size() - 1;
    md << "\n### " << name << " (" << dof << " DOF): error against iteration\n\n"
       << "| method | median error at 0 | after 10 | after 50 | after " << K
       << " | first iteration below 1e-5 m |\n|---|---|---|---|---|---|\n";
    for (const ErrorCurve& c : cs) {
      int first = -1;
      for (size_t k = 0; k < c.error.size(); ++k) {
        if (c.error[k] < 1e-5) {
          first = static_cast<int>(k);
          break;
        }
      }
      auto at = [&](size_t k) { return Num("%.2e", c.error[std::min(k, K)]); };
      md << "| " << c.solver << " | " << at(0) << " | " << at(10) << " | " << at(50) << " | "
         << at(K) << " | "
         << (first < 0 ? std::string("not within ") + std::to_string(K) : std::to_string(first))
         << " |\n";
    }
  };
  curves(r.y_tree, "Y tree", r.y_dofs);
  curves(r.double_y_tree, "Double-Y tree", r.double_y_dofs);
  return md.str();
}

}  // namespace ikopt::bench
