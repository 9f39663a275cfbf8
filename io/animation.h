// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Motion editing of BVH clips by whole-figure IK, frame by frame (the engine of `ikopt animate`).
//
// The figure is the clip's BVH skeleton with estimated masses (io/bvh_mass.h): the root joint
// floating (its position and rotation channels), every other joint its Euler channels. For each
// frame t of the edited range, one Zhao–Badler problem over all channels at once:
//
//   minimise Σ_goals wᵢ |rᵢ(θ; t)|²                      goals whose targets come from the clip:
//              + w_p Σ k_p,j (θ_j − θc_j(t))²            posture: toward the clip's own pose θc(t)
//              + w_s Σ k_s,j (θ_j − θs_j(t))²            smoothness: toward the previous frame
//   subject to the limits (io/bvh_limits.h) as bounds, locked channels held at θc(t).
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
//               clip (io/foot_contacts.h): held where the edited point was on the frame before
//               the contact began (so that two locked points of one foot never disagree), or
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

#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "io/expected.h"
#include "io/foot_contacts.h"
#include "solver/solver_options.h"

namespace ikopt {

/// One foot of a balance goal: its points (frames of the BVH skeleton, their origins) and the
/// half width of its footprint strip (m).
struct BalanceFoot {
  std::vector<std::string> frames;
  double half_width = 0.05;
  std::optional<ContactDetectionOptions> contacts;  ///< nullopt: the spec's
};

/// One goal of an animate goal file (names are resolved when the clip is known). `where` is the
/// "file:line: goals[i]" prefix used in error messages (empty for goals built in code).
struct AnimationGoal {
  enum class Kind { kFootLock, kPosition, kAim, kDirection, kBalance, kPosture, kSmoothness };
  Kind kind = Kind::kPosition;
  std::string name;  ///< default "<type>#<index>"
  double weight = 1.0;
  double position_tolerance = -1.0;  ///< m; < 0: the spec's
  double rotation_tolerance = -1.0;  ///< rad; < 0: the spec's
  std::string where;

  // foot_lock, position, aim, direction
  std::string frame;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< p_FQ, m
  // foot_lock
  std::optional<ContactDetectionOptions> contacts;  ///< nullopt: the spec's
  int release_frames = 12;
  bool track = true;
  /// Tracking and release are soft: their weight is weight × track_weight, and they are not
  /// judged (only locked frames are), so they never compete with a lock of the same foot.
  double track_weight = 1e-3;
  // position: exactly one of target (world point) and offset (from the clip's own position)
  std::optional<Eigen::Vector3d> target;
  std::optional<Eigen::Vector3d> offset;
  // aim (target) and direction
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       ///< in F
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  ///< in W
  // activity window of position / aim / direction (frames, inclusive) and the ramp length
  int first_frame = 0;
  int last_frame = std::numeric_limits<int>::max();
  int ramp_frames = 0;
  // balance
  std::vector<BalanceFoot> feet;
  // posture / smoothness: per-DOF stiffness k (1/rad² or 1/m²); `stiffness` for every DOF, the
  // map overrides by joint name (all its channels) or DOF name ("Hips_Xposition").
  double stiffness = 1.0;
  std::map<std::string, double> joint_stiffness;
  bool smooth_previous_only = false;  ///< smoothness "reference": "previous" (else previous+clip)
};

const char* AnimationGoalKindName(AnimationGoal::Kind kind);

/// What to do with a clip (an animate goal file, io/animation_file.h).
struct AnimationSpec {
  std::string source;      ///< file name for messages
  double bvh_scale = 1.0;  ///< metres per BVH length unit (for reading the BVH)
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  std::optional<int> first_frame;  ///< edited range (inclusive); nullopt: the whole clip
  std::optional<int> last_frame;
  ContactDetectionOptions contacts;
  std::vector<std::string> locked_joints;  ///< joints (all channels) or DOF held at the clip's
  bool lock_static_channels = true;        ///< hold channels the clip never changes (|Δ| ≤ 1e-9)
  double body_mass_kg = 73.0;
  std::string solver = "default";
  SolverOptions solver_options;      ///< max_iterations, step_tolerance, ... (tolerances: below)
  double position_tolerance = 1e-4;  ///< m, the per-goal success test (judged by the engine)
  double rotation_tolerance = 1e-3;  ///< rad
  std::vector<AnimationGoal> goals;

  /// Defaults of an animate goal file: 25 iterations, step tolerance 1e-9, no restarts.
  AnimationSpec();
};

/// Per-run choices that are not part of the goal file.
struct AnimateOptions {
  std::optional<BvhLimits> limits;  ///< joint limits (from --limits)
  std::string solver;               ///< non-empty: overrides spec.solver (--solver)
};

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
  BvhClip clip;  ///< the output: same hierarchy, edited motion (frames outside the range copied)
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
Expected<AnimationResult> AnimateClip(const BvhClip& clip, const AnimationSpec& spec,
                                      const AnimateOptions& options = {});

/// Per-frame statistics as CSV: frame,solve_us,solve_cpu_us,iterations,status,solver_status,
/// <goal name>... (its error, empty where inactive),max_joint_velocity,max_velocity_joint,
/// root_speed,reason. One header row; fields with commas or quotes are quoted.
std::string AnimationStatsCsv(const AnimationResult& result);

/// Joint angular speed (rad/s) of every clip joint with rotation channels between two frames of
/// `clip` (a, b), see AnimationFrameStats::max_joint_velocity; index = clip joint (0 for joints
/// without rotation channels). Throws std::invalid_argument on frames out of range.
std::vector<double> JointAngularSpeeds(const BvhClip& clip, int a, int b);

}  // namespace ikopt
