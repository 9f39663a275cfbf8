// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// What a retarget is asked to do (the input of RetargetClip, character/retarget.h): which robot
// link follows which bone of the clip, how the clip is scaled and turned into the robot's world,
// the robot's rest pose that matches the clip's rest pose, contacts, speed limits and solver
// settings. A retarget map file (io/retarget_map_file.h, docs/retarget.md) is read into a
// RetargetMap; code can build one directly. Units SI (m, rad, s). What each field does to the
// solve is stated in character/retarget.h.
//
// Robot world W: z up, x the robot's forward (the direction its root link's x axis points in
// the rest pose), floor z = 0. Clip world B: the BVH's own axes, `bvh_up` up, `bvh_forward` the
// direction the figure faces in its rest pose (all channels zero).
//
// Thread-safety: plain data.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "character/foot_contacts.h"
#include "solver/solver_options.h"

namespace ikopt {

/// One robot link that follows one bone of the clip.
struct RetargetLink {
  std::string robot;  ///< a link (or frame) of the robot
  std::string bvh;    ///< a joint of the clip, or an End Site ("<joint>_end")
  /// p_LQ: the point of the robot link (its frame, m) that follows the bone's joint position;
  /// for a contact link, the point that rests on the floor during a contact (e.g. the sole).
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double position_weight = 1.0;     ///< weight of |p_WQ − target|² (target in m)
  double orientation_weight = 0.0;  ///< weight of |Log(R_targetᵀ R_WL)|² (rad)
  /// Locked to the floor while the bone is in contact (character/foot_contacts.h on the clip),
  /// and kept at z ≥ 0 (with its floor_points) at all times.
  bool contact = false;
  /// More points of the link (its frame, m) kept at z ≥ 0 at all times (a sole's corners).
  std::vector<Eigen::Vector3d> floor_points;
  std::string where;  ///< "map.json:12: links[3]" for messages (empty when built in code)
};

/// A retarget map.
struct RetargetMap {
  std::string source;      ///< file name for messages
  double bvh_scale = 1.0;  ///< metres per BVH length unit (for reading the BVH)
  Eigen::Vector3d bvh_up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d bvh_forward = Eigen::Vector3d::UnitZ();
  /// The link the floating base carries: must be the URDF's root link.
  std::string robot_root;
  std::string robot_root_where;
  /// Clip-to-robot length ratio; nullopt: "auto" (robot leg length / clip leg length, both
  /// measured in the rest poses from the root to the contact points along up).
  std::optional<double> scale;
  /// Robot configuration matching the clip's rest pose, by DOF name (others 0; the floating
  /// base at the identity). rest_pose_where[name] locates each entry for messages.
  std::map<std::string, double> rest_pose;
  std::map<std::string, std::string> rest_pose_where;
  std::vector<RetargetLink> links;
  /// Speed limit (rad/s or m/s) for every robot DOF but the floating base; the URDF's
  /// <limit velocity> applies where it is lower. nullopt: the URDF's only.
  std::optional<double> max_joint_speed;
  ContactDetectionOptions contacts;  ///< up is bvh_up
  int release_frames = 6;            ///< after a contact, its lock blends back to tracking (frames)
  /// At touchdown a lock's height settles from where the point was onto the floor (frames).
  int touchdown_frames = 6;
  /// Weight of the step from the previous frame, per DOF (1/rad², 1/m²): damps jitter.
  double smoothness_weight = 1e-3;
  /// Weight of the pull toward the rest pose (1/rad²): settles DOF no link decides.
  double posture_weight = 1e-5;
  std::string solver = "default";
  SolverOptions solver_options;      ///< iteration budget etc. (defaults: RetargetMap())
  double position_tolerance = 1e-3;  ///< m: a contact lock or floor point is met within this
  RetargetMap();
};

/// Per-run choices that are not part of the map file.
struct RetargetOptions {
  std::optional<int> first_frame, last_frame;  ///< frames retargeted (inclusive); default all
  std::string solver;                          ///< non-empty: overrides map.solver (--solver)
};

}  // namespace ikopt
