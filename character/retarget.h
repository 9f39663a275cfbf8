// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Motion retargeting: a clip of one skeleton (a human BVH) played by another (a humanoid robot
// from URDF, with a floating base above its root link), frame by frame, by whole-body IK — the
// engine of `ikopt retarget` (docs/retarget.md). Units SI; frames as in character/retarget_spec.h.
//
// Clip to robot world. With û the unit bvh_up and f̂ bvh_forward made orthogonal to û, R_WB is
// the rotation taking f̂ to +x and û to +z. A clip point p_B maps to
//   p_W = s · R_WB (p_B − g û),
// where s is the map's scale (or "auto": robot leg / clip leg, each the height of the root above
// the mean of the contact points in its rest pose) and g the clip's ground (contacts.ground, or
// the lowest height of any contact bone over the clip), so the clip's floor lands on z = 0.
// Rest offsets: with the robot in its rest pose (floating base at the identity) and the clip in
// its rest pose (all channels 0), each link's offset to its bone is
//   O_i = (R_WB R_B,bone_i^rest)ᵀ R_W,link_i^rest,
// and its orientation target in frame t is R_WB R_B,bone_i(t) O_i.
//
// Per frame t, one lexicographic problem (solver/solver_options.h priorities) over every robot
// DOF at once, warm-started from frame t − 1:
//   level 0  contact locks: during a contact of a contact link's bone (DetectContacts on the
//            bone's clip trajectory), its point is held horizontally where it was on the frame
//            before the contact began (touchdown), and its height settles from there onto the
//            floor (z = 0) over touchdown_frames (smoothstep) — a contact under way at the first
//            frame is put where the clip puts it, on the floor; and floor: every contact point
//            and floor point keeps z ≥ 0 (objectives/half_space_goal.h), in every frame;
//   level 1  tracking: Σ_i w_p,i |p_WQ,i − s R_WB(p_B,i(t) − g û)|² + w_o,i |Log(R_targetᵀ
//   R_WL,i)|²
//            (a contact link released from a lock blends its target back over release_frames),
//            plus smoothness_weight |θ − θ(t−1)|² and posture_weight |θ − θ_rest|² (joints only).
//   bounds   the URDF limits, intersected with the speed limits as per-frame bounds
//            θ(t−1) − v Δt ≤ θ ≤ θ(t−1) + v Δt (v: the URDF's <limit velocity>, capped by
//            max_joint_speed; the floating base is not speed limited), so limits and speeds hold
//            exactly. The first frame starts from the rest pose with the root on its target.
// A frame is "converged" when every level-0 goal is within position_tolerance, "best-effort"
// with the worst one as the reason otherwise (e.g. a lock a speed limit would not let the leg
// hold), "numerical-failure" if the backend failed (the frame keeps its warm start).
// Tracking errors are reported, not judged: a robot with other proportions cannot match them.
//
// Determinism: one thread, no wall-clock budget, fixed seeds: the same inputs give the same q
// bit for bit (the timing statistics differ from run to run).
//
// Thread-safety: RetargetClip is reentrant.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "character/foot_contacts.h"
#include "character/motion.h"
#include "character/retarget_spec.h"
#include "common/expected.h"
#include "skeleton/skeleton.h"

namespace ikopt {

/// Statistics of one retargeted frame.
struct RetargetFrameStats {
  int frame = 0;              ///< clip frame index
  double solve_us = 0.0;      ///< wall-clock time of the solve, µs
  double solve_cpu_us = 0.0;  ///< CPU time of the solving thread, µs
  int iterations = 0;
  std::string status;  ///< "converged" | "best-effort" | "numerical-failure"
  std::string reason;  ///< why not converged (empty when converged)
  /// Per map link: |p_WQ − target| (m; NaN when its position weight is 0 and it is no contact
  /// link) and the rotation angle to its target (rad; NaN when its orientation weight is 0).
  std::vector<double> position_error, rotation_error;
  /// Per map link: horizontal distance of a locked contact point from where its contact began
  /// (m; the slide); NaN when not locked.
  std::vector<double> contact_slide;
  /// Per map link: distance of a locked contact point from its lock target this frame (m;
  /// judged against position_tolerance); NaN when not locked.
  std::vector<double> lock_error;
  /// The contact locks held this frame (world points, m).
  std::vector<Eigen::Vector3d> locks;
  double lowest_floor_point = 0.0;  ///< min z over every contact and floor point (m)
  double max_speed_ratio = 0.0;  ///< max over DOF |θ(t) − θ(t−1)| / (v Δt) (0 on frame one)
  std::string max_speed_dof;
};

/// The retargeted motion.
struct RetargetResult {
  std::shared_ptr<const Skeleton> robot;
  int first_frame = 0, last_frame = -1;  ///< clip frames retargeted (inclusive)
  double frame_time = 0.0;               ///< s
  std::vector<Eigen::VectorXd> q;        ///< robot configuration per frame (first..last)
  std::vector<RetargetFrameStats> frames;
  std::vector<std::string> link_names;  ///< "robot<-bvh" per map link
  /// Per map link: the contacts of its bone on the clip (empty for non-contact links).
  std::vector<std::vector<ContactInterval>> contacts;
  // Clip to robot world (file comment): p_W = scale · R_WB (p_B − ground · û).
  double scale = 1.0;
  double ground = 0.0;
  Eigen::Vector3d up_B = Eigen::Vector3d::UnitY();
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();
  Eigen::Vector3d ToRobotWorld(const Eigen::Vector3d& p_B) const {
    return scale * (R_WB * (p_B - ground * up_B));
  }

  int num_converged() const;
  // Quality summary over the frames.
  double worst_contact_slide() const;      ///< m
  double worst_floor_penetration() const;  ///< m (≥ 0)
  double worst_speed_ratio() const;
};

/// Retargets `clip` onto `robot` (loaded with a floating base above its root link, e.g.
/// LoadUrdfFile with floating_base) as `map` says; `robot_source` names the model in messages.
/// Errors (as values, naming the map file, line and field): a link or bone the models lack, a
/// robot_root that is not the root link, a rest pose entry unknown or outside the limits, a clip
/// whose figure is not 0.2–4 m tall at bvh_scale, "auto" scale without contact links, frames
/// outside the clip, an unknown solver. Never throws.
Expected<RetargetResult> RetargetClip(const Motion& clip, std::shared_ptr<const Skeleton> robot,
                                      const std::string& robot_source, const RetargetMap& map,
                                      const RetargetOptions& options = {});

}  // namespace ikopt
