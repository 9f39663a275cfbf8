// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Internal: what ikopt's two urdfdom readers (io/urdf_loader.cc, io/collision_loader.cc) share:
// the one mutex every urdfdom parse holds while urdfdom's global console_bridge log handler is
// swapped, the handler that collects urdfdom's warnings and errors during one parse, and the
// conversion of a urdf::Pose to an isometry (unit quaternion re-normalised; metres).
//
// Thread-safety: UrdfParseMutex() is the synchronisation; a collector belongs to one parse.
#pragma once

#include <console_bridge/console.h>
#include <urdf_model/pose.h>

#include <Eigen/Geometry>
#include <mutex>
#include <string>

namespace ikopt {

std::mutex& UrdfParseMutex();

/// Collects console_bridge messages at WARN and above, joined by "; ".
class UrdfMessageCollector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* file,
           int line) override;
  std::string messages;
};

/// The isometry of a urdf::Pose (origin of a joint or a collision element).
Eigen::Isometry3d UrdfPoseToIsometry(const urdf::Pose& pose);

}  // namespace ikopt
