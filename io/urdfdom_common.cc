// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/urdfdom_common.h"

namespace ikopt {

std::mutex& UrdfParseMutex() {
  static std::mutex m;
  return m;
}

void UrdfMessageCollector::log(const std::string& text, console_bridge::LogLevel level,
                               const char* /*file*/, int /*line*/) {
  if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
}

Eigen::Isometry3d UrdfPoseToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

}  // namespace ikopt
