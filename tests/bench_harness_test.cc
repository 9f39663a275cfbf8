// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The bench harness (TRAC-IK protocol): JSON fields and consistency, the dump and summary CSV,
// solver-name resolution, the statistics, KDL's chain and FK against ours, the SVG report.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "bench/harness.h"
#include "bench/kdl_solvers.h"
#include "bench/scaling.h"
#include "io/default_model.h"
#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt::bench {
namespace {

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST(BenchHarness, ResolvesSolverNames) {
  EXPECT_EQ(ResolveSolverNames({"kdl-lma"}), (std::vector<std::string>{"default", "kdl-lma"}));
  EXPECT_EQ(ResolveSolverNames({"kdl-rr", "default", "kdl-rr"}),
            (std::vector<std::string>{"default", "kdl-rr"}));
  const auto all = ResolveSolverNames({"all"});
  EXPECT_EQ(all.front(), "default");
  for (const std::string& n : SolverNames()) {
    EXPECT_EQ(std::count(all.begin(), all.end(), n), 1) << n;
  }
  for (const char* n : {"kdl-nr-jl", "kdl-lma", "kdl-rr", "lm", "jt", "sdls"}) {
    EXPECT_EQ(std::count(all.begin(), all.end(), std::string(n)), 1) << n;
  }
  const auto some = ResolveSolverNames({"all"}, {"jt", "kdl-rr", "default"});
  EXPECT_EQ(some.size(), all.size() - 2);
  EXPECT_EQ(std::count(some.begin(), some.end(), std::string("jt")), 0);
  EXPECT_EQ(some.front(), "default");
  EXPECT_THROW(ResolveSolverNames({"all"}, {"bogus"}), std::invalid_argument);
  try {
    ResolveSolverNames({"default", "nope"});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--solvers"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
  }
}

TEST(BenchHarness, SummarizesTimesAndErrors) {
  std::vector<SolveRecord> recs(100);
  for (int i = 0; i < 100; ++i) {
    recs[i].trial = i;
    recs[i].time_us = 100.0 - i;   // 1..100
    recs[i].success = i % 4 != 0;  // 75 successes
    recs[i].position_error = recs[i].success ? 1e-7 * i : 1.0;
    recs[i].rotation_error = recs[i].success ? 2e-7 * i : 1.0;
    recs[i].outside_limits = i < 3;
  }
  SolverReport r;
  Summarize(recs, &r);
  EXPECT_EQ(r.solved, 75);
  EXPECT_DOUBLE_EQ(r.solve_rate, 0.75);
  EXPECT_DOUBLE_EQ(r.mean_us, 50.5);
  EXPECT_DOUBLE_EQ(r.median_us, 50.5);
  EXPECT_DOUBLE_EQ(r.p99_us, 99.0);
  EXPECT_DOUBLE_EQ(r.max_pos_err, 1e-7 * 99);
  EXPECT_DOUBLE_EQ(r.max_rot_err, 2e-7 * 99);
  EXPECT_EQ(r.limit_violations, 3);
}

TEST(BenchHarness, KdlChainAndFkMatchOursOnThePanda) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::string path = testing::ModelPath("panda/panda.urdf");
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  auto model = KdlChainModel::FromUrdf(ss.str(), path, "panda_link0", "panda_link8");
  ASSERT_TRUE(model.ok()) << model.error();
  const Skeleton sk = testing::LoadModel("panda/panda.urdf");
  const auto dofs = sk.DofsBetween(sk.GetFrame("panda_link0"), sk.GetFrame("panda_link8"));
  ASSERT_EQ(model->num_joints(), static_cast<int>(dofs.size()));
  for (int k = 0; k < model->num_joints(); ++k) {
    EXPECT_EQ(model->joint_names()[k], sk.dof_name(dofs[k]));
    EXPECT_EQ(model->lower()[k], sk.lower_limits()[dofs[k]]);
    EXPECT_EQ(model->upper()[k], sk.upper_limits()[dofs[k]]);
  }
  Kinematics kin(sk);
  std::mt19937_64 rng(3);
  double worst = 0.0;
  for (int t = 0; t < 200; ++t) {
    const Eigen::VectorXd q = testing::RandomConfiguration(sk, rng);
    Eigen::VectorXd qc(dofs.size());
    for (size_t k = 0; k < dofs.size(); ++k) qc[k] = q[dofs[k]];
    kin.Update(q);
    const Eigen::Isometry3d X_ours = kin.FramePose(sk.GetFrame("panda_link0")).inverse() *
                                     kin.FramePose(sk.GetFrame("panda_link8"));
    const Eigen::Isometry3d X_kdl = model->Fk(qc);
    worst = std::max(worst, (X_ours.matrix() - X_kdl.matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
  // Errors name the link at fault.
  auto bad = KdlChainModel::FromUrdf(ss.str(), path, "panda_link0", "no_such_link");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find("no_such_link"), std::string::npos);
  auto reversed = KdlChainModel::FromUrdf(ss.str(), path, "panda_link8", "panda_link0");
  ASSERT_FALSE(reversed.ok());
  EXPECT_NE(reversed.error().find("ancestor"), std::string::npos);
}

TEST(BenchHarness, KdlSolversReachAnEasyTarget) {
  auto model = KdlChainModel::FromUrdf(DefaultModelUrdf(), "default", "panda_link0", "panda_link8");
  ASSERT_TRUE(model.ok()) << model.error();
  Eigen::VectorXd mid = 0.5 * (model->lower() + model->upper());
  Eigen::VectorXd q_target = mid;
  q_target += 0.1 * Eigen::VectorXd::Ones(mid.size());
  const Eigen::Isometry3d X_BT = model->Fk(q_target);
  for (KdlMethod m : {KdlMethod::kNrJl, KdlMethod::kLma, KdlMethod::kNrJlRestarts}) {
    SCOPED_TRACE(KdlMethodName(m));
    KdlSolver solver(*model, m, 1e-5, 0.05, 1, /*max_iterations=*/1000);  // not the clock
    const Eigen::VectorXd q = solver.Solve(X_BT, mid);
    EXPECT_TRUE(solver.last_converged());
    const Eigen::Isometry3d X = model->Fk(q);
    EXPECT_LT((X.translation() - X_BT.translation()).norm(), 1e-5);
    EXPECT_LT(Eigen::AngleAxisd(X_BT.linear().transpose() * X.linear()).angle(), 1e-5);
  }
  EXPECT_THROW(KdlSolver(*model, KdlMethod::kLma, 0.0, 0.005), std::invalid_argument);
  EXPECT_THROW(KdlSolver(*model, KdlMethod::kLma, 1e-5, 0.005, 0, -1), std::invalid_argument);
}

// The runs of these tests are capped by work, not by the clock (BenchOptions::max_restarts), so
// their counts are the same on a loaded machine or a sanitizer build as on an idle one.
constexpr int kRestarts = 10;

class BenchRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    BenchOptions o;
    o.trials = 40;
    o.solvers = {"lm", "dls", "kdl-nr-jl", "kdl-lma", "kdl-rr"};
    o.max_restarts = kRestarts;
    o.seed = 11;
    auto r = RunBench(o);
    ASSERT_TRUE(r.ok()) << r.error();
    report_ = new BenchReport(std::move(r).value());
  }
  static void TearDownTestSuite() {
    delete report_;
    report_ = nullptr;
  }
  static BenchReport* report_;
};
BenchReport* BenchRunTest::report_ = nullptr;

