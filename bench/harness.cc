// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "bench/harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bench/kdl_solvers.h"
#include "io/default_model.h"
#include "io/urdf_loader.h"
#include "render/bar_chart.h"
#include "render/line_plot.h"
#include "skeleton/kinematics.h"
#include "solver/chain_problem.h"
#include "solver/solver.h"

namespace ikopt::bench {

std::vector<std::string> AllSolverNames() {
  std::vector<std::string> names = SolverNames();
  for (const std::string& k : KdlSolverNames()) names.push_back(k);
  return names;
}

std::vector<std::string> ResolveSolverNames(const std::vector<std::string>& requested,
                                            const std::vector<std::string>& excluded) {
  const std::vector<std::string> all = AllSolverNames();
  std::vector<std::string> out = {"default"};
  auto add = [&](const std::string& n) {
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  };
  for (const std::string& n : requested) {
    if (n.empty()) continue;
    if (n == "all") {
      for (const std::string& a : all) add(a);
      continue;
    }
    if (std::find(all.begin(), all.end(), n) == all.end()) {
      std::string list;
      for (const std::string& a : all) list += (list.empty() ? "" : ", ") + a;
      throw std::invalid_argument("--solvers: unknown solver '" + n + "' (known: all, " + list +
                                  ")");
    }
    add(n);
  }
  for (const std::string& n : excluded) {
    if (n.empty() || n == "default") continue;
    if (std::find(all.begin(), all.end(), n) == all.end()) {
      throw std::invalid_argument("--exclude: unknown solver '" + n + "'");
    }
    out.erase(std::remove(out.begin(), out.end(), n), out.end());
  }
  return out;
}

void Summarize(const std::vector<SolveRecord>& records, SolverReport* rep) {
  const int n = static_cast<int>(records.size());
  rep->solved = 0;
  rep->limit_violations = 0;
  rep->rejected_answers = 0;
  rep->max_pos_err = rep->max_rot_err = 0.0;
  rep->mean_us = rep->median_us = rep->p99_us = 0.0;
  rep->solve_rate = 0.0;
  if (n == 0) return;
  std::vector<double> t;
  t.reserve(n);
  double sum = 0.0;
  for (const SolveRecord& r : records) {
    t.push_back(r.time_us);
    sum += r.time_us;
    if (r.outside_limits) ++rep->limit_violations;
    if (r.rejected) ++rep->rejected_answers;
    if (r.success) {
      ++rep->solved;
      rep->max_pos_err = std::max(rep->max_pos_err, r.position_error);
      rep->max_rot_err = std::max(rep->max_rot_err, r.rotation_error);
    }
  }
  std::sort(t.begin(), t.end());
  rep->solve_rate = static_cast<double>(rep->solved) / n;
  rep->mean_us = sum / n;
  rep->median_us = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  // Nearest-rank 99th percentile.
  const int rank = static_cast<int>(std::ceil(0.99 * n));
  rep->p99_us = t[std::clamp(rank - 1, 0, n - 1)];
}

namespace {

using Clock = std::chrono::steady_clock;

double ElapsedUs(Clock::time_point t0, Clock::time_point t1) {
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + u * (hi - lo);
}

Expected<std::string> ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Expected<std::string>::Error(path + ": cannot open file");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The model and the chain (solver/chain_problem.h: the problem, the errors), shared by every
// solver of a run.
struct Chain {
  std::shared_ptr<const Skeleton> skeleton;
  std::string urdf_xml, source;
  std::optional<ChainProblem> problem;
};

// Pose errors of the tip at chain values q_chain against X_BT, and the limit check.
void Errors(const Chain& c, Kinematics* kin, const Eigen::VectorXd& q_chain,
            const Eigen::Isometry3d& X_BT, SolveRecord* rec) {
  const ChainErrors e = c.problem->Errors(q_chain, X_BT, kin);
  rec->position_error = e.position;
  rec->rotation_error = e.rotation;
  const Skeleton& sk = *c.skeleton;
  const std::vector<int>& dofs = c.problem->dofs();
  rec->outside_limits = false;
  for (size_t k = 0; k < dofs.size(); ++k) {
    const int i = dofs[k];
    if (!(q_chain[k] >= sk.lower_limits()[i] && q_chain[k] <= sk.upper_limits()[i])) {
      rec->outside_limits = true;
    }
  }
}

}  // namespace

Expected<BenchReport> RunBench(const BenchOptions& o, std::ostream* progress) {
  using E = Expected<BenchReport>;
  if (o.trials <= 0) return E::Error("--trials: must be > 0");
  if (!std::isfinite(o.timeout_s) || !(o.timeout_s > 0.0)) {
    return E::Error("--timeout-ms: must be > 0");
  }
  if (!std::isfinite(o.eps) || !(o.eps > 0.0)) return E::Error("--eps: must be > 0");
  if (!std::isfinite(o.posture_weight) || o.posture_weight < 0.0) {
    return E::Error("--posture: must be finite and >= 0");
  }
  if (o.max_restarts < -1) return E::Error("max_restarts: must be >= 0, or -1 for the time cap");
  const bool budgeted = o.max_restarts >= 0;
  std::vector<std::string> names;
  try {
    names = ResolveSolverNames(o.solvers, o.exclude);
  } catch (const std::invalid_argument& e) {
    return E::Error(e.what());
  }

  Chain c;
  UrdfOptions uo;
  uo.floating_base = o.floating_base;
  if (o.model_path.empty()) {
    c.skeleton = std::make_shared<const Skeleton>(LoadDefaultModel(uo));
    c.urdf_xml = DefaultModelUrdf();
    c.source = "embedded default model";
  } else {
    auto sk = LoadUrdfFile(o.model_path, uo);
    if (!sk.ok()) return E::Error("--model " + sk.error());
    c.skeleton = std::make_shared<const Skeleton>(std::move(sk).value());
    auto text = ReadFile(o.model_path);
    if (!text.ok()) return E::Error("--model " + text.error());
    c.urdf_xml = text.value();
    c.source = o.model_path;
  }
  const Skeleton& sk = *c.skeleton;
  std::string base = o.base, tip = o.tip;
  if (base.empty() && sk.FindFrame("panda_link0")) base = "panda_link0";
  if (tip.empty() && sk.FindFrame("panda_link8")) tip = "panda_link8";
  if (base.empty()) return E::Error("--base: required for this model (no panda_link0)");
  if (tip.empty()) return E::Error("--tip: required for this model (no panda_link8)");
  const auto fb = sk.FindFrame(base), ft = sk.FindFrame(tip);
  if (!fb) return E::Error("--base: no frame '" + base + "' in the model");
  if (!ft) return E::Error("--tip: no frame '" + tip + "' in the model");
  try {
    c.problem.emplace(c.skeleton, *fb, *ft, o.posture_weight, "--base/--tip");
  } catch (const std::invalid_argument& e) {
    return E::Error(e.what());
  }
  const ChainProblem& chain = *c.problem;
  const std::vector<int>& dofs = chain.dofs();
  Kinematics kin(sk);

  BenchReport report;
  report.model = sk.name();
  report.base = base;
  report.tip = tip;
  report.dof = chain.num_dofs();
  report.trials = o.trials;
  report.eps = o.eps;
  report.posture_weight = o.posture_weight;
  report.priorities = o.priorities;
  report.timeout_s = o.timeout_s;
  report.max_restarts = o.max_restarts;
  report.seed = o.seed;
  for (int i : dofs) report.joint_names.push_back(sk.dof_name(i));

  // Targets.
  std::mt19937_64 rng(o.seed);
  const int n = chain.num_dofs();
  report.targets.reserve(o.trials);
  Eigen::VectorXd q_target(n);
  Eigen::VectorXd q_full;
  if (o.max_target_draws <= 0) return E::Error("max_target_draws: must be > 0");
  std::map<std::string, int> rejections;  // reason -> draws it rejected, for the current target
  std::string why;
  for (int t = 0; t < o.trials; ++t) {
    rejections.clear();
    for (int draw = 0;; ++draw) {
      if (draw == o.max_target_draws) {
        std::string msg = "target " + std::to_string(t) + ": no acceptable configuration in " +
                          std::to_string(o.max_target_draws) + " draws";
        const auto most = std::max_element(
            rejections.begin(), rejections.end(),
            [](const auto& x, const auto& y) { return x.second < y.second; });
        if (most != rejections.end()) {
          msg += " (most often rejected: " + most->first + ", in " +
                 std::to_string(most->second) + " of them)";
        }
        return E::Error(msg);
      }
      for (int k = 0; k < n; ++k) {
        const int i = dofs[k];
        double lo = sk.lower_limits()[i], hi = sk.upper_limits()[i];
        const double span = sk.dof_is_translation(i) ? 1.0 : M_PI;
        if (!std::isfinite(lo)) lo = -span;
        if (!std::isfinite(hi)) hi = span;
        q_target[k] = Uniform(rng, lo, hi);
      }
      ++report.target_draws;
      if (!o.accept_target) break;
      chain.Full(q_target, &q_full);
      why.clear();
      if (o.accept_target(q_full, &why)) break;
      if (!why.empty()) ++rejections[why];
    }
    report.targets.push_back(chain.TipPose(q_target, &kin));
    report.target_q.push_back(q_target);
  }
  const Eigen::VectorXd seed_chain = chain.ChainValues(chain.q_mid());

  // The KDL chain, built on first use.
  std::unique_ptr<KdlChainModel> kdl_model;
  std::vector<int> kdl_to_chain;  // KDL joint index -> chain index
  for (const std::string& name : names) {
    SolverReport rep;
    rep.solver = name;
    rep.is_default = name == "default";
    rep.records.resize(o.trials);
    KdlMethod km;
    if (ParseKdlMethod(name, &km)) {
      if (!kdl_model) {
        auto m = KdlChainModel::FromUrdf(c.urdf_xml, c.source, base, tip);
        if (!m.ok()) return E::Error(m.error());
        kdl_model = std::make_unique<KdlChainModel>(std::move(m).value());
        if (kdl_model->num_joints() != n) {
          return E::Error(c.source + ": the KDL chain has " +
                          std::to_string(kdl_model->num_joints()) + " joints, ikopt's " +
                          std::to_string(n) + " DOF between '" + base + "' and '" + tip + "'");
        }
        for (const std::string& jn : kdl_model->joint_names()) {
          auto it = std::find(report.joint_names.begin(), report.joint_names.end(), jn);
          if (it == report.joint_names.end()) {
            return E::Error(c.source + ": KDL joint '" + jn + "' is not a chain DOF of ikopt");
          }
          kdl_to_chain.push_back(static_cast<int>(it - report.joint_names.begin()));
        }
      }
      const int kdl_iterations = budgeted ? kBudgetIterationsPerAttempt * (1 + o.max_restarts) : 0;
      KdlSolver solver(*kdl_model, km, o.eps, o.timeout_s, o.seed, kdl_iterations);
      Eigen::VectorXd seed_kdl(n), q_chain(n);
      for (int j = 0; j < n; ++j) seed_kdl[j] = seed_chain[kdl_to_chain[j]];
      for (int t = 0; t < o.trials; ++t) {
        SolveRecord& rec = rep.records[t];
        rec.trial = t;
        const auto t0 = Clock::now();
        const Eigen::VectorXd q_kdl = solver.Solve(report.targets[t], seed_kdl);
        const auto t1 = Clock::now();
        rec.time_us = ElapsedUs(t0, t1);
        for (int j = 0; j < n; ++j) q_chain[kdl_to_chain[j]] = q_kdl[j];
        Errors(c, &kin, q_chain, report.targets[t], &rec);
        rec.success = rec.position_error < o.eps && rec.rotation_error < o.eps;
        if (o.accept_answer) {
          chain.Full(q_chain, &q_full);
          rec.rejected = !o.accept_answer(q_full);
          rec.success = rec.success && !rec.rejected;
        }
        if (o.keep_answers) rec.q = q_chain;
      }
    } else {
      std::unique_ptr<Solver> solver = MakeSolver(name);
      if (!solver) return E::Error("--solvers: unknown solver '" + name + "'");
      Problem problem = chain.MakeProblem(report.targets[0]);
      if (o.extend_problem) o.extend_problem(&problem);
      SolverOptions so = ChainSolverOptions(o.eps, o.timeout_s, o.max_restarts, o.seed);
      so.priorities = o.priorities;
      Eigen::VectorXd q_chain(n);
      // One result for every solve, as a program that solves in a loop would keep it: the
      // solve then allocates nothing once warm (tests/allocation_test.cc), where a result by
      // value costs its own vectors and strings each time (~7 allocations).
      SolveResult res;
      for (int t = 0; t < o.trials; ++t) {
        SolveRecord& rec = rep.records[t];
        rec.trial = t;
        chain.SetTarget(report.targets[t], &problem);
        so.seed = o.seed + static_cast<std::uint64_t>(t);
        const auto t0 = Clock::now();
        solver->Solve(problem, so, &res);
        const auto t1 = Clock::now();
        rec.time_us = ElapsedUs(t0, t1);
        for (int k = 0; k < n; ++k) q_chain[k] = res.q[dofs[k]];
        Errors(c, &kin, q_chain, report.targets[t], &rec);
        rec.success = rec.position_error < o.eps && rec.rotation_error < o.eps;
        if (o.accept_answer) {
          chain.Full(q_chain, &q_full);
          rec.rejected = !o.accept_answer(q_full);
          rec.success = rec.success && !rec.rejected;
        }
        if (o.keep_answers) rec.q = q_chain;
      }
    }
    Summarize(rep.records, &rep);
    if (progress) {
      char line[256];
      std::snprintf(line, sizeof(line), "%-14s solved %d/%d (%.2f%%), mean %.1f us\n", name.c_str(),
                    rep.solved, o.trials, 100.0 * rep.solve_rate, rep.mean_us);
      *progress << line << std::flush;
    }
    report.results.push_back(std::move(rep));
  }
  return report;
}

nlohmann::ordered_json ToJson(const BenchReport& r) {
  nlohmann::ordered_json j;
  j["model"] = r.model;
  j["dof"] = r.dof;
  j["trials"] = r.trials;
  j["posture_weight"] = r.posture_weight;
  j["priorities"] = PrioritiesName(r.priorities);
  j["results"] = nlohmann::ordered_json::array();
  for (const SolverReport& s : r.results) {
    nlohmann::ordered_json e;
    e["solver"] = s.solver;
    e["solved"] = s.solved;
    e["solve_rate"] = s.solve_rate;
    e["mean_us"] = s.mean_us;
    e["median_us"] = s.median_us;
    e["p99_us"] = s.p99_us;
    e["max_pos_err"] = s.max_pos_err;
    e["max_rot_err"] = s.max_rot_err;
    e["limit_violations"] = s.limit_violations;
    e["default"] = s.is_default;
    j["results"].push_back(e);
  }
  return j;
}

namespace {

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

// "x N.N": a solver's mean time over the default solver's, measured in the same run ("-" when
// the report has no default row or its mean is 0).
std::string MeanRatio(const BenchReport& r, const SolverReport& s) {
  for (const SolverReport& d : r.results) {
    if (d.is_default && d.mean_us > 0) return Fmt("%.2f", s.mean_us / d.mean_us);
  }
  return "-";
}

// What stops one solve: "cap 5 ms" (TRAC-IK's protocol) or "budget 3 restarts".
std::string StopRule(const BenchReport& r) {
  std::string rule = r.max_restarts >= 0 ? "budget " + std::to_string(r.max_restarts) + " restarts"
                                         : "cap " + Fmt("%g", r.timeout_s * 1e3) + " ms";
  if (r.posture_weight > 0.0) {
    rule += ", posture preference " + Fmt("%g", r.posture_weight) + " (" +
            PrioritiesName(r.priorities) + ")";
  }
  return rule;
}

// The end of the time axis, us: the cap, or under a budget the slowest solve.
double TimeAxisEndUs(const BenchReport& r) {
  if (r.max_restarts < 0) return r.timeout_s * 1e6;
  double t = 1.0;
  for (const SolverReport& s : r.results) {
    for (const SolveRecord& rec : s.records) t = std::max(t, rec.time_us);
  }
  return t;
}

}  // namespace

std::string ToTable(const BenchReport& r) {
  std::ostringstream out;
  out << "model " << r.model << ", chain " << r.base << " -> " << r.tip << " (" << r.dof
      << " DOF), " << r.trials << " trials, eps " << Fmt("%g", r.eps) << " m / rad, " << StopRule(r)
      << ", seed " << r.seed << "\n";
  const std::vector<std::string> head = {"solver",         "solved",        "rate %", "mean us",
                                         "mean / default", "median us",     "p99 us", "max pos err",
                                         "max rot err",    "outside limits"};
  std::vector<std::vector<std::string>> rows;
  for (const SolverReport& s : r.results) {
    rows.push_back({s.solver + (s.is_default ? " *" : ""), std::to_string(s.solved),
                    Fmt("%.2f", 100.0 * s.solve_rate), Fmt("%.1f", s.mean_us), MeanRatio(r, s),
                    Fmt("%.1f", s.median_us), Fmt("%.1f", s.p99_us), Fmt("%.3e", s.max_pos_err),
                    Fmt("%.3e", s.max_rot_err), std::to_string(s.limit_violations)});
  }
  std::vector<size_t> w(head.size());
  for (size_t k = 0; k < head.size(); ++k) {
    w[k] = head[k].size();
    for (const auto& row : rows) w[k] = std::max(w[k], row[k].size());
  }
  auto print = [&](const std::vector<std::string>& row) {
    for (size_t k = 0; k < row.size(); ++k) {
      out << row[k] << std::string(w[k] - row[k].size() + (k + 1 < row.size() ? 2 : 0), ' ');
    }
    out << "\n";
  };
  print(head);
  size_t total = 0;
  for (size_t k = 0; k < w.size(); ++k) total += w[k] + (k + 1 < w.size() ? 2 : 0);
  out << std::string(total, '-') << "\n";
  for (const auto& row : rows) print(row);
  out << "(* = ikopt's default solver; times include failures; errors over successes)\n";
  return out.str();
}

std::string ToMarkdown(const BenchReport& r) {
  std::ostringstream md;
  md << "#### " << r.model << ": " << r.base << " -> " << r.tip << " (" << r.dof << " DOF), "
     << r.trials << " trials\n\n"
     << "| solver | solved | rate | mean us | mean / default | median us | p99 us | max pos err | "
        "max rot err | outside limits |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SolverReport& s : r.results) {
    md << "| " << (s.is_default ? "**default** (" : "") << (s.is_default ? "ikopt)" : s.solver)
       << " | " << s.solved << "/" << r.trials << " | " << Fmt("%.2f%%", 100.0 * s.solve_rate)
       << " | " << Fmt("%.1f", s.mean_us) << " | " << MeanRatio(r, s) << " | "
       << Fmt("%.1f", s.median_us) << " | " << Fmt("%.1f", s.p99_us) << " | "
       << Fmt("%.3e", s.max_pos_err) << " | " << Fmt("%.3e", s.max_rot_err) << " | "
       << s.limit_violations << " |\n";
  }
  return md.str();
}

