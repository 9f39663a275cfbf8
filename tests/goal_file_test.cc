// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The goal-file reader and the pose writer (io/goal_file.h): a full file becomes the Problem it
// describes; bad files give one error naming file, line and JSON path; every JSON example of
// docs/goals.md parses (the document is the contract); a solved pose round-trips.
#include "io/goal_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "io/collision_loader.h"
#include "objectives/banded_goal.h"
#include "solver/solver.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

std::shared_ptr<const Skeleton> Panda() {
  static const auto sk = std::make_shared<const Skeleton>(testing::LoadModel("panda/panda.urdf"));
  return sk;
}

// The shared Panda's collision meshes, for the "collision" goal (io/collision_loader.h).
const GoalFileOptions& PandaCollision() {
  static const GoalFileOptions options = [] {
    GoalFileOptions o;
    auto setup = LoadUrdfCollision(testing::ModelPath("panda/panda.urdf"), *Panda());
    EXPECT_TRUE(setup.ok()) << setup.error();
    if (setup.ok()) {
      o.collision_model = setup->model;
      o.allowed = setup->allowed;
    }
    return o;
  }();
  return options;
}

Expected<GoalFile> Parse(const std::string& text) {
  return ParseGoalFile(text, "test.json", Panda(), PandaCollision());
}

// Expects a parse error equal to `message` (the whole message, file and line included).
void ExpectError(const std::string& text, const std::string& message) {
  const Expected<GoalFile> f = Parse(text);
  ASSERT_FALSE(f.ok()) << "parsed, expected: " << message;
  EXPECT_EQ(f.error(), message);
}

// Expects a parse error containing `part`.
void ExpectErrorContaining(const std::string& text, const std::string& part) {
  const Expected<GoalFile> f = Parse(text);
  ASSERT_FALSE(f.ok()) << "parsed, expected an error containing: " << part;
  EXPECT_NE(f.error().find(part), std::string::npos) << f.error();
}