TEST_F(BenchRunTest, JsonHasTheDocumentedFieldsWithConsistentValues) {
  ASSERT_NE(report_, nullptr);
  const nlohmann::ordered_json j = ToJson(*report_);
  EXPECT_EQ(j["model"], "panda");
  EXPECT_EQ(j["dof"], 7);
  EXPECT_EQ(j["trials"], 40);
  ASSERT_TRUE(j["results"].is_array());
  ASSERT_EQ(j["results"].size(), 6u);  // default added first
  int defaults = 0;
  const std::vector<std::string> fields = {
      "solver", "solved",      "solve_rate",  "mean_us",          "median_us",
      "p99_us", "max_pos_err", "max_rot_err", "limit_violations", "default"};
  for (const auto& e : j["results"]) {
    std::vector<std::string> keys;
    for (auto it = e.begin(); it != e.end(); ++it) keys.push_back(it.key());
    EXPECT_EQ(keys, fields);
    const int solved = e["solved"];
    EXPECT_GE(solved, 0);
    EXPECT_LE(solved, 40);
    const double rate = e["solve_rate"];
    EXPECT_GE(rate, 0.0);
    EXPECT_LE(rate, 1.0);
    EXPECT_DOUBLE_EQ(rate, solved / 40.0);
    EXPECT_LE(static_cast<double>(e["median_us"]), static_cast<double>(e["p99_us"]));
    EXPECT_GT(static_cast<double>(e["mean_us"]), 0.0);
    EXPECT_LT(static_cast<double>(e["max_pos_err"]), 1e-5);
    EXPECT_LT(static_cast<double>(e["max_rot_err"]), 1e-5);
    if (e["default"].get<bool>()) {
      ++defaults;
      EXPECT_EQ(e["solver"], "default");
    }
    const std::string name = e["solver"];
    if (name == "default" || name == "lm" || name == "dls" || name == "kdl-nr-jl" ||
        name == "kdl-rr") {
      EXPECT_EQ(e["limit_violations"], 0) << name;  // bounds or clamping keep them inside
    }
  }
  EXPECT_EQ(defaults, 1);
  // Our default solver does solve these (a real check that success is not vacuous): 40 of 40
  // within 10 restarts, one spared for another standard library's last bits of sin and cos.
  EXPECT_GE(static_cast<int>(j["results"][0]["solved"]), 39);
  // So does KDL's NR_JL with random restarts (40 of 40) within the same budget.
  for (const auto& e : j["results"]) {
    if (e["solver"] == "kdl-rr") {
      EXPECT_GE(static_cast<int>(e["solved"]), 38);
    }
  }
}