std::string ToSummaryCsv(const BenchReport& r) {
  std::ostringstream out;
  out << "solver,solved,solve_rate,mean_us,median_us,p99_us,max_pos_err,max_rot_err,"
         "limit_violations,default\n";
  for (const SolverReport& s : r.results) {
    out << s.solver << "," << s.solved << "," << Fmt("%.6g", s.solve_rate) << ","
        << Fmt("%.6g", s.mean_us) << "," << Fmt("%.6g", s.median_us) << "," << Fmt("%.6g", s.p99_us)
        << "," << Fmt("%.6g", s.max_pos_err) << "," << Fmt("%.6g", s.max_rot_err) << ","
        << s.limit_violations << "," << (s.is_default ? "true" : "false") << "\n";
  }
  return out.str();
}

std::string ToDumpCsv(const BenchReport& r) {
  std::ostringstream out;
  out << "solver,trial,success,x,y,z,qx,qy,qz,qw";
  for (const std::string& j : r.joint_names) out << "," << j;
  out << "\n";
  for (const SolverReport& s : r.results) {
    for (const SolveRecord& rec : s.records) {
      const Eigen::Isometry3d& X = r.targets.at(rec.trial);
      const Eigen::Quaterniond quat(X.linear());
      out << s.solver << "," << rec.trial << "," << (rec.success ? 1 : 0);
      for (double v : {X.translation().x(), X.translation().y(), X.translation().z(), quat.x(),
                       quat.y(), quat.z(), quat.w()}) {
        out << "," << Fmt("%.12g", v);
      }
      for (int k = 0; k < rec.q.size(); ++k) out << "," << Fmt("%.12g", rec.q[k]);
      out << "\n";
    }
  }
  return out.str();
}

