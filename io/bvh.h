// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// BVH (Biovision Hierarchy) motion files: reader, writer and conversion to a Skeleton.
//
// Written for ikopt: no BVH library is kept as a dependency (the format is small, and the
// readers we looked at either recurse without bound, crash on malformed input or drop the
// channel order), so this file is the whole implementation.
//
// Format (as read and written here):
//   HIERARCHY
//   ROOT <name> { OFFSET x y z  CHANNELS n <ch>...  (JOINT <name> {...})*  (End Site { OFFSET x y z
//   })? } MOTION Frames: <N> Frame Time: <seconds> N lines of numbers, one value per channel,
//   channels in the order the joints appear in the hierarchy and, within a joint, in the order of
//   its CHANNELS line.
// Channel names are Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation (any order,
// any subset, on any joint; matched case-insensitively). Several ROOTs are accepted.
//
// Semantics (the standard one, as Blender and MotionBuilder read it). For joint J with parent P
// the pose of J's frame in P's frame is
//   X_PJ = T(offset_J + t_J) · R_c1(a_1) · R_c2(a_2) · ...
// where t_J collects J's position channels (along P's axes, whatever their place in the list)
// and R_c1 R_c2 ... are J's rotation channels in the listed order (intrinsic: the last listed
// rotation is applied first to a vector of J). The world position of a point is therefore
//   p_W = T(root_offset + root_pos) R(root) · ... · T(offset_child) R(child) · p_child.
// A root's parent is the world. A joint's rotation turns its children and its End Site, not its
// own OFFSET (which is fixed in the parent frame). Angles in the file are degrees.
//
// Units: everything in BvhClip that is not marked "_file" is SI (metres, radians). Lengths are
// multiplied by BvhReadOptions::length_scale when read and divided by BvhClip::length_scale when
// written. The CMU motion-capture database uses 1 unit = (1/0.45) inch (its FAQ), i.e.
// kCmuLengthScale = (1/0.45) · 2.54/100 m ≈ 0.0564444 m; BvhReadOptions::Cmu() selects it.
// Files of unknown origin: the default scale is 1 (file units taken as metres).
//
// Errors: ReadBvh* return Expected<BvhClip> whose message is "<file>:<line>: <what>", e.g.
// "131_01.bvh:190: frame 2: expected 96 values, found 95". Malformed input never crashes and
// never recurses: the hierarchy is parsed iteratively with a nesting limit.
//
// Thread-safety: all functions are reentrant; they share no state.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/expected.h"
#include "skeleton/skeleton.h"

namespace ikopt {

/// CMU database length unit in metres: (1/0.45) inch = (1/0.45) · 0.0254 m ≈ 0.0564444 m.
inline constexpr double kCmuLengthScale = (1.0 / 0.45) * 2.54 / 100.0;

/// One BVH channel. Position channels are in length units, rotation channels are angles.
enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

/// "Xposition", ..., "Zrotation".
const char* BvhChannelName(BvhChannel channel);
/// True for the three position channels.
bool IsBvhPositionChannel(BvhChannel channel);
/// Axis index 0, 1, 2 for X, Y, Z.
int BvhChannelAxis(BvhChannel channel);

/// One ROOT or JOINT of the hierarchy.
struct BvhJoint {
  std::string name;
  /// Index of the parent in BvhClip::joints, -1 for a ROOT. Parents precede their children.
  int parent = -1;
  /// OFFSET as written in the file (file units), and the same in metres (offset_file × scale).
  /// The writer uses offset_m.
  Eigen::Vector3d offset_file = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  /// CHANNELS in file order (possibly empty).
  std::vector<BvhChannel> channels;
  /// Column of this joint's first channel in BvhClip::motion; its channels are the columns
  /// [first_channel, first_channel + channels.size()).
  int first_channel = 0;
  /// The End Site offset, if the joint has one (file units and metres; the writer uses end_m).
  std::optional<Eigen::Vector3d> end_file;
  std::optional<Eigen::Vector3d> end_m;
};

/// A BVH file in memory: hierarchy and motion, in SI units.
struct BvhClip {
  /// Joints in the order of the file (depth-first pre-order of the hierarchy).
  std::vector<BvhJoint> joints;
  /// Metres per file length unit (the scale used when read; the writer divides by it).
  double length_scale = 1.0;
  /// Seconds per frame ("Frame Time:").
  double frame_time = 1.0 / 30.0;
  /// frames × channels: one row per frame, one column per channel in file order. Position
  /// channels in metres, rotation channels in radians.
  Eigen::MatrixXd motion;

  int num_joints() const { return static_cast<int>(joints.size()); }
  int num_frames() const { return static_cast<int>(motion.rows()); }
  /// Total number of channels (sum over joints).
  int num_channels() const;
  /// Index of the joint named `name`, or std::nullopt.
  std::optional<int> FindJoint(const std::string& name) const;
};

/// Reader options.
struct BvhReadOptions {
  /// Metres per file length unit, applied to OFFSETs, End Sites and position channels when read.
  /// Must be finite and > 0. 1 by default; use Cmu() (kCmuLengthScale) for CMU files.
  double length_scale = 1.0;
  /// Maximal nesting depth of the hierarchy (ROOT is depth 1); deeper files are rejected.
  int max_depth = 1000;

