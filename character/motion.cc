// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/motion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace ikopt {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

std::string Quote(const std::string& s) {
  constexpr size_t kMax = 40;
  return "'" + (s.size() > kMax ? s.substr(0, kMax) + "..." : s) + "'";
}

}  // namespace

const char* MotionChannelName(MotionChannel channel) {
  switch (channel) {
    case MotionChannel::kXposition:
      return "Xposition";
    case MotionChannel::kYposition:
      return "Yposition";
    case MotionChannel::kZposition:
      return "Zposition";
    case MotionChannel::kXrotation:
      return "Xrotation";
    case MotionChannel::kYrotation:
      return "Yrotation";
    case MotionChannel::kZrotation:
      return "Zrotation";
  }
  return "unknown";
}

bool IsPositionChannel(MotionChannel channel) {
  return channel == MotionChannel::kXposition || channel == MotionChannel::kYposition ||
         channel == MotionChannel::kZposition;
}

int MotionChannelAxis(MotionChannel channel) {
  switch (channel) {
    case MotionChannel::kXposition:
    case MotionChannel::kXrotation:
      return 0;
    case MotionChannel::kYposition:
    case MotionChannel::kYrotation:
      return 1;
    case MotionChannel::kZposition:
    case MotionChannel::kZrotation:
      return 2;
  }
  return 0;
}

int Motion::num_channels() const {
  int n = 0;
  for (const MotionJoint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

std::optional<int> Motion::FindJoint(const std::string& name) const {
  for (int j = 0; j < num_joints(); ++j) {
    if (joints[j].name == name) return j;
  }
  return std::nullopt;
}

bool IsValidMotionJointName(const std::string& name) {
  if (name.empty() || name.front() == ' ' || name.back() == ' ') return false;
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c < 0x20 || c == 0x7f || c == '{' || c == '}') return false;
    if (c == ' ' && name[i + 1] == ' ') return false;  // would not read back as written
  }
  return true;
}

void ValidateMotion(const Motion& clip) {
  if (!(std::isfinite(clip.length_scale) && clip.length_scale > 0.0)) {
    Fail("motion: length_scale must be finite and > 0");
  }
  if (!(std::isfinite(clip.frame_time) && clip.frame_time > 0.0)) {
    Fail("motion: frame_time must be finite and > 0");
  }
  if (clip.joints.empty()) Fail("motion: joints is empty");
  std::unordered_set<std::string> names;
  std::vector<int> open;  // ancestors of the current joint (pre-order check)
  int channels = 0;
  for (int i = 0; i < clip.num_joints(); ++i) {
    const MotionJoint& j = clip.joints[i];
    const std::string where = "motion: joints[" + std::to_string(i) + "]";
    if (!IsValidMotionJointName(j.name)) {
      Fail(where + ".name " + Quote(j.name) + " is not a valid joint name");
    }
    if (!names.insert(j.name).second) Fail(where + ".name: duplicate '" + j.name + "'");
    if (j.parent < -1 || j.parent >= i) {
      Fail(where + ".parent " + std::to_string(j.parent) + " does not precede the joint");
    }
    while (!open.empty() && open.back() != j.parent) open.pop_back();
    if (j.parent >= 0 && open.empty()) {
      Fail(where + ".parent: joints are not in depth-first pre-order");
    }
    open.push_back(i);
    if (!j.offset_m.allFinite()) Fail(where + ".offset_m is not finite");
    if (j.end_m && !j.end_m->allFinite()) Fail(where + ".end_m is not finite");
    if (j.channels.size() > 6) Fail(where + ".channels: more than six");
    for (size_t a = 0; a < j.channels.size(); ++a) {
      for (size_t b = a + 1; b < j.channels.size(); ++b) {
        if (j.channels[a] == j.channels[b]) {
          Fail(where + ".channels: duplicate " + MotionChannelName(j.channels[a]));
        }
      }
    }
    if (j.first_channel != channels) {
      Fail(where + ".first_channel is " + std::to_string(j.first_channel) + ", expected " +
           std::to_string(channels));
    }
    channels += static_cast<int>(j.channels.size());
  }
  if (clip.values.cols() != channels) {
    Fail("motion: values has " + std::to_string(clip.values.cols()) + " columns, expected " +
         std::to_string(channels) + " channels");
  }
  if (!clip.values.allFinite()) Fail("motion: values has NaN or infinite entries");
}

Eigen::Matrix3d JointChannelRotation(const Motion& clip, int j, int t) {
  const MotionJoint& joint = clip.joints[j];
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (size_t k = 0; k < joint.channels.size(); ++k) {
    const MotionChannel c = joint.channels[k];
    if (IsPositionChannel(c)) continue;
    const double a = clip.values(t, joint.first_channel + static_cast<int>(k));
    R = R * Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(MotionChannelAxis(c))).toRotationMatrix();
  }
  return R;
}

Eigen::Vector3d JointChannelTranslation(const Motion& clip, int j, int t) {
  const MotionJoint& joint = clip.joints[j];
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < joint.channels.size(); ++k) {
    const MotionChannel c = joint.channels[k];
    if (IsPositionChannel(c)) {
      p[MotionChannelAxis(c)] = clip.values(t, joint.first_channel + static_cast<int>(k));
    }
  }
  return p;
}

std::vector<double> JointAngularSpeeds(const Motion& clip, int a, int b) {
  if (a < 0 || b < 0 || a >= clip.num_frames() || b >= clip.num_frames()) {
    throw std::invalid_argument("frame: out of range");
  }
  std::vector<double> w(clip.joints.size(), 0.0);
  const double dt = clip.frame_time * std::max(1, std::abs(b - a));
  for (int j = 0; j < clip.num_joints(); ++j) {
    const Eigen::Matrix3d R =
        JointChannelRotation(clip, j, a).transpose() * JointChannelRotation(clip, j, b);
    w[j] = Eigen::AngleAxisd(R).angle() / dt;
  }
  return w;
}

}  // namespace ikopt
