// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// URDF loading through urdfdom. Supports revolute, continuous, prismatic, fixed and floating
// joints, <mimic>, <limit> and <inertial>; unknown elements and attributes (Drake, Gazebo
// extensions) are ignored. "planar" joints are rejected with a clear error.
//
// Errors name the file and the joint or link at fault ("panda.urdf: joint 'j1': lower limit
// 1 > upper limit 0"). urdfdom's own diagnostics are captured and put in the message.
//
// Thread-safety: loading may run on several threads at once (urdfdom's global log handler is
// swapped under a mutex).
#pragma once

#include <string>

#include "common/expected.h"
#include "skeleton/skeleton.h"

namespace ikopt {

struct UrdfOptions {
  /// Add a floating joint (x, y, z, rz, ry, rx; unbounded) above the URDF root, as a humanoid
  /// such as Atlas needs (its pelvis has no joint to the world).
  bool floating_base = false;
};

/// Loads a URDF file.
Expected<Skeleton> LoadUrdfFile(const std::string& path, const UrdfOptions& options = {});
/// Loads URDF text; `source_name` is used in messages in place of a file name.
Expected<Skeleton> LoadUrdfString(const std::string& xml, const std::string& source_name,
                                  const UrdfOptions& options = {});
/// Loads the embedded default model (Panda, see io/default_model.h).
Skeleton LoadDefaultModel(const UrdfOptions& options = {});

}  // namespace ikopt