TEST(GoalFile, ReadsEveryPartOfAProblem) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::string text = R"({
  // comments are allowed
  "description": "reach with a level tool, coupled wrist",
  "goals": [
    {"type": "position", "name": "reach", "frame": "panda_hand", "target": [0.4, 0.1, 0.5],
     "weight": 2.5, "position_tolerance": 1e-4},
    {"type": "direction", "frame": "panda_hand", "axis": [0, 0, 1], "direction": [0, 0, -1],
     "hard": true, "tolerance": 1e-5},
    {"type": "posture", "weight": 0.01, "rotation_tolerance": 0.1}
  ],
  "bounds": {"panda_joint1": [-1.0, null], "panda_joint2": [null, 0.5]},
  "locked": {"panda_joint7": 0.785},
  "linear_constraints": [
    {"name": "wrist", "joints": ["panda_joint5", "panda_joint6"], "coefficients": [1, -2],
     "sense": ">=", "rhs": 0.25},
    {"joints": ["panda_joint3"], "coefficients": [1], "rhs": 0.1}
  ],
  "seed": {"panda_joint4": -1.5},
  "solver": {"name": "lm", "max_iterations": 50, "max_restarts": 7, "seed": 42,
             "mode": "distance", "position_tolerance": 2e-5, "num_solutions": 2,
             "time_limit_s": 0.5}
})";
  const Expected<GoalFile> f = Parse(text);
  ASSERT_TRUE(f.ok()) << f.error();
  const Problem& p = f->problem;
  const Skeleton& sk = p.skeleton();
  ASSERT_EQ(p.terms().size(), 3u);
  EXPECT_EQ(p.terms()[0].name, "reach");
  EXPECT_EQ(p.terms()[0].objective->type(), "position");
  EXPECT_EQ(p.terms()[0].weight, 2.5);
  EXPECT_FALSE(p.terms()[0].hard);
  EXPECT_EQ(p.terms()[0].position_tolerance, 1e-4);
  EXPECT_EQ(p.terms()[0].rotation_tolerance, -1.0);
  EXPECT_EQ(p.terms()[1].objective->type(), "direction");
  EXPECT_TRUE(p.terms()[1].hard);
  EXPECT_EQ(p.terms()[1].hard_tolerance, 1e-5);
  EXPECT_EQ(p.terms()[2].name, "posture#2");
  EXPECT_TRUE(p.terms()[2].objective->is_preference());
  EXPECT_EQ(p.terms()[2].rotation_tolerance, 0.1);

  const int j1 = sk.GetDof("panda_joint1"), j2 = sk.GetDof("panda_joint2");
  const int j7 = sk.GetDof("panda_joint7");
  EXPECT_EQ(p.bounds().lower()[j1], -1.0);
  EXPECT_EQ(p.bounds().upper()[j1], INFINITY);
  EXPECT_EQ(p.bounds().lower()[j2], -INFINITY);
  EXPECT_EQ(p.bounds().upper()[j2], 0.5);
  EXPECT_TRUE(p.bounds().is_locked(j7));
  EXPECT_EQ(p.bounds().lower()[j7], 0.785);

  ASSERT_EQ(p.linear_constraints().all().size(), 2u);
  const LinearConstraint& w = p.linear_constraints().all()[0];
  EXPECT_EQ(w.name, "wrist");
  EXPECT_EQ(w.sense, LinearConstraint::Sense::kLessEqual);  // ≥ is stored as −a·θ ≤ −b
  EXPECT_EQ(w.coeffs, (std::vector<double>{-1.0, 2.0}));
  EXPECT_EQ(w.rhs, -0.25);
  EXPECT_EQ(p.linear_constraints().all()[1].name, "linear#1");
  EXPECT_EQ(p.linear_constraints().all()[1].sense, LinearConstraint::Sense::kEqual);

  Eigen::VectorXd seed = sk.MidConfiguration();
  seed[sk.GetDof("panda_joint4")] = -1.5;
  EXPECT_EQ(p.seed(), seed);

  EXPECT_EQ(f->solver, "lm");
  EXPECT_EQ(f->options.max_iterations, 50);
  EXPECT_EQ(f->options.max_restarts, 7);
  EXPECT_EQ(f->options.seed, 42u);
  EXPECT_EQ(f->options.mode, SolveMode::kDistance);
  EXPECT_EQ(f->options.position_tolerance, 2e-5);
  EXPECT_EQ(f->options.rotation_tolerance, SolverOptions{}.rotation_tolerance);
  EXPECT_EQ(f->options.num_solutions, 2);
  EXPECT_EQ(f->options.time_limit_s, 0.5);
}

TEST(GoalFile, OrientationFormsAgree) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  // The same orientation (a half turn about x) written three ways.
  for (const std::string target :
       {R"({"quaternion_xyzw": [1, 0, 0, 0]})", R"({"rpy": [3.141592653589793, 0, 0]})",
        R"({"matrix": [[1, 0, 0], [0, -1, 0], [0, 0, -1]]})"}) {
    const Expected<GoalFile> f =
        Parse(R"({"goals": [{"type": "orientation", "frame": "panda_link8", "target": )" + target +
              "}]}");
    ASSERT_TRUE(f.ok()) << f.error();
    Kinematics kin(*Panda());
    kin.Update(Panda()->MidConfiguration());
    Eigen::VectorXd r;
    EvaluateObjective(*f->problem.terms()[0].objective, kin, &r, nullptr);
    const Eigen::Matrix3d R_WG =
        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_NEAR(
        r.norm(),
        Eigen::AngleAxisd(R_WG.transpose() * kin.FrameRotation(Panda()->GetFrame("panda_link8")))
            .angle(),
        1e-9)
        << target;
  }
}

