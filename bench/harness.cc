// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "bench/harness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bench/kdl_solvers.h"
#include "io/default_model.h"
#include "io/urdf_loader.h"
#include "objectives/pose_goal.h"
#include "skeleton/kinematics.h"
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

// The chain, its DOF and the frames, shared by every solver of a run.
struct Chain {
  std::shared_ptr<const Skeleton> skeleton;
  std::string urdf_xml, source;
  FrameId base, tip;
  std::vector<int> dofs;   // chain DOF indices in q, ascending (= chain order)
  Eigen::VectorXd q_mid;   // full mid-limit configuration
  Eigen::Isometry3d X_WB;  // base pose at q_mid (fixed: everything above is locked)
};

// Pose errors of the tip at chain values q_chain against X_BT.
void Errors(const Chain& c, Kinematics* kin, const Eigen::VectorXd& q_chain,
            const Eigen::Isometry3d& X_BT, SolveRecord* rec) {
  Eigen::VectorXd q = c.q_mid;
  for (size_t k = 0; k < c.dofs.size(); ++k) q[c.dofs[k]] = q_chain[k];
  kin->Update(q);
  const Eigen::Isometry3d X_BE = c.X_WB.inverse() * kin->FramePose(c.tip);
  rec->position_error = (X_BE.translation() - X_BT.translation()).norm();
  rec->rotation_error = Eigen::AngleAxisd(X_BT.linear().transpose() * X_BE.linear()).angle();
  const Skeleton& sk = *c.skeleton;
  rec->outside_limits = false;
  for (size_t k = 0; k < c.dofs.size(); ++k) {
    const int i = c.dofs[k];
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
  c.base = *fb;
  c.tip = *ft;
  try {
    c.dofs = sk.DofsBetween(c.base, c.tip);
  } catch (const std::invalid_argument& e) {
    return E::Error("--base/--tip: " + std::string(e.what()));
  }
  if (c.dofs.empty())
    return E::Error("--base/--tip: no DOF between '" + base + "' and '" + tip + "'");
  c.q_mid = sk.MidConfiguration();
  Kinematics kin(sk);
  kin.Update(c.q_mid);
  c.X_WB = kin.FramePose(c.base);

  BenchReport report;
  report.model = sk.name();
  report.base = base;
  report.tip = tip;
  report.dof = static_cast<int>(c.dofs.size());
  report.trials = o.trials;
  report.eps = o.eps;
  report.timeout_s = o.timeout_s;
  report.max_restarts = o.max_restarts;
  report.seed = o.seed;
  for (int i : c.dofs) report.joint_names.push_back(sk.dof_name(i));

  // Targets.
  std::mt19937_64 rng(o.seed);
  const int n = static_cast<int>(c.dofs.size());
  report.targets.reserve(o.trials);
  for (int t = 0; t < o.trials; ++t) {
    Eigen::VectorXd q = c.q_mid;
    for (int i : c.dofs) {
      double lo = sk.lower_limits()[i], hi = sk.upper_limits()[i];
      const double span = sk.dof_is_translation(i) ? 1.0 : M_PI;
      if (!std::isfinite(lo)) lo = -span;
      if (!std::isfinite(hi)) hi = span;
      q[i] = Uniform(rng, lo, hi);
    }
    kin.Update(q);
    report.targets.push_back(c.X_WB.inverse() * kin.FramePose(c.tip));
  }
  Eigen::VectorXd seed_chain(n);
  for (int k = 0; k < n; ++k) seed_chain[k] = c.q_mid[c.dofs[k]];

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
        if (o.keep_answers) rec.q = q_chain;
      }
    } else {
      std::unique_ptr<Solver> solver = MakeSolver(name);
      if (!solver) return E::Error("--solvers: unknown solver '" + name + "'");
      Problem problem(c.skeleton);
      for (int i = 0; i < sk.num_dofs(); ++i) {
        if (std::find(c.dofs.begin(), c.dofs.end(), i) == c.dofs.end()) {
          problem.bounds().Lock(sk, sk.dof_name(i), c.q_mid[i]);
        }
      }
      problem.AddGoal(std::make_shared<PoseGoal>(sk, c.tip, c.X_WB * report.targets[0]), 1.0,
                      "tip");
      problem.set_seed(c.q_mid);
      SolverOptions so;
      so.position_tolerance = o.eps;
      so.rotation_tolerance = o.eps;
      if (budgeted) {
        so.max_iterations = kBudgetIterationsPerAttempt;
        so.max_restarts = o.max_restarts;
      } else {
        so.time_limit_s = o.timeout_s;
        so.max_restarts = 1000000;  // the time cap is the limit, as in TRAC-IK's protocol
      }
      Eigen::VectorXd q_chain(n);
      for (int t = 0; t < o.trials; ++t) {
        SolveRecord& rec = rep.records[t];
        rec.trial = t;
        problem.mutable_terms()[0].objective =
            std::make_shared<PoseGoal>(sk, c.tip, c.X_WB * report.targets[t]);
        so.seed = o.seed + static_cast<std::uint64_t>(t);
        const auto t0 = Clock::now();
        const SolveResult res = solver->Solve(problem, so);
        const auto t1 = Clock::now();
        rec.time_us = ElapsedUs(t0, t1);
        for (int k = 0; k < n; ++k) q_chain[k] = res.q[c.dofs[k]];
        Errors(c, &kin, q_chain, report.targets[t], &rec);
        rec.success = rec.position_error < o.eps && rec.rotation_error < o.eps;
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
  if (r.max_restarts >= 0) return "budget " + std::to_string(r.max_restarts) + " restarts";
  return "cap " + Fmt("%g", r.timeout_s * 1e3) + " ms";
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

// ---- plots ------------------------------------------------------------------------------

std::string PlotColor(int i) {
  static const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                   "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939",
                                   "#8c6d31", "#843c39", "#7b4173", "#3182bd"};
  const int n = static_cast<int>(sizeof(kPalette) / sizeof(kPalette[0]));
  return kPalette[((i % n) + n) % n];
}

namespace {

// Ticks of an axis: decades on log axes, 1-2-5 steps on linear ones.
std::vector<double> Ticks(double lo, double hi, bool log) {
  std::vector<double> t;
  if (log) {
    for (double e = std::floor(std::log10(lo)); e <= std::ceil(std::log10(hi)) + 1e-9; e += 1.0) {
      const double v = std::pow(10.0, e);
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) t.push_back(v);
    }
    return t;
  }
  const double span = hi - lo;
  if (!(span > 0)) return {lo};
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) {
    t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  }
  return t;
}

