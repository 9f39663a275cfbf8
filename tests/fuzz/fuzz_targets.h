// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The bodies of the fuzz targets, shared by the libFuzzer executables (tests/fuzz/fuzz_*.cc)
// and the regression test that replays every saved crash (tests/fuzz_regression_test.cc).
//
// Each function feeds arbitrary bytes to one reader and checks the properties that must hold
// for ANY input; it returns "" if they hold, else what was violated (the fuzzers then trap).
// A crash, sanitizer report or escaping exception is a finding in itself.
//   CheckUrdf:  LoadUrdfString gives a skeleton or a non-empty error naming the source; a
//               skeleton runs FK, every frame Jacobian and the centre of mass (also with a
//               floating base).
//   CheckBvh:   ReadBvhString gives a clip or an error "<source>:<line>: ..."; a clip passes
//               ValidateMotion, writes text that reads back with the same joints, channels and
//               frames, and becomes a skeleton (or the documented name-clash refusal) whose FK
//               and Jacobians run.
//   CheckGoalFile: ParseGoalFile (on the embedded Panda) gives a problem or an error worded
//               "<source>:<line>: ..." or "<source>: ..."; a problem is solved with a small budget (Solve must not throw; for
//               a problem it accepts, the configuration is finite and within the bounds), and
//               the pose file written from the result is valid JSON.
#pragma once

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "character/figure.h"
#include "io/bvh.h"
#include "io/goal_file.h"
#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"

namespace ikopt::fuzz {

inline void ExerciseSkeleton(const Skeleton& sk, const Eigen::VectorXd& q, int max_frames) {
  Kinematics kin(sk);
  kin.Update(q);
  Eigen::MatrixXd J;
  const int frames = std::min(sk.num_frames(), max_frames);
  for (int f = 0; f < frames; ++f) {
    const FrameId id{f};
    (void)kin.FramePose(id);
    kin.FrameJacobian(id, &J);
  }
  (void)kin.CenterOfMass();
  kin.CenterOfMassJacobian(&J);
}

inline std::string CheckUrdf(const std::string& text) {
  for (bool floating : {false, true}) {
    UrdfOptions options;
    options.floating_base = floating;
    const auto sk = LoadUrdfString(text, "fuzz.urdf", options);
    if (!sk.ok()) {
      if (sk.error().rfind("fuzz.urdf", 0) != 0)
        return "error does not name the source: " + sk.error();
      return "";
    }
    ExerciseSkeleton(*sk, sk->MidConfiguration(), 256);
    ExerciseSkeleton(*sk, sk->ZeroConfiguration(), 256);
  }
  return "";
}

inline std::string CheckBvh(const std::string& text) {
  BvhReadOptions options;
  options.max_depth = 200;  // keeps each input cheap; the depth limit itself is exercised
  const auto clip = ReadBvhString(text, "fuzz.bvh", options);
  if (!clip.ok()) {
    if (clip.error().rfind("fuzz.bvh:", 0) != 0)
      return "error does not name file and line: " + clip.error();
    return "";
  }
  try {
    ValidateMotion(*clip);
  } catch (const std::invalid_argument& e) {
    return std::string("the reader produced an invalid clip: ") + e.what();
  }
  std::string written;
  try {
    written = WriteBvhString(*clip);
  } catch (const std::invalid_argument& e) {
    return std::string("the writer refused a clip the reader produced: ") + e.what();
  }
  const auto again = ReadBvhString(written, "written.bvh", options);
  if (!again.ok()) return "written text does not read back: " + again.error();
  if (again->num_joints() != clip->num_joints() || again->num_channels() != clip->num_channels() ||
      again->num_frames() != clip->num_frames()) {
    return "written text reads back differently";
  }
  FigureSkeleton bs;
  try {
    bs = MakeFigureSkeleton(*clip);
  } catch (const std::invalid_argument&) {
    return "";  // documented: a joint named like the world link or an End Site frame
  }
  const Eigen::VectorXd q =
      clip->num_frames() > 0 ? bs.FrameConfiguration(*clip, 0) : bs.skeleton->ZeroConfiguration();
  ExerciseSkeleton(*bs.skeleton, q, 64);
  return "";
}

inline std::string CheckGoalFile(const std::string& text) {
  static const std::shared_ptr<const Skeleton> panda =
      std::make_shared<const Skeleton>(LoadDefaultModel());
  const auto file = ParseGoalFile(text, "fuzz.json", panda);
  if (!file.ok()) {
    // The one wording of the JSON layer (io/json_document.h): "fuzz.json:<line>: ..." or, where
    // no line applies, "fuzz.json: ...".
    const std::string& e = file.error();
    const std::string source = "fuzz.json";
    if (e.rfind(source, 0) != 0) return "error does not name the source: " + e;
    size_t i = source.size();
    if (i < e.size() && e[i] == ':') {
      ++i;
      const size_t digits = i;
      while (i < e.size() && e[i] >= '0' && e[i] <= '9') ++i;
      if (i > digits && i < e.size() && e[i] == ':') ++i;
      if (i < e.size() && e[i] == ' ') return "";
    }
    return "error not worded \"<file>:<line>: ...\" or \"<file>: ...\": " + e;
  }
  // A small budget whatever the file asks for: the check is about robustness, not quality.
  SolverOptions options = file->options;
  options.max_iterations = std::min(options.max_iterations, 20);
  options.max_evaluations = 0;
  options.max_restarts = std::min(options.max_restarts, 1);
  options.num_solutions = std::min(options.num_solutions, 2);
  options.time_limit_s = 0.0;
  auto solver = MakeSolver(file->solver);
  if (!solver) return "the reader accepted an unknown solver name '" + file->solver + "'";
  const SolveResult result = solver->Solve(file->problem, options);
  if (result.status != SolveStatus::kInvalidInput) {
    if (result.q.size() != panda->num_dofs() || !result.q.allFinite()) {
      return "solve returned a non-finite configuration (" + result.message + ")";
    }
    if (file->problem.bounds().Violation(result.q) > 1e-9) return "solve left the bounds";
  }
  const std::string pose = SolvedPoseJson(*panda, result, file->solver);
  if (!nlohmann::json::accept(pose)) return "the pose file is not valid JSON";
  return "";
}

}  // namespace ikopt::fuzz
