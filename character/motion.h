// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Motion: a figure's hierarchy and its per-frame channel values, in SI units — the clip that the
// character module edits (character/motion_edit.h) and that io/bvh.h reads from and writes to
// BVH files. It knows nothing of files: lengths are metres, angles radians.
//
// Semantics of a joint (the standard BVH one, as Blender and MotionBuilder read it). For joint
// J with parent P the pose of J's frame in P's frame is
//   X_PJ = T(offset_J + t_J) · R_c1(a_1) · R_c2(a_2) · ...
// where t_J collects J's position channels (along P's axes, whatever their place in the list)
// and R_c1 R_c2 ... are J's rotation channels in the listed order (intrinsic: the last listed
// rotation is applied first to a vector of J). The world position of a point is therefore
//   p_W = T(root_offset + root_pos) R(root) · ... · T(offset_child) R(child) · p_child.
// A root's parent is the world. A joint's rotation turns its children and its End Site, not its
// own offset (which is fixed in the parent frame). character/figure.h builds the Skeleton that
// realises exactly these frames.
//
// Thread-safety: plain data; the functions are reentrant.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace ikopt {

/// One channel of a joint: a translation along, or a rotation about, one axis of the parent
/// frame (translations) or of the joint frame (rotations, composed in list order).
enum class MotionChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

/// "Xposition", ..., "Zrotation" (the BVH names, used for DOF names "<joint>_<channel>").
const char* MotionChannelName(MotionChannel channel);
/// True for the three position channels.
bool IsPositionChannel(MotionChannel channel);
/// Axis index 0, 1, 2 for X, Y, Z.
int MotionChannelAxis(MotionChannel channel);

/// One joint of the hierarchy.
struct MotionJoint {
  std::string name;
  /// Index of the parent in Motion::joints, -1 for a root. Parents precede their children.
  int parent = -1;
  /// Offset of the joint's origin in its parent's frame, m.
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  /// Channels in order (possibly empty).
  std::vector<MotionChannel> channels;
  /// Column of this joint's first channel in Motion::values; its channels are the columns
  /// [first_channel, first_channel + channels.size()).
  int first_channel = 0;
  /// The end point (BVH "End Site") in the joint's frame, m, if the joint has one.
  std::optional<Eigen::Vector3d> end_m;
};

/// A clip: hierarchy and per-frame channel values, SI units.
struct Motion {
  /// Joints in depth-first pre-order of the hierarchy.
  std::vector<MotionJoint> joints;
  /// Metres per length unit of the file the clip was read from (1 for clips made in code); a
  /// writer converts lengths back with it, so a clip read and written keeps its file's units.
  double length_scale = 1.0;
  /// Seconds per frame.
  double frame_time = 1.0 / 30.0;
  /// frames × channels: one row per frame, one column per channel in joint order. Position
  /// channels in metres, rotation channels in radians.
  Eigen::MatrixXd values;

  int num_joints() const { return static_cast<int>(joints.size()); }
  int num_frames() const { return static_cast<int>(values.rows()); }
  /// Total number of channels (sum over joints).
  int num_channels() const;
  /// Index of the joint named `name`, or std::nullopt.
  std::optional<int> FindJoint(const std::string& name) const;
};

/// True if `name` can be a joint name (non-empty, no control characters or braces, no leading,
/// trailing or doubled spaces: a name a BVH file can hold and read back as written).
bool IsValidMotionJointName(const std::string& name);

/// Checks that a clip is consistent: joint names valid (IsValidMotionJointName) and unique,
/// parents precede children and the joints are in depth-first pre-order, first_channel matches
/// the channel counts, values has num_channels() columns, every number finite, length_scale and
/// frame_time > 0. Throws std::invalid_argument naming the field at fault.
void ValidateMotion(const Motion& clip);

/// Rotation of the rotation channels of joint j in frame t (R_c1(a_1) R_c2(a_2) ...).
/// Precondition: j and t in range (not checked).
Eigen::Matrix3d JointChannelRotation(const Motion& clip, int j, int t);
/// Translation of the position channels of joint j in frame t (t_J above), m.
/// Precondition: j and t in range (not checked).
Eigen::Vector3d JointChannelTranslation(const Motion& clip, int j, int t);

/// Joint angular speed (rad/s) of every joint with rotation channels between frames a and b:
/// the angle of R_j(a)ᵀ R_j(b) divided by max(1, |b − a|) Δt, with R_j = JointChannelRotation;
/// index = joint (0 for joints without rotation channels). Throws std::invalid_argument on frames
/// out of range.
std::vector<double> JointAngularSpeeds(const Motion& clip, int a, int b);

}  // namespace ikopt