std::string TickLabel(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%g", v);
  return b;
}

void Range(const std::vector<PlotSeries>& s, bool x, bool log, double* lo, double* hi) {
  double a = INFINITY, b = -INFINITY;
  for (const PlotSeries& p : s) {
    for (double v : x ? p.x : p.y) {
      if (!std::isfinite(v) || (log && v <= 0)) continue;
      a = std::min(a, v);
      b = std::max(b, v);
    }
  }
  if (!std::isfinite(a)) {
    a = log ? 1.0 : 0.0;
    b = log ? 10.0 : 1.0;
  }
  if (log) {
    a = std::pow(10.0, std::floor(std::log10(a)));
    b = std::pow(10.0, std::ceil(std::log10(b)));
    if (b <= a) b = a * 10;
  } else if (b <= a) {
    b = a + 1.0;
  }
  if (std::isnan(*lo)) *lo = a;
  if (std::isnan(*hi)) *hi = b;
}

}  // namespace

void DrawLinePlot(SvgWriter* svg, double x, double y, double w, double h, const PlotAxes& ax,
                  const std::vector<PlotSeries>& series) {
  double x0 = ax.x_min, x1 = ax.x_max, y0 = ax.y_min, y1 = ax.y_max;
  Range(series, true, ax.log_x, &x0, &x1);
  Range(series, false, ax.log_y, &y0, &y1);
  // Plot area inside the panel: margins for labels and the legend on the right.
  const double left = x + 62, right = x + w - 150, top = y + 28, bottom = y + h - 42;
  auto X = [&](double v) {
    const double t = ax.log_x ? (std::log10(v) - std::log10(x0)) / (std::log10(x1) - std::log10(x0))
                              : (v - x0) / (x1 - x0);
    return left + t * (right - left);
  };
  auto Y = [&](double v) {
    const double t = ax.log_y ? (std::log10(v) - std::log10(y0)) / (std::log10(y1) - std::log10(y0))
                              : (v - y0) / (y1 - y0);
    return bottom - t * (bottom - top);
  };
  SvgStyle frame;
  frame.stroke = "#333";
  SvgStyle grid;
  grid.stroke = "#ddd";
  grid.stroke_width = 0.7;
  SvgTextStyle title;
  title.size = 14;
  title.weight = "bold";
  svg->Text(left, y + 18, ax.title, title);
  SvgTextStyle small;
  small.size = 10;
  small.anchor = "middle";
  for (double t : Ticks(x0, x1, ax.log_x)) {
    svg->Line(X(t), top, X(t), bottom, grid);
    svg->Text(X(t), bottom + 14, TickLabel(t), small);
  }
  small.anchor = "end";
  for (double t : Ticks(y0, y1, ax.log_y)) {
    svg->Line(left, Y(t), right, Y(t), grid);
    svg->Text(left - 4, Y(t) + 3, TickLabel(t), small);
  }
  svg->Rect(left, top, right - left, bottom - top, frame);
  SvgTextStyle label;
  label.size = 11;
  label.anchor = "middle";
  svg->Text(0.5 * (left + right), bottom + 32, ax.x_label, label);
  label.rotate_deg = -90;
  svg->Text(x + 14, 0.5 * (top + bottom), ax.y_label, label);
  auto inside = [&](double vx, double vy) {
    if (!std::isfinite(vx) || !std::isfinite(vy)) return false;
    if ((ax.log_x && vx <= 0) || (ax.log_y && vy <= 0)) return false;
    return vx >= x0 * (1 - 1e-12) - 1e-300 && vx <= x1 * (1 + 1e-12) + 1e-300 &&
           vy >= std::min(y0, y1) - 1e-12 * std::abs(y1 - y0) &&
           vy <= std::max(y0, y1) + 1e-12 * std::abs(y1 - y0);
  };
  SvgTextStyle legend;
  legend.size = 10;
  for (size_t s = 0; s < series.size(); ++s) {
    const PlotSeries& p = series[s];
    SvgStyle st;
    st.stroke = PlotColor(static_cast<int>(s));
    st.stroke_width = 1.6;
    if (s >= 8) st.dash = s >= 16 ? "2 2" : "6 3";  // tell repeated hues apart
    std::vector<Eigen::Vector2d> pts;
    for (size_t i = 0; i < p.x.size() && i < p.y.size(); ++i) {
      if (inside(p.x[i], p.y[i])) pts.emplace_back(X(p.x[i]), Y(p.y[i]));
    }
    svg->Polyline(pts, st);
    if (p.markers && pts.size() <= 40) {
      SvgStyle dot;
      dot.stroke = "none";
      dot.fill = st.stroke;
      for (const auto& q : pts) svg->Circle(q.x(), q.y(), 2.5, dot);
    }
    const double ly = top + 6 + 15 * static_cast<double>(s);
    svg->Line(right + 10, ly, right + 30, ly, st);
    svg->Text(right + 34, ly + 3.5, p.label, legend);
  }
}

