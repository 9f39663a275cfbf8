// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Skeleton: an immutable kinematic tree of links and joints.
//
// Model / data split (as in Pinocchio): a Skeleton holds only constant data (topology, joint
// origins, axes, limits, masses); every evaluation writes into a caller-owned `Kinematics`
// workspace (skeleton/kinematics.h). A Skeleton is therefore safe to share between threads,
// usually as `std::shared_ptr<const Skeleton>`.
//
// Configuration: a vector q of `num_dofs()` values, SI units (radians for rotations, metres for
// translations). Each joint owns a contiguous range [first_dof, first_dof + num_dofs) of q, in
// the order of its channels. Mimic joints own no DOF: their value is
// multiplier * q[leader] + offset.
//
// Internally every joint is expanded into elementary "segments": a fixed placement
// X_PJ (pose of the joint frame J in the parent link frame P) followed by at most one
// elementary motion (a rotation about, or translation along, a unit axis given in J). A ball
// joint becomes three segments (Euler channels in the given order, intrinsic, as BVH defines
// them), a floating root six. Segments are stored in depth-first pre-order, so the subtree of a
// segment s is the index range [s, s + subtree_size(s)).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "skeleton/ids.h"

namespace ikopt {

/// Joint types. kBall is three rotation channels (Euler angles in a given axis order); kFloating
/// is three translations followed by three rotations; kChannels is any sequence of elementary
/// translations/rotations (what an arbitrary BVH CHANNELS line describes).
enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic, kBall, kFloating, kChannels };

/// Human-readable name of a joint type ("revolute", "ball", ...).
const char* JointTypeName(JointType type);

/// One elementary motion of a multi-channel joint.
struct Channel {
  bool translation = false;                         ///< true: prismatic along axis; false: rotation
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the joint frame
  std::string suffix;  ///< DOF name is joint name + "_" + suffix (e.g. "Zrotation")
  double lower = -std::numeric_limits<double>::infinity();  ///< rad or m
  double upper = std::numeric_limits<double>::infinity();   ///< rad or m
  /// Speed limit |dq/dt| (rad/s or m/s); +infinity: none.
  double max_speed = std::numeric_limits<double>::infinity();
};

/// The channels of a floating joint as URDF floating joints and floating bases get them:
/// translations along x, y, z (suffixes "x", "y", "z"), then rotations about z, y, x ("rz",
/// "ry", "rx"; X_PJ = T(x, y, z) Rz Ry Rx), all unbounded.
std::vector<Channel> FloatingJointChannels();

/// Mass properties of a link, in the link frame. Inertia tensors are not needed for kinematics
/// and are not kept.
struct Inertial {
  double mass = 0.0;                               ///< kg, >= 0
  Eigen::Vector3d p_LC = Eigen::Vector3d::Zero();  ///< centre of mass in the link frame L, m
};