TEST(BenchHarness, BudgetedRunsAreReproducible) {
  // Under a work budget nothing depends on the clock: two runs give the same answers, bit for
  // bit (times aside).
  BenchOptions o;
  o.trials = 10;
  o.solvers = {"default", "kdl-lma", "kdl-rr"};
  o.max_restarts = 2;
  o.seed = 5;
  const auto a = RunBench(o), b = RunBench(o);
  ASSERT_TRUE(a.ok()) << a.error();
  ASSERT_TRUE(b.ok()) << b.error();
  ASSERT_EQ(a->results.size(), 3u);
  ASSERT_EQ(b->results.size(), 3u);
  for (size_t s = 0; s < a->results.size(); ++s) {
    const SolverReport &x = a->results[s], &y = b->results[s];
    EXPECT_EQ(x.solver, y.solver);
    EXPECT_EQ(x.solved, y.solved) << x.solver;
    ASSERT_EQ(x.records.size(), y.records.size());
    for (size_t t = 0; t < x.records.size(); ++t) {
      EXPECT_EQ(x.records[t].success, y.records[t].success) << x.solver << " trial " << t;
      EXPECT_EQ(x.records[t].q, y.records[t].q) << x.solver << " trial " << t;
    }
  }
}

TEST_F(BenchRunTest, SuccessesAreCheckedAgainstTheTargetsWithKdlFk) {
  ASSERT_NE(report_, nullptr);
  auto model = KdlChainModel::FromUrdf(DefaultModelUrdf(), "default", "panda_link0", "panda_link8");
  ASSERT_TRUE(model.ok());
  for (const SolverReport& s : report_->results) {
    for (const SolveRecord& rec : s.records) {
      ASSERT_EQ(rec.q.size(), 7);
      const Eigen::Isometry3d X = model->Fk(rec.q);
      const Eigen::Isometry3d& T = report_->targets[rec.trial];
      const double dp = (X.translation() - T.translation()).norm();
      const double dr = Eigen::AngleAxisd(T.linear().transpose() * X.linear()).angle();
      EXPECT_NEAR(dp, rec.position_error, 1e-12);
      EXPECT_NEAR(dr, rec.rotation_error, 1e-9);
      EXPECT_EQ(rec.success, dp < 1e-5 && dr < 1e-5) << s.solver << " trial " << rec.trial;
    }
  }
}

