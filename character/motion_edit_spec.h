// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// What a motion edit is asked to do (the input of AnimateClip, character/motion_edit.h): the
// goals on the figure, with their targets, windows and weights, the edited range, contact
// detection, locks, body mass and solver settings. An animate goal file (io/animation_file.h)
// is read into an AnimationSpec; code can build one directly. Units SI (m, rad, kg, s); targets
// in the clip's world frame. What each goal means is stated in character/motion_edit.h.
//
// Thread-safety: plain data.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "character/figure_limits.h"
#include "character/figure_masses.h"
#include "character/foot_contacts.h"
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
  enum class Kind {
    kFootLock,
    kPosition,
    kAim,
    kDirection,
    kBalance,
    kPosture,
    kSmoothness,
    kCollision
  };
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
  // collision: bone capsules (character/bone_capsules.h) kept `margin` apart (m, ≥ 0; the
  // hinge band `smoothing`, m, > 0; objectives/collision_goal.h); pairs of bones (joint names)
  // not checked besides the automatic ones; the bones that carry capsules (empty: all).
  double margin = 0.01;
  double smoothing = 0.005;
  std::vector<std::pair<std::string, std::string>> ignore_pairs;
  std::vector<std::string> bones;
};

const char* AnimationGoalKindName(AnimationGoal::Kind kind);

/// What to do with a clip (what an animate goal file, io/animation_file.h, describes).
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
  /// Segment masses of the figure (character/figure_masses.h); empty: every bone by its length.
  /// An animate goal file sets the default table, data/masses/de_leva_cmu.json
  /// (io/mass_table_file.h); `ikopt animate --masses FILE` another.
  std::vector<SegmentMass> mass_table;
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
  std::optional<FigureLimits> limits;  ///< joint limits (`ikopt animate --limits`)
  std::string solver;                  ///< non-empty: overrides spec.solver (--solver)
};

}  // namespace ikopt