TEST(GoalFile, ErrorsNameFileLineAndPath) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  ExpectError(R"({"goals": [
  {"type": "position", "frame": "panda_hand", "target": [0, 0, 0]},
  {"type": "position", "frame": "panda_hand", "target": [0, 0, 0]},
  {"type": "position", "frame": "panda_hand",
   "target": [1, 2]}
]})",
              "test.json:5: goals[2].target: expected 3 numbers");
  ExpectError(
      "{\"goals\": [\n{\"type\": \"aim\", \"frame\": \"panda_hnd\", \"axis\": [0, 0, 1],"
      " \"target\": [1, 0, 0]}]}",
      "test.json:2: goals[0].frame: unknown frame 'panda_hnd'");
  ExpectError(
      "{\"goals\": [{\"type\": \"position\", \"frame\": \"panda_hand\",\n"
      "  \"target\": [0, 0, 0], \"weigth\": 2}]}",
      "test.json:2: goals[0].weigth: unknown key (expected one of: frame, target, point, "
      "type, name, weight, hard, tolerance, position_tolerance, rotation_tolerance, priority, "
      "comment)");
  ExpectError("{\"goals\": [],\n\"seed\": {\"panda_joint1\": 1, \"panda_joint1\": 2}}",
              "test.json:2: seed.panda_joint1: duplicate key");
  ExpectErrorContaining("{\"goals\": [\n  {\"type\": \"position\",, }]}", "test.json:2:");
  ExpectErrorContaining("{\"goals\": [\n  {\"type\": \"position\",, }]}", "invalid JSON");
  ExpectErrorContaining(R"({"goals": [{"type": "reach"}]})",
                        "goals[0].type: unknown goal type 'reach' (known: aim, banded,");
  ExpectError(R"({"bounds": {}})", "test.json:1: goals: missing");
  ExpectError(R"([1, 2])", "test.json:1: expected an object");
  ExpectError(R"({"goals": {}})", "test.json:1: goals: expected an array of goals");
}

TEST(GoalFile, BadValuesAreRejectedWithTheirField) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const std::string pos = R"("type": "position", "frame": "panda_hand", "target": [0, 0, 0])";
  ExpectErrorContaining(R"({"goals": [{)" + pos + R"(, "weight": -1}]})",
                        "goals[0].weight: must be >= 0, got -1");
  ExpectErrorContaining(R"({"goals": [{)" + pos + R"(, "tolerance": 0.1}]})",
                        "goals[0].tolerance: only for hard goals");
  ExpectErrorContaining(R"({"goals": [{)" + pos + R"(, "hard": true, "tolerance": -0.1}]})",
                        "goals[0].tolerance: must be >= 0");
  ExpectErrorContaining(R"({"goals": [{)" + pos + R"(, "position_tolerance": -1}]})",
                        "goals[0].position_tolerance: must be >= 0");
  ExpectErrorContaining(R"({"goals": [{"type": "posture", "hard": true}]})",
                        "goals[0].hard: a preference goal cannot be hard");
  ExpectErrorContaining(
      R"({"goals": [{"type": "aim", "frame": "panda_hand", "axis": [0, 0, 0], "target": [1, 0, 0]}]})",
      "goals[0]: aim.axis: zero-length vector");
  ExpectErrorContaining(
      R"({"goals": [{"type": "position", "frame": "panda_hand", "target": [0, "x", 0]}]})",
      "goals[0].target: expected 3 numbers");
  ExpectErrorContaining(
      R"({"goals": [{"type": "orientation", "frame": "panda_hand", "target": {"quaternion_xyzw": [0, 0, 0, 2]}}]})",
      "goals[0].target.quaternion_xyzw: not a unit quaternion");
  ExpectErrorContaining(
      R"({"goals": [{"type": "orientation", "frame": "panda_hand", "target": {"rpy": [0, 0, 0], "matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}}]})",
      "goals[0].target: expected exactly one of quaternion_xyzw, rpy, matrix");
  ExpectErrorContaining(
      R"({"goals": [{"type": "orientation", "frame": "panda_hand", "target": {"matrix": [[2, 0, 0], [0, 1, 0], [0, 0, 1]]}}]})",
      "goals[0].target.matrix: not a proper rotation matrix");
  ExpectErrorContaining(
      R"({"goals": [{"type": "support_polygon", "polygon": [[0, 0, 0], [1, 0, 0]]}]})",
      "goals[0].polygon: needs at least 3 points, got 2");
  ExpectErrorContaining(
      R"({"goals": [{"type": "support_polygon", "polygon": [[0, 0, 0], [2, 0, 0], [1, 0.2, 0], [1, 2, 0]]}]})",
      "support_polygon.polygon: not convex");
  ExpectErrorContaining(
      R"({"goals": [{"type": "banded", "band": [0.1, 0.1], "goal": {)" + pos + "}}]}",
      "goals[0].band: expected 3 numbers");
  ExpectErrorContaining(
      R"({"goals": [{"type": "banded", "band": 0.1, "goal": {)" + pos + R"(, "weight": 2}}]})",
      "goals[0].goal.weight: unknown key");
  ExpectErrorContaining(
      R"({"goals": [{"type": "distance", "frame": "panda_hand", "other_frame": "panda_link0", "min": 0.5, "max": 0.2}]})",
      "goals[0].max: must be >= min");
  ExpectErrorContaining(
      R"({"goals": [{"type": "plane", "frame": "panda_hand", "normal": [0, 0, 1]}]})",
      "goals[0]: expected exactly one of offset, origin");
  ExpectErrorContaining(R"({"goals": [{"type": "joint_limit_avoidance", "margin": 0.7}]})",
                        "joint_limit_avoidance.margin: must be in (0, 0.5]");
  ExpectErrorContaining(R"({"goals": [{"type": "posture", "rest": {"elbow": 1}}]})",
                        "goals[0].rest.elbow: unknown joint 'elbow'");
  ExpectErrorContaining(R"({"goals": [{"type": "posture", "stiffness": {"panda_joint1": -1}}]})",
                        "goals[0].stiffness.panda_joint1: must be >= 0");
}

