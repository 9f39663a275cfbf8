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
//               ValidateBvhClip, writes text that reads back with the same joints, channels and
//               frames, and becomes a skeleton (or the documented name-clash refusal) whose FK
//               and Jacobians run.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>

#include "io/bvh.h"
#include "io/urdf_loader.h"
#include "skeleton/kinematics.h"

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
    ValidateBvhClip(*clip);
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
  BvhSkeleton bs;
  try {
    bs = MakeBvhSkeleton(*clip);
  } catch (const std::invalid_argument&) {
    return "";  // documented: a joint named like the world link or an End Site frame
  }
  const Eigen::VectorXd q =
      clip->num_frames() > 0 ? bs.FrameConfiguration(*clip, 0) : bs.skeleton->ZeroConfiguration();
  ExerciseSkeleton(*bs.skeleton, q, 64);
  return "";
}

}  // namespace ikopt::fuzz