/// Description of one joint handed to the builder.
struct JointSpec {
  std::string name;
  JointType type = JointType::kFixed;
  std::string parent_link;
  std::string child_link;
  /// Pose of the joint frame J in the parent link frame P (URDF <origin>). The child link frame
  /// coincides with J displaced by the joint motion.
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  /// Revolute / continuous / prismatic: axis in J (normalised by the builder; must be non-zero).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Revolute / prismatic limits (rad or m). Continuous ignores them (unbounded).
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  /// Revolute / continuous / prismatic: speed limit |dq/dt| (rad/s or m/s; URDF
  /// <limit velocity>); +infinity: none. Must be > 0.
  double max_speed = std::numeric_limits<double>::infinity();
  /// kBall (3 rotations), kFloating (3 translations then 3 rotations), kChannels (any): the
  /// channels in application order (intrinsic: R = R_1(q_1) R_2(q_2) ...).
  std::vector<Channel> channels;
  /// URDF mimic: this joint's value = multiplier * value(mimic_joint) + offset. Only for
  /// single-DOF joints; the follower owns no DOF.
  std::string mimic_joint;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

/// Public view of a joint of a built skeleton.
struct JointInfo {
  std::string name;
  JointType type = JointType::kFixed;
  FrameId parent_frame;                 ///< parent link frame
  FrameId child_frame;                  ///< child link frame
  int first_dof = -1;                   ///< first index in q, -1 if the joint owns no DOF
  int num_dofs = 0;                     ///< DOF owned (0 for fixed and mimic)
  std::optional<JointId> mimic_leader;  ///< set for mimic followers
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

/// A frame of the skeleton: every link, plus user frames rigidly attached to a link.
struct FrameInfo {
  std::string name;
  bool is_link = true;
  FrameId parent_link;  ///< the link this frame is attached to (itself for links)
  Eigen::Isometry3d X_LF = Eigen::Isometry3d::Identity();  ///< pose in that link's frame
  int segment = -1;  ///< internal: segment whose frame carries this frame
};

/// Internal elementary segment (exposed read-only for the kinematics pass and tests).
struct Segment {
  int parent = -1;                                     ///< parent segment, -1 for the root (world)
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();  ///< fixed placement rotation
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();      ///< fixed placement translation, m
  enum class Motion { kNone, kRotation, kTranslation } motion = Motion::kNone;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit motion axis in the segment frame
  int dof = -1;             ///< q index driving the motion (leader's for mimic), -1 if none
  double multiplier = 1.0;  ///< value = multiplier * q[dof] + offset
  double offset = 0.0;
  int motion_parent = -1;  ///< nearest strict ancestor segment with a motion, -1 if none
  int subtree_size = 1;    ///< number of segments in the subtree rooted here (self included)
  double mass = 0.0;       ///< kg carried by this segment's frame
  Eigen::Vector3d p_SC = Eigen::Vector3d::Zero();  ///< its centre of mass in the segment frame
  JointId joint;                                   ///< joint this segment belongs to
};

class SkeletonBuilder;

/// Immutable kinematic tree. Thread-safe: all methods are const and touch no shared state.
class Skeleton {
 public:
  /// Number of degrees of freedom (size of q).
  int num_dofs() const { return static_cast<int>(dof_names_.size()); }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_frames() const { return static_cast<int>(frames_.size()); }
  int num_segments() const { return static_cast<int>(segments_.size()); }

  const std::string& name() const { return name_; }
  const JointInfo& joint(JointId id) const { return joints_.at(id.value); }
  const FrameInfo& frame(FrameId id) const { return frames_.at(id.value); }
  const Segment& segment(int s) const { return segments_[s]; }
  const std::vector<Segment>& segments() const { return segments_; }

  /// Name of DOF i: the joint name for single-DOF joints, joint + "_" + channel suffix otherwise.
  const std::string& dof_name(int i) const { return dof_names_.at(i); }
  const std::vector<std::string>& dof_names() const { return dof_names_; }
  /// Joint that owns DOF i.
  JointId dof_joint(int i) const { return dof_joint_.at(i); }
  /// True if DOF i is a translation (metres), false for a rotation (radians).
  bool dof_is_translation(int i) const { return dof_is_translation_.at(i); }

  /// Model limits per DOF (rad or m); ±infinity where unbounded.
  const Eigen::VectorXd& lower_limits() const { return lower_; }
  const Eigen::VectorXd& upper_limits() const { return upper_; }
  /// Speed limit per DOF |dq/dt| (rad/s or m/s); +infinity where the model gives none.
  const Eigen::VectorXd& speed_limits() const { return max_speed_; }
  /// Mid-point of the limits; 0 for a DOF with an infinite bound.
  Eigen::VectorXd MidConfiguration() const;
  /// Zero configuration (size num_dofs()).
  Eigen::VectorXd ZeroConfiguration() const { return Eigen::VectorXd::Zero(num_dofs()); }

  /// Name lookups; std::nullopt if absent.
  std::optional<FrameId> FindFrame(const std::string& name) const;
  std::optional<JointId> FindJoint(const std::string& name) const;
  std::optional<int> FindDof(const std::string& name) const;
  /// As Find*, but throw std::invalid_argument naming `field` and the unknown name.
  FrameId GetFrame(const std::string& name, const std::string& field = "frame") const;
  JointId GetJoint(const std::string& name, const std::string& field = "joint") const;
  int GetDof(const std::string& name, const std::string& field = "dof") const;

