// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The bodies of the fuzz targets, shared by the libFuzzer executables (tests/fuzz/fuzz_*.cc)
// and the regression test that replays every saved crash (tests/fuzz_regression_test.cc).
//
// Each function feeds arbitrary bytes to one reader and checks the properties that must hold
// for ANY input; it returns "" if they hold, else what was violated (the fuzzers then trap).
// A crash, sanitizer report or escaping exception is a finding in itself.
//   CheckUrdf:  LoadUrdfString gives a skeleton or a non-empty error naming the source; a
//               skeleton passes CheckSkeletonOutputs (also with a floating base).
//   CheckBvh:   ReadBvhString gives a clip or an error "<source>:<line>: ..."; a clip passes
//               ValidateMotion, writes text that reads back with the same joints, channels and
//               frames, and becomes a skeleton (or the documented name-clash refusal) that
//               passes CheckSkeletonOutputs (also at the clip's first frame).
//   CheckSkeletonOutputs: finite input gives finite output (objectives/objective.h relies on
//               it): at the skeleton's mid-limit and zero configurations and at configurations
//               within the limits (the lower and upper limits and seeded random draws between
//               them), every frame pose, the frame Jacobians (of the first max_frames frames),
//               the centre of mass and its Jacobian are finite.
//   CheckGoalFile: ParseGoalFile (on the embedded Panda) gives a problem or an error worded
//               "<source>:<line>: ..." or "<source>: ..."; a problem is solved with a small budget (Solve must not throw; for
//               a problem it accepts, the configuration is finite and within the bounds), and
//               the pose file written from the result is valid JSON.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "character/figure.h"
#include "io/bvh.h"
#include "io/goal_file.h"
#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"

namespace ikopt::fuzz {

// FK, Jacobians and centre of mass at q; "" if all are finite, else what is not.
inline std::string CheckOutputsAt(const Skeleton& sk, const Eigen::VectorXd& q, int max_frames,
                                  const std::string& where) {
  Kinematics kin(sk);
  kin.Update(q);
  Eigen::MatrixXd J;
  for (int f = 0; f < sk.num_frames(); ++f) {
    const FrameId id{f};
    if (!kin.FramePose(id).matrix().allFinite()) {
      return "non-finite pose of frame '" + sk.frame(id).name + "' at " + where;
    }
    if (f < max_frames) {
      kin.FrameJacobian(id, &J);
      if (!J.allFinite())
        return "non-finite Jacobian of frame '" + sk.frame(id).name + "' at " + where;
    }
  }
  if (!kin.CenterOfMass().allFinite()) return "non-finite centre of mass at " + where;
  kin.CenterOfMassJacobian(&J);
  if (!J.allFinite()) return "non-finite centre-of-mass Jacobian at " + where;
  return "";
}

// Runs CheckOutputsAt at q_extra (if not empty), the mid-limit and zero configurations, the
// lower and upper limits and two random configurations between them (seeded: a replayed
// input meets the same configurations). An infinite limit counts as ±π rad or ±1 m from the
// other one, or from 0 when both are infinite. Each value is (1 − t)·lo + t·hi, which cannot
// overflow for finite limits.
inline std::string CheckSkeletonOutputs(const Skeleton& sk, int max_frames,
                                        const Eigen::VectorXd& q_extra = Eigen::VectorXd()) {
  if (q_extra.size() > 0) {
    const std::string e = CheckOutputsAt(sk, q_extra, max_frames, "the given configuration");
    if (!e.empty()) return e;
  }
  for (const auto& [q, where] : {std::pair(sk.MidConfiguration(), "the mid-limit configuration"),
                                 std::pair(sk.ZeroConfiguration(), "the zero configuration")}) {
    const std::string e = CheckOutputsAt(sk, q, max_frames, where);
    if (!e.empty()) return e;
  }
  const int n = sk.num_dofs();
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    const double span = sk.dof_is_translation(i) ? 1.0 : M_PI;
    lo[i] = sk.lower_limits()[i];
    hi[i] = sk.upper_limits()[i];
    if (!std::isfinite(lo[i]) && !std::isfinite(hi[i])) {
      lo[i] = -span;
      hi[i] = span;
    } else if (!std::isfinite(lo[i])) {
      lo[i] = hi[i] - 2.0 * span;
    } else if (!std::isfinite(hi[i])) {
      hi[i] = lo[i] + 2.0 * span;
    }
  }
  std::mt19937_64 rng(7);
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const double t = k == 0 ? 0.0 : k == 1 ? 1.0 : static_cast<double>(rng() >> 11) * 0x1.0p-53;
      q[i] = (1.0 - t) * lo[i] + t * hi[i];
    }
    const std::string where =
        k == 0   ? "the lower limits"
        : k == 1 ? "the upper limits"
                 : "random configuration " + std::to_string(k - 1) + " within the limits";
    const std::string e = CheckOutputsAt(sk, q, max_frames, where);
    if (!e.empty()) return e;
  }
  return "";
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
    const std::string e = CheckSkeletonOutputs(*sk, 256);
    if (!e.empty()) return std::string(floating ? "floating base: " : "") + e;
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
      clip->num_frames() > 0 ? bs.FrameConfiguration(*clip, 0) : Eigen::VectorXd();
  return CheckSkeletonOutputs(*bs.skeleton, 64, q);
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