  /// Options for the CMU motion-capture database (length_scale = kCmuLengthScale).
  static BvhReadOptions Cmu() {
    BvhReadOptions o;
    o.length_scale = kCmuLengthScale;
    return o;
  }
};

/// Reads a BVH file. Errors (unreadable file, syntax, wrong number of values on a frame line,
/// non-numeric, NaN or infinite values, missing MOTION, truncated file, unknown keyword or
/// channel, frame count mismatch, nesting deeper than max_depth, duplicate joint names) are
/// returned as "<path>:<line>: <what>". Bad options (length_scale not finite and > 0, max_depth
/// < 1) are reported the same way (line 0) rather than thrown.
Expected<BvhClip> ReadBvhFile(const std::string& path, const BvhReadOptions& options = {});
/// Reads BVH text; `source_name` stands for the file name in messages.
Expected<BvhClip> ReadBvhString(const std::string& text, const std::string& source_name,
                                const BvhReadOptions& options = {});

/// Writer options.
struct BvhWriteOptions {
  /// Significant digits of every number written (1..17). 15 keeps read → write → read exact to
  /// about 1e-15 relative while printing values such as 1.24777 as written.
  int significant_digits = 15;
};

/// Checks that a clip is consistent: joint names unique and non-empty (no line breaks, braces),
/// parents precede children and the joints are in depth-first pre-order, first_channel matches
/// the channel counts, motion has num_channels() columns, every number finite, length_scale and
/// frame_time > 0. Throws std::invalid_argument naming the field at fault.
void ValidateBvhClip(const BvhClip& clip);

/// BVH text of a clip: the same hierarchy and channels; lengths divided by clip.length_scale and
/// angles converted to degrees. Throws std::invalid_argument if ValidateBvhClip fails or the
/// options are out of range.
std::string WriteBvhString(const BvhClip& clip, const BvhWriteOptions& options = {});
/// Writes WriteBvhString(clip) to `path`. Returns true, or an error naming the path if the file
/// cannot be written. Throws std::invalid_argument as WriteBvhString.
Expected<bool> WriteBvhFile(const BvhClip& clip, const std::string& path,
                            const BvhWriteOptions& options = {});

/// Options of the conversion to a Skeleton.
struct BvhSkeletonOptions {
  /// Name of the fixed world link every ROOT hangs from (must not be a joint name).
  std::string world_link = "world";
  /// End Sites become user frames "<joint>" + end_suffix on the joint's link.
  std::string end_suffix = "_end";
};

/// A Skeleton made from a clip's hierarchy, with the map between BVH channels and DOF.
///
/// Each BVH joint J becomes a link named J and a joint named J from its parent's link (or the
/// world link) to it, with X_PJ = T(offset_m). Its channels become, in file order except that
/// position channels are moved ahead of rotation channels (they act along the parent's axes,
/// see the file comment): no channel → kFixed; three rotations → kBall; three positions and
/// three rotations → kFloating; anything else → kChannels. DOF names are "<joint>_<channel>",
/// e.g. "Hips_Zrotation"; all DOF are unbounded. The DOF value equals the channel value in SI
/// (metres or radians), so the link frame of J is exactly the BVH joint frame of J.
///
/// Thread-safety: immutable after construction; share freely.
struct BvhSkeleton {
  std::shared_ptr<const Skeleton> skeleton;
  /// dof_of_channel[c] = DOF index of clip channel (motion column) c; size num_channels.
  std::vector<int> dof_of_channel;
  /// channel_of_dof[i] = clip channel of DOF i; size skeleton->num_dofs().
  std::vector<int> channel_of_dof;

  /// The configuration θ (size num_dofs) of frame `frame` of `clip`: θ[dof_of_channel[c]] =
  /// motion(frame, c). Throws std::invalid_argument if frame is out of range or the clip's
  /// channel count differs.
  Eigen::VectorXd FrameConfiguration(const BvhClip& clip, int frame) const;
  /// Writes θ back into row `frame` of clip->motion (inverse of FrameConfiguration). Throws
  /// std::invalid_argument on a null clip, a frame out of range or a size mismatch.
  void SetFrameConfiguration(const Eigen::VectorXd& q, int frame, BvhClip* clip) const;
};

/// Builds the Skeleton of a clip (see BvhSkeleton). Throws std::invalid_argument if the clip is
/// inconsistent (ValidateBvhClip) or a name clashes (world_link equal to a joint name, an End
/// Site frame name equal to a joint name).
BvhSkeleton MakeBvhSkeleton(const BvhClip& clip, const BvhSkeletonOptions& options = {});

/// The same Skeleton with masses on its links: link_inertials[i] is the inertial of joint i's
/// link (clip.joints order); empty = all massless, as above. Throws as above, and if
/// link_inertials is neither empty nor of size clip.num_joints().
BvhSkeleton MakeBvhSkeleton(const BvhClip& clip, const BvhSkeletonOptions& options,
                            const std::vector<Inertial>& link_inertials);

}  // namespace ikopt