  /// Root link frame.
  FrameId root_frame() const { return FrameId{0}; }
  /// Link frames with no child link (end-effector candidates), and user frames.
  std::vector<FrameId> LeafFrames() const;

  /// True if segment a is an ancestor of (or equal to) segment s.
  bool IsAncestorSegment(int a, int s) const { return a <= s && s < a + segments_[a].subtree_size; }
  /// DOF indices that move frame `tip` relative to frame `base` (mimic leaders included),
  /// ascending. Throws std::invalid_argument if `base` is not an ancestor of `tip`.
  std::vector<int> DofsBetween(FrameId base, FrameId tip) const;
  /// DOF indices that move `frame` in the world (its supporting DOF), ascending.
  std::vector<int> SupportingDofs(FrameId frame) const;

  /// Total mass (kg) of the whole tree, or of the subtree rooted at link frame `root`.
  double TotalMass() const;
  double SubtreeMass(FrameId root) const;
  bool has_mass() const { return TotalMass() > 0.0; }

 private:
  friend class SkeletonBuilder;
  std::string name_;
  std::vector<JointInfo> joints_;
  std::vector<FrameInfo> frames_;
  std::vector<Segment> segments_;
  std::vector<std::string> dof_names_;
  std::vector<JointId> dof_joint_;
  std::vector<bool> dof_is_translation_;
  Eigen::VectorXd lower_, upper_, max_speed_;
  std::unordered_map<std::string, int> frame_index_, joint_index_, dof_index_;
};

/// Builds a Skeleton from links and joints given by name, in any order (URDF-like).
///
/// Build() checks the description and throws std::invalid_argument naming the joint, link or
/// field at fault: duplicate names, a joint naming a missing link, a link with two parents, a
/// cycle, several roots, non-finite origins/axes/limits, zero-length axes, lower > upper, a
/// mimic naming an unknown or multi-DOF joint; and magnitudes no physical figure has, which
/// would let forward kinematics overflow to ±inf for finite joint values within the limits:
/// an origin, frame offset or centre of mass farther than kMaxLength, a finite limit or a
/// mimic multiplier/offset beyond kMaxLimit in magnitude (leave a limit out for "unbounded"),
/// a link mass above kMaxMass.
class SkeletonBuilder {
 public:
  static constexpr double kMaxLength = 1e9;  ///< m
  static constexpr double kMaxLimit = 1e12;  ///< rad or m
  static constexpr double kMaxMass = 1e12;   ///< kg

  explicit SkeletonBuilder(std::string name = "skeleton") : name_(std::move(name)) {}

  /// Adds a link (optionally with mass data). The root is the link that is no joint's child.
  SkeletonBuilder& AddLink(const std::string& name, const Inertial& inertial = {});
  /// Adds a joint between two links (added before or after).
  SkeletonBuilder& AddJoint(const JointSpec& spec);
  /// Adds a user frame rigidly attached to link `link` at pose X_LF (tool points, markers).
  SkeletonBuilder& AddFrame(const std::string& name, const std::string& link,
                            const Eigen::Isometry3d& X_LF);
  /// Puts a floating joint (3 translations x,y,z then rotations about z,y,x; unbounded) between
  /// a new root link `world_name` and the current root. DOF names: <joint>_x, _y, _z, _rz, _ry,
  /// _rx.
  SkeletonBuilder& AddFloatingBase(const std::string& joint_name = "floating_base",
                                   const std::string& world_name = "world");

  /// Validates and builds. Throws std::invalid_argument (see class comment).
  Skeleton Build() const;

 private:
  struct Link {
    std::string name;
    Inertial inertial;
  };
  struct UserFrame {
    std::string name, link;
    Eigen::Isometry3d X_LF;
  };
  std::string name_;
  std::vector<Link> links_;
  std::vector<JointSpec> joints_;
  std::vector<UserFrame> user_frames_;
  std::optional<std::pair<std::string, std::string>> floating_base_;
};

/// Convenience: channel list of a ball joint with rotation axes in `order` (e.g. "ZYX" means
/// R = Rz(q0) Ry(q1) Rx(q2)); suffixes "Zrotation", ... as in BVH. Throws on a bad order string.
std::vector<Channel> EulerChannels(const std::string& order);

}  // namespace ikopt