TEST_F(BenchRunTest, DumpCsvHasOneRowPerSolveAndNamedColumns) {
  ASSERT_NE(report_, nullptr);
  std::stringstream ss(ToDumpCsv(*report_));
  std::string line;
  ASSERT_TRUE(std::getline(ss, line));
  const auto head = Split(line);
  ASSERT_EQ(head.size(), 17u);
  EXPECT_EQ(head[0], "solver");
  EXPECT_EQ(head[9], "qw");
  EXPECT_EQ(head[10], "panda_joint1");
  EXPECT_EQ(head[16], "panda_joint7");
  int rows = 0;
  while (std::getline(ss, line)) {
    const auto cells = Split(line);
    ASSERT_EQ(cells.size(), 17u) << line;
    // The quaternion is unit.
    const double qn = std::hypot(std::hypot(std::stod(cells[6]), std::stod(cells[7])),
                                 std::hypot(std::stod(cells[8]), std::stod(cells[9])));
    EXPECT_NEAR(qn, 1.0, 1e-9);
    ++rows;
  }
  EXPECT_EQ(rows, 6 * 40);
  const std::string md = ToMarkdown(*report_);
  EXPECT_EQ(Count(md, "\n| "), 7);  // header + 6 solvers
  EXPECT_EQ(Count(md, "**default**"), 1);
  const std::string summary = ToSummaryCsv(*report_);
  EXPECT_EQ(Count(summary, "\n"), 7);
  EXPECT_EQ(Count(summary, ",true\n"), 1);
}

TEST_F(BenchRunTest, TableAndSvgNameEverySolver) {
  ASSERT_NE(report_, nullptr);
  const std::string table = ToTable(*report_);
  const std::string svg = ToSvg(*report_);
  // They say what stopped the solves: the budget here, not a time cap.
  const std::string budget = "budget " + std::to_string(kRestarts) + " restarts";
  EXPECT_NE(table.find(budget), std::string::npos);
  EXPECT_NE(svg.find(budget), std::string::npos);
  for (const SolverReport& s : report_->results) {
    EXPECT_NE(table.find(s.solver), std::string::npos);
    EXPECT_NE(svg.find(">" + s.solver + "<"), std::string::npos) << s.solver;
  }
  EXPECT_EQ(Count(svg, "<svg"), 1);
  EXPECT_EQ(Count(svg, "</svg>"), 1);
  EXPECT_EQ(Count(svg, "<text"), Count(svg, "</text>"));
  EXPECT_EQ(Count(svg, "<g"), Count(svg, "</g>"));
  EXPECT_GE(Count(svg, "<polyline"), 1);
}

TEST(BenchHarness, BadOptionsAreErrorsNamingTheOption) {
  BenchOptions o;
  o.trials = 0;
  auto r = RunBench(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("--trials"), std::string::npos);
  o = {};
  o.trials = 2;
  o.tip = "nope";
  r = RunBench(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("--tip"), std::string::npos);
  o = {};
  o.trials = 2;
  o.solvers = {"bogus"};
  r = RunBench(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("bogus"), std::string::npos);
  o = {};
  o.trials = 2;
  o.model_path = "/nonexistent.urdf";
  r = RunBench(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("--model"), std::string::npos);
  o = {};
  o.trials = 2;
  o.max_restarts = -2;
  r = RunBench(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("max_restarts"), std::string::npos);
}