TEST(GoalFile, BadConstraintsBoundsSeedAndSolver) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  ExpectError(R"({"goals": [], "linear_constraints": [
  {"name": "c", "joints": ["panda_joint1", "panda_joint2"], "coefficients": [1]}]})",
              "test.json:2: linear_constraints[0].coefficients: 1 coefficients for 2 joints");
  ExpectErrorContaining(
      R"({"goals": [], "linear_constraints": [{"joints": ["panda_joint1", "elbow"], "coefficients": [1, 1]}]})",
      "linear_constraints[0].joints[1]: unknown joint 'elbow'");
  ExpectErrorContaining(
      R"({"goals": [], "linear_constraints": [{"joints": ["panda_joint1"], "coefficients": [1], "sense": "<"}]})",
      "linear_constraints[0].sense: expected \"=\", \"<=\" or \">=\", got '<'");
  ExpectErrorContaining(
      R"({"goals": [], "linear_constraints": [{"joints": ["panda_joint1", "panda_joint1"], "coefficients": [1, 1]}]})",
      "linear_constraints[0]: linear constraint 'linear#0': joint 'panda_joint1' named twice");
  ExpectErrorContaining(R"({"goals": [], "bounds": {"elbow": [0, 1]}})",
                        "bounds.elbow: unknown joint 'elbow'");
  ExpectErrorContaining(R"({"goals": [], "bounds": {"panda_joint1": [1, 0]}})",
                        "bounds.panda_joint1: lower > upper");
  ExpectErrorContaining(R"({"goals": [], "bounds": {"panda_joint1": [1]}})",
                        "bounds.panda_joint1: expected [lower, upper]");
  ExpectErrorContaining(R"({"goals": [], "locked": {"panda_joint1": "x"}})",
                        "locked.panda_joint1: expected a number");
  ExpectErrorContaining(R"({"goals": [], "seed": {"elbow": 0}})", "seed.elbow: unknown joint");
  ExpectErrorContaining(R"({"goals": [], "seed": [1, 2]})", "seed: expected 8 numbers");
  ExpectErrorContaining(R"({"goals": [], "solver": {"name": "magic"}})",
                        "solver.name: unknown solver 'magic' (known: default");
  ExpectErrorContaining(R"({"goals": [], "solver": {"max_iterations": 0}})",
                        "solver.max_iterations: must be in [1, ");
  ExpectErrorContaining(R"({"goals": [], "solver": {"seed": -3}})",
                        "solver.seed: expected an integer >= 0");
  ExpectErrorContaining(R"({"goals": [], "solver": {"mode": "fast"}})",
                        "solver.mode: expected \"speed\", \"distance\" or \"best\"");
  ExpectErrorContaining(R"({"goals": [], "solver": {"tolerance": 1}})",
                        "solver.tolerance: unknown key");
}

