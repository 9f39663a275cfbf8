// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Motion editing of BVH clips by whole-figure IK, frame by frame (the engine of `ikopt animate`).
//
// The figure is the clip's BVH skeleton with estimated masses (character/figure_masses.h): the root
// joint floating (its position and rotation channels), every other joint its Euler channels. For
// each frame t of the edited range, one Zhao–Badler problem over all channels at once:
//
//   minimise Σ_goals wᵢ |rᵢ(θ; t)|²                      goals whose targets come from the clip:
//              + w_p Σ k_p,j (θ_j − θc_j(t))²            posture: toward the clip's own pose θc(t)
//              + w_s Σ k_s,j (θ_j − θs_j(t))²            smoothness: toward the previous frame
//   subject to the limits (character/figure_limits.h) as bounds, locked channels held at θc(t).
//
// Smoothness reference θs(t): "previous+clip" (default) is the previous frame's solution moved by
// the clip's own motion, θ*(t−1) + θc(t) − θc(t−1): it penalises changes of the edit (θ − θc) from
// frame to frame, so an unedited stretch reproduces the clip exactly and Euler-angle wraps of the
// clip carry through; "previous" is θ*(t−1) itself (penalises the output's joint velocity, lags
// behind fast motion). The first edited frame uses θs = θc(t).
// Warm start: every frame starts from θs(t) (the previous solution, moved by the clip's motion).
//
// Goals (AnimationGoal::Kind), all targets in the world frame of the BVH (m, rad):
//   foot_lock   a point (`frame`, `point`) is locked during each contact detected on the source
//               clip (character/foot_contacts.h): held where the edited point was on the frame
//               before the contact began (so that two locked points of one foot never disagree), or
//               where the clip has it for a contact already under way at the first edited frame.
//               After the contact its target blends back to the clip's trajectory over
//               `release_frames` (smoothstep); outside contacts (with `track`) it follows the
//               clip's trajectory. Tracking and release are soft (weight × track_weight, not
//               judged); only locked frames count for the frame's status.
//   position    a point reaches `target` (world) or its own clip position + `offset`.
//   aim         an axis of a frame points at `target` (a head looking at a point).
//   direction   an axis of a frame keeps a world direction (a glass upright).
//   balance     the centre of mass projects into the support polygon: the convex hull of the
//               footprints of the feet in contact (each foot a strip ±half_width around the
//               segment through its points' targets) — skipped in frames with no foot down.
//   posture, smoothness   the preference terms above (per-DOF stiffness).
//   collision   the figure's bone capsules (character/bone_capsules.h; radii from the limits'
//               "radius", else 0.15 × the bone length, at least 1 cm) at least `margin` apart
//               (objectives/collision_goal.h), in every frame; pairs of adjacent bones and pairs
//               closer than margin + smoothing in some source frame of the edited range are
//               not checked, nor `ignore_pairs`; `bones` restricts the capsules. Each frame's
//               problem holds the pairs within margin + smoothing + 5 cm of its warm start; the
//               answer is judged on every pair, and the frame solved again with all of them if
//               one is inside the margin (solve_us etc. then sum both solves). With a
//               collision goal (weight > 0) the priority levels are: 0 the locked feet and the
//               collision goal, 1 the other judged goals (reach, aim, direction, balance), 2
//               tracking and the preferences — a reach never pulls a bone into another. Without
//               one: 0 the judged goals, 1 tracking and preferences.
// position/aim/direction/balance are active in [first_frame, last_frame]. Over `ramp_frames` at
// both ends of the window the target blends (smoothstep s) from what the edited figure does by
// itself — the clip's motion of the point (or axis) plus the edit it already had on the frame
// before the window opened — to the goal's target; balance ramps in by shrinking the support
// polygon, scaled about its centre by λ = 1 + (1 − s)(λ₀ − 1) from λ₀ (the scale that contained
// the edited centre of mass when the window opened) to 1. So a goal never makes the figure jump.
// Every frame is minimised to a stationary point (the solve
// tolerances are 0; the stop is the step tolerance or the iteration budget), then each goal is
// judged by us against its tolerance: status "converged" (every goal within tolerance) or
// "best-effort" with the reason (the worst goal, its error and tolerance); a backend failure gives
// "numerical-failure" and the frame keeps its warm start.
//
// Thread-safety: AnimateClip is reentrant (everything it uses is local).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "character/foot_contacts.h"
#include "character/motion.h"
#include "character/motion_edit_spec.h"
#include "common/expected.h"

namespace ikopt {

/// A goal's target in one frame (for the SVG markers).
struct GoalMarker {
  int goal = 0;  ///< index into AnimationResult::goal_names
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

/// Statistics of one edited frame.
struct AnimationFrameStats {
  int frame = 0;
  double solve_us = 0.0;      ///< wall-clock time of the solve, µs
  double solve_cpu_us = 0.0;  ///< CPU time of the solving thread during the solve, µs
  int iterations = 0;
  std::string status;         ///< "converged" | "best-effort" | "numerical-failure"
  std::string solver_status;  ///< the backend's SolveStatus name
  std::string reason;         ///< why not converged (empty when converged)
  /// Per goal (AnimationResult::goal_names): its error at the solution — position goals in m,
  /// orientation-like in rad, preference terms |r| (unitless); NaN where inactive this frame.
  std::vector<double> goal_error;
  /// Largest joint angular speed of the output between frame t−1 and t (rad/s): over joints, the
  /// angle of R_j(t−1)ᵀ R_j(t) / Δt with R_j the joint's rotation channels composed. Root
  /// translation is not an angle; its speed is root_speed.
  double max_joint_velocity = 0.0;
  std::string max_velocity_joint;
  double root_speed = 0.0;  ///< m/s
  std::vector<GoalMarker> markers;
  /// The balance goal's support polygon this frame (world points, counter-clockwise about up):
  /// the feet's; during the goal's ramp-in the goal uses it scaled up about its centre (see
  /// docs/character.md). Empty when no balance goal was active.
  std::vector<Eigen::Vector3d> support_polygon;
};

/// The edit of a clip.
struct AnimationResult {
  Motion clip;  ///< the output: same hierarchy, edited motion (frames outside the range copied)
  int first_frame = 0, last_frame = -1;  ///< the edited range
  std::vector<std::string> goal_names;
  std::vector<std::string> goal_types;
  std::vector<AnimationFrameStats> frames;  ///< one per edited frame, in order
  /// Per foot_lock goal (index into goal_names): its detected contacts on the source clip.
  std::map<int, std::vector<ContactInterval>> contacts;
  int num_converged() const;
};

/// Edits `clip` as `spec` says. Errors (as values, naming the goal file, line and goal field):
/// a clip with zero frames, a goal naming a frame the BVH lacks ("goals[1].frame: 'LeftFoot' is
/// neither a joint nor an End Site of the BVH"), a locked joint the BVH lacks, a range outside
/// the clip, bad goal parameters, an unknown solver. Never throws.
Expected<AnimationResult> AnimateClip(const Motion& clip, const AnimationSpec& spec,
                                      const AnimateOptions& options = {});

}  // namespace ikopt