TEST(BenchHarness, TargetDrawsStopNamingTheCommonestRejection) {
  // A target filter that rejects every draw: after max_target_draws the run is an error that
  // names the reason given most often (here by the sign of joint 1: ~half each way).
  BenchOptions o;
  o.trials = 3;
  o.max_target_draws = 40;
  int calls = 0;
  o.accept_target = [&calls](const Eigen::VectorXd& q, std::string* why) {
    ++calls;
    *why = q[0] < 1.5 ? "low" : "high";  // joint 1 within ±2.9: "low" about 3 draws in 4
    return false;
  };
  const auto r = RunBench(o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(calls, 40);
  EXPECT_NE(r.error().find("target 0: no acceptable configuration in 40 draws (most often "
                           "rejected: low, in "),
            std::string::npos)
      << r.error();
  // Accepting every second draw: the run goes on, and each target is an accepted draw.
  o.accept_target = [&calls](const Eigen::VectorXd&, std::string* why) {
    *why = "odd";
    return ++calls % 2 == 0;
  };
  o.solvers = {"default"};
  calls = 0;
  const auto ok = RunBench(o);
  ASSERT_TRUE(ok.ok()) << ok.error();
  EXPECT_EQ(ok->targets.size(), 3u);
  EXPECT_EQ(ok->target_draws, 6);
  EXPECT_EQ(calls, 6);
}

TEST(BenchHarness, FloatingBaseTreeChainLocksTheRest) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  // Atlas left leg, pelvis -> l_foot with a floating base: 6 DOF, ours solves and stays in
  // the limits.
  BenchOptions o;
  o.model_path = testing::ModelPath("atlas/atlas_minimal_contact.urdf");
  o.floating_base = true;
  o.base = "pelvis";
  o.tip = "l_foot";
  o.trials = 10;
  o.solvers = {"default", "kdl-lma"};
  o.max_restarts = kRestarts;
  auto r = RunBench(o);
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->dof, 6);
  EXPECT_EQ(r->results[0].limit_violations, 0);
  EXPECT_GE(r->results[0].solved, 9);  // 10 of 10
}

TEST(ScalingStudy, FitsGrowthExponents) {
  const std::vector<double> n = {2, 4, 8, 16, 32};
  std::vector<double> cubic, flat;
  for (double x : n) {
    cubic.push_back(3.0 * x * x * x);
    flat.push_back(7.0);
  }
  EXPECT_NEAR(FitGrowthExponent(n, cubic), 3.0, 1e-12);
  EXPECT_NEAR(FitGrowthExponent(n, flat), 0.0, 1e-12);
  // Non-positive or non-finite points are skipped; fewer than two points give NaN.
  EXPECT_NEAR(FitGrowthExponent({1, 2, 4, 8}, {1, 4, NAN, 64}), 2.0, 1e-12);
  EXPECT_TRUE(std::isnan(FitGrowthExponent({1, 2}, {1, 0})));
}

TEST(ScalingStudy, BuildsChainsAndYTrees) {
  for (int n : {2, 7, 64}) {
    const auto sk = MakeSpatialChain(n);
    ASSERT_EQ(sk->num_dofs(), n);
    Kinematics kin(*sk);
    kin.Update(sk->ZeroConfiguration());
    // Straight along x, total length 1 m.
    EXPECT_LT((kin.FramePosition(sk->GetFrame("tip")) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  }
  EXPECT_THROW(MakeSpatialChain(0), std::invalid_argument);
  const auto y = MakeYTree(1, 4), yy = MakeYTree(2, 4);
  EXPECT_EQ(y->num_dofs(), 12);
  EXPECT_EQ(yy->num_dofs(), 28);
  EXPECT_TRUE(y->FindFrame("leaf1").has_value());
  EXPECT_FALSE(y->FindFrame("leaf2").has_value());
  EXPECT_TRUE(yy->FindFrame("leaf3").has_value());
  // The two leaves of the Y are driven by the shared trunk and by their own branch only.
  const auto a = y->SupportingDofs(y->GetFrame("leaf0"));
  const auto b = y->SupportingDofs(y->GetFrame("leaf1"));
  EXPECT_EQ(a.size(), 8u);
  EXPECT_EQ(b.size(), 8u);
  EXPECT_THROW(MakeYTree(3, 4), std::invalid_argument);
}

}  // namespace
}  // namespace ikopt::bench