TEST(GoalFile, MissingFileIsAnErrorNotAnException) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const Expected<GoalFile> f = ReadGoalFile("/nonexistent/goals.json", Panda());
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error(), "/nonexistent/goals.json: cannot open file");
  EXPECT_FALSE(ParseGoalFile("{\"goals\": []}", "x.json", nullptr).ok());
}

// ---- docs/goals.md is the contract ---------------------------------------------------------

struct DocExample {
  std::string heading;  // the goal type of a "### `type`" section, or "" elsewhere
  std::string json;
  int line;
};

std::vector<DocExample> DocExamples(std::set<std::string>* goal_sections) {
  std::ifstream in(std::string(IKOPT_SOURCE_DIR) + "/docs/goals.md");
  EXPECT_TRUE(in) << "docs/goals.md missing";
  std::vector<DocExample> out;
  std::string line, heading, block;
  bool in_json = false, in_other = false;
  int n = 0, start = 0;
  const std::regex goal_heading(R"(^### `([a-z_]+)`)");
  while (std::getline(in, line)) {
    ++n;
    std::smatch m;
    if (!in_json && !in_other) {
      if (std::regex_search(line, m, goal_heading)) {
        heading = m[1];
        goal_sections->insert(heading);
      } else if (line.rfind("## ", 0) == 0 || line.rfind("### ", 0) == 0) {
        heading.clear();
      }
      if (line == "```json") {
        in_json = true;
        block.clear();
        start = n;
      } else if (line.rfind("```", 0) == 0) {
        in_other = true;
      }
    } else if (line.rfind("```", 0) == 0) {
      if (in_json) out.push_back({heading, block, start});
      in_json = in_other = false;
    } else if (in_json) {
      block += line + "\n";
    }
  }
  return out;
}

TEST(GoalFile, EveryExampleInTheDocsParses) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  std::set<std::string> sections;
  const std::vector<DocExample> examples = DocExamples(&sections);
  std::set<std::string> examples_per_type;
  int files = 0, poses = 0;
  for (const DocExample& ex : examples) {
    SCOPED_TRACE("docs/goals.md:" + std::to_string(ex.line));
    nlohmann::json j = nlohmann::json::parse(ex.json, nullptr, true, true);
    if (!ex.heading.empty()) {
      // A goal object: wrap it into a file.
      const Expected<GoalFile> f = Parse(R"({"goals": [)" + ex.json + "]}");
      ASSERT_TRUE(f.ok()) << f.error();
      ASSERT_EQ(f->problem.terms().size(), 1u);
      EXPECT_EQ(f->problem.terms()[0].objective->type(), ex.heading);
      examples_per_type.insert(ex.heading);
    } else if (j.contains("joints")) {
      // The pose file: its joints seed a solve.
      const auto q =
          ParseJointValues(ex.json, "pose example", *Panda(), Panda()->MidConfiguration());
      ASSERT_TRUE(q.ok()) << q.error();
      ++poses;
    } else {
      // A (partial) top-level object.
      if (!j.contains("goals")) j["goals"] = nlohmann::json::array();
      const Expected<GoalFile> f = Parse(j.dump());
      ASSERT_TRUE(f.ok()) << f.error();
      ++files;
    }
  }
  EXPECT_GE(files, 4);
  EXPECT_EQ(poses, 1);
  // Every goal type the reader knows has a section with an example, and nothing else does.
  const std::vector<std::string> types = GoalFileGoalTypes();
  EXPECT_EQ(std::set<std::string>(types.begin(), types.end()), sections);
  EXPECT_EQ(sections, examples_per_type);
}

// ---- solving a file and writing the pose --------------------------------------------------