std::string ToSvg(const BenchReport& r) {
  const int n = static_cast<int>(r.results.size());
  const double bars_h = 40 + 20.0 * n;
  const double plot_h = 380;
  const double width = 980;
  SvgWriter svg(width, 40 + bars_h + plot_h + 10);
  SvgStyle bg;
  bg.stroke = "none";
  bg.fill = "white";
  svg.Rect(0, 0, svg.width(), svg.height(), bg);
  SvgTextStyle head;
  head.size = 15;
  head.weight = "bold";
  char hdr[512];
  std::snprintf(hdr, sizeof(hdr), "%s, %s -> %s (%d DOF): %d trials, eps %g, %s (TRAC-IK protocol)",
                r.model.c_str(), r.base.c_str(), r.tip.c_str(), r.dof, r.trials, r.eps,
                StopRule(r).c_str());
  svg.Text(10, 22, hdr, head);
  std::vector<std::string> labels;
  std::vector<double> rate, mean;
  for (const SolverReport& s : r.results) {
    labels.push_back(s.solver);
    rate.push_back(100.0 * s.solve_rate);
    mean.push_back(s.mean_us);
  }
  DrawBarChart(&svg, 0, 34, width / 2, bars_h, "solve rate (%)", labels, rate, "%.2f");
  DrawBarChart(&svg, width / 2, 34, width / 2, bars_h, "mean time (us, log scale)", labels, mean,
               "%.1f", true);
  // Share of trials solved within t.
  std::vector<PlotSeries> series;
  const double t_end_us = TimeAxisEndUs(r);
  double t_min = INFINITY;
  for (const SolverReport& s : r.results) {
    PlotSeries p;
    p.label = s.solver;
    p.markers = false;
    std::vector<double> t;
    for (const SolveRecord& rec : s.records) {
      if (rec.success) t.push_back(rec.time_us);
    }
    std::sort(t.begin(), t.end());
    // At most ~250 points per curve (evenly in rank) keeps the file small at N = 10000.
    const size_t step = std::max<size_t>(1, t.size() / 250);
    for (size_t i = 0; i < t.size(); ++i) {
      t_min = std::min(t_min, t[i]);
      if (i % step != 0 && i + 1 != t.size()) continue;
      p.x.push_back(std::max(t[i], 1e-3));
      p.y.push_back(100.0 * static_cast<double>(i + 1) / r.trials);
    }
    if (!t.empty()) {
      p.x.push_back(std::max(t.back(), t_end_us));
      p.y.push_back(p.y.back());
    }
    series.push_back(std::move(p));
  }
  PlotAxes ax;
  ax.title = "share of trials solved within t";
  ax.x_label = "solve time t (us, log scale)";
  ax.y_label = "solved (%)";
  ax.log_x = true;
  ax.y_min = 0;
  ax.y_max = 100;
  ax.x_max = std::pow(10.0, std::ceil(std::log10(t_end_us * 1.0001)));
  if (std::isfinite(t_min))
    ax.x_min = std::pow(10.0, std::floor(std::log10(std::max(t_min, 1e-3))));
  DrawLinePlot(&svg, 0, 40 + bars_h, width, plot_h, ax, series);
  return svg.str();
}

}  // namespace ikopt::bench