void DrawBarChart(SvgWriter* svg, double x, double y, double w, double h, const std::string& title,
                  const std::vector<std::string>& labels, const std::vector<double>& values,
                  const std::string& value_format, bool log_scale) {
  const double left = x + 110, right = x + w - 70, top = y + 28, bottom = y + h - 8;
  SvgTextStyle ts;
  ts.size = 14;
  ts.weight = "bold";
  svg->Text(x + 4, y + 18, title, ts);
  double vmax = 0.0, vmin = INFINITY;
  for (double v : values) {
    if (std::isfinite(v)) vmax = std::max(vmax, v);
    if (std::isfinite(v) && v > 0) vmin = std::min(vmin, v);
  }
  if (!(vmax > 0)) vmax = 1.0;
  double lmin = 0, lmax = 1;
  if (log_scale) {
    lmin = std::floor(std::log10(std::isfinite(vmin) ? vmin : 1.0));
    lmax = std::ceil(std::log10(vmax));
    if (lmax <= lmin) lmax = lmin + 1;
  }
  auto L = [&](double v) {
    if (!std::isfinite(v) || v <= 0) return 0.0;
    if (!log_scale) return (right - left) * v / vmax;
    return (right - left) * std::max(0.0, (std::log10(v) - lmin + 0.15) / (lmax - lmin + 0.15));
  };
  const int n = static_cast<int>(labels.size());
  const double row = n ? (bottom - top) / n : 0.0;
  SvgTextStyle lab;
  lab.size = 10;
  lab.anchor = "end";
  SvgTextStyle val;
  val.size = 10;
  for (int i = 0; i < n; ++i) {
    const double cy = top + row * (i + 0.5);
    SvgStyle bar;
    bar.stroke = "none";
    bar.fill = PlotColor(i);
    const double v = i < static_cast<int>(values.size()) ? values[i] : 0.0;
    svg->Rect(left, cy - 0.35 * row, L(v), 0.7 * row, bar);
    svg->Text(left - 5, cy + 3.5, labels[i], lab);
    char b[64];
    std::snprintf(b, sizeof(b), value_format.c_str(), v);
    svg->Text(left + L(v) + 4, cy + 3.5, b, val);
  }
  SvgStyle axis;
  axis.stroke = "#333";
  svg->Line(left, top, left, bottom, axis);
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