TEST(GoalFile, SolveWriteAndReadBackThePose) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  Kinematics kin(*Panda());
  Eigen::VectorXd q_goal = Panda()->MidConfiguration();
  q_goal[0] = 0.4;
  q_goal[3] = -1.9;
  kin.Update(q_goal);
  const Eigen::Vector3d p = kin.FramePosition(Panda()->GetFrame("panda_hand_tcp"));
  std::ostringstream text;
  text.precision(17);
  text << R"({"goals": [{"type": "position", "name": "tcp", "frame": "panda_hand_tcp", "target": [)"
       << p.x() << ", " << p.y() << ", " << p.z() << R"(]},
                    {"type": "posture", "weight": 1e-6}],
              "solver": {"name": "lm", "max_restarts": 10}})";
  const Expected<GoalFile> f = Parse(text.str());
  ASSERT_TRUE(f.ok()) << f.error();
  auto solver = MakeSolver(f->solver);
  ASSERT_TRUE(solver);
  const SolveResult res = solver->Solve(f->problem, f->options);
  ASSERT_TRUE(res.converged()) << res.message;

  const std::string path = std::string(IKOPT_BINARY_DIR) + "/goal_file_test_pose.json";
  const Expected<bool> w = WriteSolvedPoseFile(path, *Panda(), res, "lm");
  ASSERT_TRUE(w.ok()) << w.error();
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["converged"], true);
  EXPECT_EQ(j["solver"], "lm");
  ASSERT_EQ(j["joints"].size(), static_cast<size_t>(Panda()->num_dofs()));
  // Joints in model order, not sorted by name.
  std::ifstream again(path);
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(again);
  int i = 0;
  for (auto it = ordered["joints"].begin(); it != ordered["joints"].end(); ++it, ++i) {
    EXPECT_EQ(it.key(), Panda()->dof_name(i));
  }
  ASSERT_EQ(j["terms"].size(), 2u);
  EXPECT_EQ(j["terms"][0]["name"], "tcp");
  EXPECT_EQ(j["terms"][0]["type"], "position");
  EXPECT_EQ(j["terms"][0]["satisfied"], true);
  EXPECT_EQ(j["terms"][0]["residual"].size(), 3u);
  EXPECT_LE(j["terms"][0]["position_error"].get<double>(), 1e-5);
  EXPECT_EQ(j["terms"][1]["preference"], true);
  EXPECT_FALSE(j.contains("solutions"));

  // The pose file seeds the next solve with exactly the solved values.
  const Expected<Eigen::VectorXd> q =
      ReadJointValuesFile(path, *Panda(), Eigen::VectorXd::Zero(Panda()->num_dofs()));
  ASSERT_TRUE(q.ok()) << q.error();
  EXPECT_EQ(*q, res.q);
  std::remove(path.c_str());
}

TEST(GoalFile, JointValuesBareObjectAndErrors) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const Eigen::VectorXd base = Panda()->MidConfiguration();
  const auto q = ParseJointValues(R"({"panda_joint2": 0.25})", "seed.json", *Panda(), base);
  ASSERT_TRUE(q.ok()) << q.error();
  Eigen::VectorXd expect = base;
  expect[Panda()->GetDof("panda_joint2")] = 0.25;
  EXPECT_EQ(*q, expect);
  const auto bad = ParseJointValues("{\"joints\": {\n\"elbow\": 1}}", "seed.json", *Panda(), base);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "seed.json:2: joints.elbow: unknown joint 'elbow'");
  EXPECT_FALSE(ParseJointValues(R"({"panda_joint2": true})", "s", *Panda(), base).ok());
  EXPECT_FALSE(ParseJointValues("{", "s", *Panda(), base).ok());
  EXPECT_FALSE(ReadJointValuesFile("/nonexistent.json", *Panda(), base).ok());
}

TEST(GoalFile, NonFiniteNumbersAreWrittenAsNull) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  SolveResult r;
  r.q = Eigen::VectorXd::Constant(Panda()->num_dofs(), NAN);
  r.status = SolveStatus::kNumericalFailure;
  const nlohmann::json j = nlohmann::json::parse(SolvedPoseJson(*Panda(), r));
  EXPECT_EQ(j["status"], "numerical-failure");
  EXPECT_TRUE(j["joints"]["panda_joint1"].is_null());
}

}  // namespace
}  // namespace ikopt
