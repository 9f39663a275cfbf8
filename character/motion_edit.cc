// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/motion_edit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "character/bone_capsules.h"
#include "character/figure_masses.h"
#include "character/support_polygon.h"
#include "collision/link_distance.h"
#include "common/thread_cpu_time.h"
#include "objectives/aim_goal.h"
#include "objectives/collision_goal.h"
#include "objectives/direction_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/support_polygon_goal.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"

namespace ikopt {

int AnimationResult::num_converged() const {
  int n = 0;
  for (const AnimationFrameStats& f : frames) n += f.status == "converged" ? 1 : 0;
  return n;
}

namespace {

using Kind = AnimationGoal::Kind;

// A 3-D point of a frame (its `point` offset) over every frame of the clip.
struct Trajectory {
  FrameId frame;
  Eigen::Vector3d p_F = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> p_W;
};

// A goal resolved against the skeleton, with everything precomputed over the clip.
struct Compiled {
  const AnimationGoal* spec = nullptr;
  std::string name;
  FrameId frame;
  int trajectory = -1;  // index into trajectories (point goals)
  // foot_lock: the detected contacts, per frame the contact containing it (or −1), and per frame
  // after a contact the contact being released (or −1) with the blend weight s.
  std::vector<ContactInterval> contacts;
  ContactTimeline timeline;
  std::vector<Eigen::Vector3d> lock;  // per contact: where it is locked (set online)
  // This frame's target of a foot_lock (set by SolveFrame before the terms are built) and
  // whether it is a lock (judged, full weight) or tracking/release (weight × track_weight).
  std::optional<Eigen::Vector3d> target_now;
  bool locked_now = false;
  double pos_tol = 0.0, rot_tol = 0.0;
  // balance
  struct Foot {
    std::vector<int> trajectories;
    std::vector<int> lock_goal;  // per point: foot_lock goal index giving its target, or -1
    double half_width = 0.05;
    std::vector<bool> down;  // per frame: in contact
  };
  std::vector<Foot> feet;
  // posture / smoothness
  Eigen::VectorXd k;
  bool any_k = false;
  // DOF that move what the goal looks at (balance: every DOF that moves some mass); empty for
  // preferences.
  std::vector<int> dofs;
  // Windowed goals: the edit already applied to what the goal moves when its window opened
  // (the point's offset from the clip, the frame's rotation from the clip's; balance: the scale
  // of the support polygon that contained the centre of mass), so that the ramp starts from
  // where the edited figure is, not from the clip.
  bool window_open = false;
  Eigen::Vector3d ramp_offset = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ramp_rotation = Eigen::Matrix3d::Identity();
  double ramp_scale = 1.0;
  // collision: the goal over the figure's bone capsules with every checked pair, built once
  // (immutable), its allowed-pair matrix and options (for the per-frame near-pair goal).
  std::shared_ptr<const CollisionGoal> collision;
  AllowedCollisionMatrix collision_allowed;
  std::vector<std::vector<int>> link_dofs;  // per link entry of its model: the DOF moving it
};

// Pairs of the collision goal farther apart than margin + band + kCollisionLookahead (m) at a
// frame's warm start are left out of that frame's problem (their residual is 0 there and stays
// 0 unless a bone moves that far within the frame); the answer is then checked against every
// pair, and the frame is solved again with all of them if one is inside the margin.
constexpr double kCollisionLookahead = 0.05;

// The DOF that move some mass: those driving a segment whose subtree (itself and everything
// below it) carries mass, ascending. The centre-of-mass Jacobian (Kinematics::
// CenterOfMassJacobian) has a column only for them; the others (a massless finger chain, say)
// leave the centre of mass where it is, so a balance goal does not depend on them.
std::vector<int> MassMovingDofs(const Skeleton& sk) {
  const std::vector<Segment>& segs = sk.segments();
  std::vector<double> subtree(segs.size(), 0.0);
  for (int s = static_cast<int>(segs.size()) - 1; s >= 0; --s) {  // children after parents
    subtree[s] += segs[s].mass;
    if (segs[s].parent >= 0) subtree[segs[s].parent] += subtree[s];
  }
  std::vector<bool> moves(sk.num_dofs(), false);
  for (size_t s = 0; s < segs.size(); ++s) {
    if (segs[s].dof >= 0 && subtree[s] > 0.0) moves[segs[s].dof] = true;
  }
  std::vector<int> dofs;
  for (int d = 0; d < sk.num_dofs(); ++d) {
    if (moves[d]) dofs.push_back(d);
  }
  return dofs;
}

std::string Millimetres(double m) {
  std::ostringstream s;
  s.precision(3);
  s << m * 1000.0 << " mm";
  return s.str();
}

std::string Degrees(double rad) {
  std::ostringstream s;
  s.precision(3);
  s << rad * 180.0 / M_PI << " deg";
  return s.str();
}

class Animator {
 public:
  Animator(const Motion& clip, const AnimationSpec& spec, const AnimateOptions& options)
      : clip_(clip), spec_(spec), options_(options) {}

  Expected<AnimationResult> Run() {
    using E = Expected<AnimationResult>;
    const std::string src = spec_.source.empty() ? "goals" : spec_.source;
    try {
      ValidateMotion(clip_);
    } catch (const std::exception& e) {
      return E::Error("bvh: " + std::string(e.what()));
    }
    if (clip_.num_frames() == 0) return E::Error("bvh: the clip has no frames (Frames: 0)");
    if (!(spec_.up.allFinite() && spec_.up.norm() > 1e-12)) {
      return E::Error(src + ": up: must be a non-zero vector");
    }
    up_ = spec_.up.normalized();
    const int n = clip_.num_frames();
    first_ = spec_.first_frame.value_or(0);
    last_ = spec_.last_frame.value_or(n - 1);
    if (first_ < 0 || last_ >= n || first_ > last_) {
      return E::Error(src + ": range: [" + std::to_string(first_) + ", " + std::to_string(last_) +
                      "] is not within the clip's frames [0, " + std::to_string(n - 1) + "]");
    }
    try {
      FigureMassOptions mass;
      mass.total_mass_kg = spec_.body_mass_kg;
      mass.table = spec_.mass_table;
      figure_ = MakeFigureSkeletonWithMasses(clip_, mass);
    } catch (const std::exception& e) {
      return E::Error(src + ": " + e.what());
    }
    const Skeleton& sk = *figure_.skeleton;
    const std::string solver_name = options_.solver.empty() ? spec_.solver : options_.solver;
    solver_ = MakeSolver(solver_name);
    if (!solver_) return E::Error(src + ": solver: unknown solver '" + solver_name + "'");

    // Source configurations.
    qc_.resize(n);
    for (int t = 0; t < n; ++t) qc_[t] = figure_.FrameConfiguration(clip_, t);

    // Bounds: the limits, then the locked channels.
    base_bounds_ = std::make_unique<JointBounds>(sk);
    if (options_.limits) {
      try {
        ApplyFigureLimits(*options_.limits, figure_, base_bounds_.get());
      } catch (const std::exception& e) {
        return E::Error(std::string("limits: ") + e.what());
      }
    }
    locked_.assign(sk.num_dofs(), false);
    for (const std::string& name : spec_.locked_joints) {
      if (const auto j = sk.FindJoint(name)) {
        const JointInfo& ji = sk.joint(*j);
        for (int k = 0; k < ji.num_dofs; ++k) locked_[ji.first_dof + k] = true;
      } else if (const auto d = sk.FindDof(name)) {
        locked_[*d] = true;
      } else {
        return E::Error(src + ": locked_joints: '" + name +
                        "' is neither a joint nor a channel (<joint>_<channel>) of the BVH");
      }
    }
    if (spec_.lock_static_channels) {
      for (int c = 0; c < clip_.num_channels(); ++c) {
        const auto col = clip_.values.col(c);
        if (col.maxCoeff() - col.minCoeff() <= 1e-9) locked_[figure_.dof_of_channel[c]] = true;
      }
    }

    // Goals.
    for (size_t i = 0; i < spec_.goals.size(); ++i) {
      if (std::string err = Compile(static_cast<int>(i)); !err.empty()) return E::Error(err);
    }
    ComputeTrajectories();
    for (size_t i = 0; i < goals_.size(); ++i) {
      if (std::string err = Prepare(static_cast<int>(i)); !err.empty()) return E::Error(err);
    }

    AnimationResult result;
    result.clip = clip_;
    result.first_frame = first_;
    result.last_frame = last_;
    for (const Compiled& g : goals_) {
      result.goal_names.push_back(g.name);
      result.goal_types.push_back(AnimationGoalKindName(g.spec->kind));
    }
    for (size_t i = 0; i < goals_.size(); ++i) {
      if (goals_[i].spec->kind == Kind::kFootLock) {
        result.contacts[static_cast<int>(i)] = goals_[i].contacts;
      }
    }
    Eigen::VectorXd q_prev;
    for (int t = first_; t <= last_; ++t) {
      AnimationFrameStats st;
      st.frame = t;
      Eigen::VectorXd q;
      if (std::string err = SolveFrame(t, q_prev, &q, &st); !err.empty()) return E::Error(err);
      figure_.SetFrameConfiguration(q, t, &result.clip);
      q_prev = q;
      result.frames.push_back(std::move(st));
    }
    // Joint speeds of the output (frame t against t − 1).
    const int root = 0;
    for (AnimationFrameStats& st : result.frames) {
      const int t = st.frame;
      if (t == 0) continue;
      const std::vector<double> w = JointAngularSpeeds(result.clip, t - 1, t);
      for (size_t j = 0; j < w.size(); ++j) {
        if (w[j] > st.max_joint_velocity) {
          st.max_joint_velocity = w[j];
          st.max_velocity_joint = result.clip.joints[j].name;
        }
      }
      st.root_speed = (JointChannelTranslation(result.clip, root, t) -
                       JointChannelTranslation(result.clip, root, t - 1))
                          .norm() /
                      result.clip.frame_time;
    }
    return result;
  }

 private:
  std::string Where(const AnimationGoal& g, int i) const {
    if (!g.where.empty()) return g.where;
    return (spec_.source.empty() ? std::string("goals") : spec_.source) + ": goals[" +
           std::to_string(i) + "]";
  }

  std::optional<FrameId> ResolveFrame(const std::string& name, const std::string& where,
                                      const std::string& field, std::string* err) const {
    const auto f = figure_.skeleton->FindFrame(name);
    if (!f || name == "world") {
      *err = where + "." + field + ": '" + name +
             "' is neither a joint nor an End Site of the BVH (End Sites are named "
             "<joint>_end)";
      return std::nullopt;
    }
    return f;
  }

  int AddTrajectory(FrameId f, const Eigen::Vector3d& p_F) {
    for (size_t i = 0; i < trajectories_.size(); ++i) {
      if (trajectories_[i].frame == f && trajectories_[i].p_F == p_F) return static_cast<int>(i);
    }
    trajectories_.push_back({f, p_F, {}});
    return static_cast<int>(trajectories_.size()) - 1;
  }

  // Checks a goal and resolves its names.
  std::string Compile(int i) {
    const AnimationGoal& g = spec_.goals[i];
    const std::string where = Where(g, i);
    const Skeleton& sk = *figure_.skeleton;
    Compiled c;
    c.spec = &g;
    c.name = g.name.empty() ? std::string(AnimationGoalKindName(g.kind)) + "#" + std::to_string(i)
                            : g.name;
    for (const Compiled& other : goals_) {
      if (other.name == c.name) return where + ".name: duplicate goal name '" + c.name + "'";
    }
    if (!(std::isfinite(g.weight) && g.weight >= 0.0)) {
      return where + ".weight: must be finite and >= 0";
    }
    c.pos_tol = g.position_tolerance >= 0.0 ? g.position_tolerance : spec_.position_tolerance;
    c.rot_tol = g.rotation_tolerance >= 0.0 ? g.rotation_tolerance : spec_.rotation_tolerance;
    std::string err;
    switch (g.kind) {
      case Kind::kFootLock:
      case Kind::kPosition:
      case Kind::kAim:
      case Kind::kDirection: {
        const auto f = ResolveFrame(g.frame, where, "frame", &err);
        if (!f) return err;
        if (!g.point.allFinite()) return where + ".point: not finite";
        c.frame = *f;
        c.trajectory = AddTrajectory(*f, g.point);
        c.dofs = sk.SupportingDofs(*f);
        if (g.kind == Kind::kFootLock) {
          if (g.release_frames < 0) return where + ".release_frames: must be >= 0";
          if (!(std::isfinite(g.track_weight) && g.track_weight >= 0.0)) {
            return where + ".track_weight: must be finite and >= 0";
          }
          try {
            g.contacts.value_or(spec_.contacts).Validate();
          } catch (const std::exception& e) {
            return where + "." + e.what();
          }
        }
        if (g.kind == Kind::kPosition && g.target.has_value() == g.offset.has_value()) {
          return where + ": a position goal needs exactly one of target and offset";
        }
        if (g.kind == Kind::kAim && !g.target) return where + ".target: required";
        if (g.kind == Kind::kAim || g.kind == Kind::kDirection) {
          if (!(g.axis.allFinite() && g.axis.norm() > 1e-12)) {
            return where + ".axis: must be a non-zero vector";
          }
        }
        if (g.kind == Kind::kDirection &&
            !(g.direction.allFinite() && g.direction.norm() > 1e-12)) {
          return where + ".direction: must be a non-zero vector";
        }
        if ((g.target && !g.target->allFinite()) || (g.offset && !g.offset->allFinite())) {
          return where + ": target/offset not finite";
        }
        if (g.ramp_frames < 0) return where + ".ramp_frames: must be >= 0";
        if (g.first_frame > g.last_frame) return where + ".frames: first > last";
        break;
      }
      case Kind::kBalance: {
        if (g.feet.empty()) return where + ".feet: at least one foot is required";
        for (size_t k = 0; k < g.feet.size(); ++k) {
          const BalanceFoot& foot = g.feet[k];
          const std::string fw = where + ".feet[" + std::to_string(k) + "]";
          if (foot.frames.empty()) return fw + ".frames: at least one frame is required";
          if (!(std::isfinite(foot.half_width) && foot.half_width > 0.0)) {
            return fw + ".half_width: must be finite and > 0";
          }
          try {
            foot.contacts.value_or(spec_.contacts).Validate();
          } catch (const std::exception& e) {
            return fw + "." + e.what();
          }
          Compiled::Foot cf;
          cf.half_width = foot.half_width;
          for (size_t m = 0; m < foot.frames.size(); ++m) {
            const auto f =
                ResolveFrame(foot.frames[m], fw, "frames[" + std::to_string(m) + "]", &err);
            if (!f) return err;
            cf.trajectories.push_back(AddTrajectory(*f, Eigen::Vector3d::Zero()));
          }
          c.feet.push_back(std::move(cf));
        }
        if (sk.TotalMass() <= 0.0) return where + ": the figure has no mass";
        c.dofs = MassMovingDofs(sk);  // the centre of mass
        break;
      }
      case Kind::kPosture:
      case Kind::kSmoothness: {
        if (!(std::isfinite(g.stiffness) && g.stiffness >= 0.0)) {
          return where + ".stiffness: must be finite and >= 0";
        }
        c.k = Eigen::VectorXd::Constant(sk.num_dofs(), g.stiffness);
        for (const auto& [name, k] : g.joint_stiffness) {
          if (!(std::isfinite(k) && k >= 0.0)) {
            return where + ".stiffness." + name + ": must be finite and >= 0";
          }
          if (const auto j = sk.FindJoint(name)) {
            const JointInfo& ji = sk.joint(*j);
            for (int d = 0; d < ji.num_dofs; ++d) c.k[ji.first_dof + d] = k;
          } else if (const auto d = sk.FindDof(name)) {
            c.k[*d] = k;
          } else {
            return where + ".stiffness." + name +
                   ": neither a joint nor a channel (<joint>_<channel>) of the BVH";
          }
        }
        for (int d = 0; d < sk.num_dofs(); ++d) {
          if (locked_[d]) c.k[d] = 0.0;  // held exactly: a residual would only cost time
        }
        c.any_k = (c.k.array() > 0.0).any();
        break;
      }
      case Kind::kCollision: {
        if (std::string e = CompileCollision(g, where, &c); !e.empty()) return e;
        if (g.weight > 0.0) has_collision_ = true;
        break;
      }
    }
    goals_.push_back(std::move(c));
    return "";
  }

  // The collision goal over bone capsules (character/bone_capsules.h): radii from the limits
  // file, pairs within margin + band in some source frame of the edited range left unchecked.
  std::string CompileCollision(const AnimationGoal& g, const std::string& where, Compiled* c) {
    const Skeleton& sk = *figure_.skeleton;
    if (!(std::isfinite(g.margin) && g.margin >= 0.0)) {
      return where + ".margin: must be finite and >= 0";
    }
    if (!(std::isfinite(g.smoothing) && g.smoothing > 0.0)) {
      return where + ".smoothing: must be finite and > 0";
    }
    auto not_a_joint = [&](const std::string& field, const std::string& name) {
      return where + "." + field + ": '" + name + "' is not a joint of the BVH";
    };
    for (size_t k = 0; k < g.bones.size(); ++k) {
      if (!clip_.FindJoint(g.bones[k])) {
        return not_a_joint("bones[" + std::to_string(k) + "]", g.bones[k]);
      }
    }
    for (size_t k = 0; k < g.ignore_pairs.size(); ++k) {
      const std::string names[2] = {g.ignore_pairs[k].first, g.ignore_pairs[k].second};
      for (int e = 0; e < 2; ++e) {
        if (!clip_.FindJoint(names[e])) {
          return not_a_joint("ignore_pairs[" + std::to_string(k) + "][" + std::to_string(e) + "]",
                             names[e]);
        }
      }
    }
    BoneCapsuleOptions co;
    if (options_.limits) co.radius_m = options_.limits->bone_radius_m;
    co.bones = g.bones;
    BoneCapsules caps;
    try {
      caps = MakeBoneCapsules(clip_, figure_, co);
    } catch (const std::exception& e) {
      return where + ": " + e.what();
    }
    const CollisionModel& model = *caps.model;
    CollisionGoalOptions opt;
    opt.self = true;
    opt.margin = g.margin;
    opt.smoothing = g.smoothing;
    // A pair naming a bone without a capsule (length 0, radius 0, not in `bones`) is unchecked
    // anyway.
    for (const auto& p : g.ignore_pairs) {
      if (model.Find(p.first) && model.Find(p.second)) opt.ignore_pairs.push_back(p);
    }
    try {
      const std::vector<Eigen::VectorXd> source(qc_.begin() + first_, qc_.begin() + last_ + 1);
      c->collision_allowed = BoneCapsuleAllowedPairs(sk, model, source, g.margin + g.smoothing);
      c->collision = std::make_shared<CollisionGoal>(sk, caps.model, c->collision_allowed, opt);
    } catch (const std::exception& e) {
      return where + ": " + e.what() + " (" + std::to_string(model.num_links()) +
             " bones with capsules; pairs of adjacent bones and pairs within margin + smoothing in "
             "some source frame of the range are not checked)";
    }
    std::vector<bool> moves(sk.num_dofs(), false);
    for (const LinkGeometry& l : model.links()) {
      c->link_dofs.push_back(sk.SupportingDofs(l.frame));
      for (int d : c->link_dofs.back()) moves[d] = true;
    }
    for (int d = 0; d < sk.num_dofs(); ++d) {
      if (moves[d]) c->dofs.push_back(d);
    }
    return "";
  }

  // The collision goal over the pairs within margin + band + kCollisionLookahead at q (null if
  // none; the full goal if all are), and in *dofs the DOF it depends on (those moving the links
  // of its pairs), ascending.
  std::shared_ptr<const CollisionGoal> NearCollisionGoal(const Compiled& c,
                                                         const Eigen::VectorXd& q,
                                                         std::vector<int>* dofs) const {
    const Skeleton& sk = *figure_.skeleton;
    const CollisionGoal& full = *c.collision;
    const CollisionModel& model = full.model();
    const double cutoff = full.options().margin + full.options().smoothing + kCollisionLookahead;
    Kinematics kin(sk);
    kin.Update(q);
    std::vector<bool> is_near(full.pairs().size(), false);
    int kept = 0;
    for (size_t i = 0; i < full.pairs().size(); ++i) {
      const CollisionPair& p = full.pairs()[i];
      DistanceResult d;
      is_near[i] = LinkDistanceBelow(model, p.a, p.b, kin, cutoff, &d);
      kept += is_near[i] ? 1 : 0;
    }
    dofs->clear();
    if (kept == 0) return nullptr;  // the common case: nothing to copy or build
    if (kept == full.num_residuals()) {
      *dofs = c.dofs;
      return c.collision;
    }
    std::vector<bool> moves(sk.num_dofs(), false);
    for (size_t i = 0; i < full.pairs().size(); ++i) {
      if (!is_near[i]) continue;
      for (int d : c.link_dofs[full.pairs()[i].a]) moves[d] = true;
      for (int d : c.link_dofs[full.pairs()[i].b]) moves[d] = true;
    }
    for (int d = 0; d < sk.num_dofs(); ++d) {
      if (moves[d]) dofs->push_back(d);
    }
    AllowedCollisionMatrix near = c.collision_allowed;
    for (size_t i = 0; i < full.pairs().size(); ++i) {
      if (!is_near[i]) near.Disable(full.pairs()[i].a, full.pairs()[i].b, DisableReason::kUser);
    }
    std::shared_ptr<const CollisionModel> shared(c.collision, &model);  // aliasing: kept alive
    return std::make_shared<CollisionGoal>(sk, shared, near, full.options());
  }

  void ComputeTrajectories() {
    const Skeleton& sk = *figure_.skeleton;
    Kinematics kin(sk);
    const int n = clip_.num_frames();
    for (Trajectory& tr : trajectories_) tr.p_W.resize(n);
    for (int t = 0; t < n; ++t) {
      kin.Update(qc_[t]);
      for (Trajectory& tr : trajectories_) tr.p_W[t] = kin.PointPosition(tr.frame, tr.p_F);
    }
  }

  // Contacts and per-frame targets of the foot locks; contacts of the balance feet.
  std::string Prepare(int i) {
    Compiled& c = goals_[i];
    const AnimationGoal& g = *c.spec;
    const int n = clip_.num_frames();
    if (g.kind == Kind::kFootLock) {
      ContactDetectionOptions opt = g.contacts.value_or(spec_.contacts);
      const std::vector<Eigen::Vector3d>& p = trajectories_[c.trajectory].p_W;
      c.contacts = DetectContacts(p, clip_.frame_time, opt);
      c.timeline = MakeContactTimeline(c.contacts, n, g.release_frames);
      c.lock.assign(c.contacts.size(), Eigen::Vector3d::Zero());
    } else if (g.kind == Kind::kBalance) {
      for (size_t k = 0; k < c.feet.size(); ++k) {
        Compiled::Foot& foot = c.feet[k];
        const ContactDetectionOptions opt = g.feet[k].contacts.value_or(spec_.contacts);
        foot.down.assign(n, false);
        foot.lock_goal.assign(foot.trajectories.size(), -1);
        for (size_t m = 0; m < foot.trajectories.size(); ++m) {
          const Trajectory& tr = trajectories_[foot.trajectories[m]];
          for (const ContactInterval& ci : DetectContacts(tr.p_W, clip_.frame_time, opt)) {
            for (int t = ci.first; t <= ci.last; ++t) foot.down[t] = true;
          }
          for (size_t j = 0; j < goals_.size(); ++j) {
            if (goals_[j].spec->kind == Kind::kFootLock &&
                goals_[j].trajectory == foot.trajectories[m]) {
              foot.lock_goal[m] = static_cast<int>(j);
            }
          }
        }
      }
    }
    return "";
  }

  // Ramp weight s(t) of a windowed goal; 0 outside its window.
  double Ramp(const AnimationGoal& g, int t) const {
    if (t < g.first_frame || t > g.last_frame) return 0.0;
    if (g.ramp_frames <= 0) return 1.0;
    const double r = g.ramp_frames + 1.0;
    double s = (t - g.first_frame + 1) / r;
    if (g.last_frame != std::numeric_limits<int>::max()) {
      s = std::min(s, (g.last_frame - t + 1) / r);
    }
    return Smoothstep(s);
  }

  // The support polygon of the feet down at frame t (world points), empty if degenerate.
  std::vector<Eigen::Vector3d> SupportPolygon(const Compiled& c, int t) const {
    std::vector<Footprint> feet;
    for (const Compiled::Foot& foot : c.feet) {
      if (!foot.down[t]) continue;
      Footprint f;
      f.half_width = foot.half_width;
      for (size_t m = 0; m < foot.trajectories.size(); ++m) {
        const int lg = foot.lock_goal[m];
        if (lg >= 0 && goals_[lg].target_now) {
          f.p_W.push_back(*goals_[lg].target_now);
        } else {
          f.p_W.push_back(trajectories_[foot.trajectories[m]].p_W[t]);
        }
      }
      feet.push_back(std::move(f));
    }
    return FootprintSupportPolygon(feet, up_);
  }

  // On the first active frame of a windowed point/axis goal: the edit of its frame so far
  // (offset of the point and rotation of the frame, output against clip, on the frame before).
  void OpenWindow(Compiled* c, int t, const Eigen::VectorXd& q_prev,
                  std::optional<Kinematics>* kin_prev) const {
    if (c->window_open) return;
    c->window_open = true;
    c->ramp_offset.setZero();
    c->ramp_rotation.setIdentity();
    if (q_prev.size() != figure_.skeleton->num_dofs() || t == 0) return;
    if (!*kin_prev) {
      kin_prev->emplace(*figure_.skeleton);
      (*kin_prev)->Update(q_prev);
    }
    Kinematics kin_clip_prev(*figure_.skeleton);
    kin_clip_prev.Update(qc_[t - 1]);
    c->ramp_offset = (*kin_prev)->PointPosition(c->frame, c->spec->point) -
                     kin_clip_prev.PointPosition(c->frame, c->spec->point);
    c->ramp_rotation =
        (*kin_prev)->FrameRotation(c->frame) * kin_clip_prev.FrameRotation(c->frame).transpose();
  }

  // Smallest scale λ ≥ 1 about the polygon's centre that puts `p` inside it (projected along up).
  // Solves frame t; with a collision goal first over the pairs near the warm start, and again
  // over every pair if the answer has one inside the margin.
  std::string SolveFrame(int t, const Eigen::VectorXd& q_prev, Eigen::VectorXd* q_out,
                         AnimationFrameStats* st) {
    bool retry = false;
    std::string err = SolveFrameOnce(t, q_prev, q_out, st, /*all_pairs=*/false, &retry);
    if (!err.empty() || !retry) return err;
    AnimationFrameStats again;
    again.frame = t;
    err = SolveFrameOnce(t, q_prev, q_out, &again, /*all_pairs=*/true, &retry);
    again.solve_us += st->solve_us;
    again.solve_cpu_us += st->solve_cpu_us;
    again.iterations += st->iterations;
    *st = std::move(again);
    return err;
  }

  std::string SolveFrameOnce(int t, const Eigen::VectorXd& q_prev, Eigen::VectorXd* q_out,
                             AnimationFrameStats* st, bool all_pairs, bool* retry) {
    *retry = false;
    const Skeleton& sk = *figure_.skeleton;
    const std::shared_ptr<const Skeleton>& skp = figure_.skeleton;
    // Smoothness reference and warm start.
    const bool have_prev = q_prev.size() == sk.num_dofs();
    const Eigen::VectorXd ref_clip =
        have_prev ? Eigen::VectorXd(q_prev + qc_[t] - qc_[t - 1]) : qc_[t];
    Problem problem(skp);
    problem.bounds() = *base_bounds_;
    for (int d = 0; d < sk.num_dofs(); ++d) {
      if (locked_[d]) problem.bounds().Lock(sk, sk.dof_name(d), qc_[t][d]);
    }
    problem.set_seed(ref_clip);

    Kinematics kin_clip(sk);
    kin_clip.Update(qc_[t]);
    // Foot-lock targets of this frame. A contact is locked where the (edited) point was on the
    // frame before it began — consistent with every other lock held then — or, for a contact
    // under way at the first edited frame, where the clip has it there.
    std::optional<Kinematics> kin_prev;
    for (Compiled& c : goals_) {
      if (c.spec->kind != Kind::kFootLock) continue;
      const std::vector<Eigen::Vector3d>& p = trajectories_[c.trajectory].p_W;
      c.target_now.reset();
      c.locked_now = false;
      const int k = c.timeline.contact_at[t];
      if (k >= 0) {
        if (t == first_) {
          c.lock[k] = p[t];
        } else if (t == c.contacts[k].first) {
          if (!kin_prev) {
            kin_prev.emplace(sk);
            kin_prev->Update(q_prev);
          }
          c.lock[k] = kin_prev->PointPosition(c.frame, c.spec->point);
        }
        c.target_now = c.lock[k];
        c.locked_now = true;
      } else if (c.timeline.release_of[t] >= 0 && t > first_) {
        const double s = c.timeline.release_s[t];
        c.target_now = (1.0 - s) * c.lock[c.timeline.release_of[t]] + s * p[t];
      } else if (c.spec->track) {
        c.target_now = p[t];
      }
    }
    bool collision_partial = false;   // a collision goal left pairs out of this problem
    std::vector<int> collision_dofs;  // the DOF this frame's collision term depends on
    std::vector<int> term_goal;       // term index → goal index
    std::vector<bool> judged;         // term index → tested against its tolerance
    std::vector<std::pair<int, Eigen::VectorXd>> pref_refs;  // preference goal, its reference
    std::vector<bool> needed(sk.num_dofs(), false);          // DOF some goal term depends on
    Eigen::VectorXd pref_W = Eigen::VectorXd::Zero(sk.num_dofs());
    Eigen::VectorXd pref_c = Eigen::VectorXd::Zero(sk.num_dofs());
    st->goal_error.assign(goals_.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t i = 0; i < goals_.size(); ++i) {
      Compiled& c = goals_[i];
      const AnimationGoal& g = *c.spec;
      ObjectivePtr obj;
      const bool windowed = g.kind == Kind::kPosition || g.kind == Kind::kAim ||
                            g.kind == Kind::kDirection || g.kind == Kind::kBalance;
      if (windowed && Ramp(g, t) <= 0.0) c.window_open = false;
      try {
        switch (g.kind) {
          case Kind::kFootLock: {
            if (!c.target_now) break;
            obj = std::make_shared<PositionGoal>(sk, c.frame, *c.target_now, g.point);
            if (c.locked_now) st->markers.push_back({static_cast<int>(i), *c.target_now});
            break;
          }
          case Kind::kPosition: {
            const double s = Ramp(g, t);
            if (s <= 0.0) break;
            OpenWindow(&c, t, q_prev, &kin_prev);
            // What the edited figure does with the point by itself: the clip's trajectory
            // plus the offset it had when the window opened.
            const Eigen::Vector3d own = trajectories_[c.trajectory].p_W[t] + c.ramp_offset;
            const Eigen::Vector3d goal =
                g.target ? *g.target
                         : Eigen::Vector3d(trajectories_[c.trajectory].p_W[t] + *g.offset);
            const Eigen::Vector3d target = own + s * (goal - own);
            obj = std::make_shared<PositionGoal>(sk, c.frame, target, g.point);
            st->markers.push_back({static_cast<int>(i), target});
            break;
          }
          case Kind::kAim: {
            const double s = Ramp(g, t);
            if (s <= 0.0) break;
            OpenWindow(&c, t, q_prev, &kin_prev);
            const Eigen::Vector3d p_own = trajectories_[c.trajectory].p_W[t] + c.ramp_offset;
            const Eigen::Vector3d a_own =
                c.ramp_rotation * kin_clip.FrameRotation(c.frame) * g.axis.normalized();
            const Eigen::Vector3d own = p_own + a_own * (*g.target - p_own).norm();
            const Eigen::Vector3d target = own + s * (*g.target - own);
            obj = std::make_shared<AimGoal>(sk, c.frame, g.axis, target, g.point);
            st->markers.push_back({static_cast<int>(i), *g.target});
            break;
          }
          case Kind::kDirection: {
            const double s = Ramp(g, t);
            if (s <= 0.0) break;
            OpenWindow(&c, t, q_prev, &kin_prev);
            const Eigen::Vector3d d_own =
                c.ramp_rotation * kin_clip.FrameRotation(c.frame) * g.axis.normalized();
            Eigen::Vector3d d = (1.0 - s) * d_own + s * g.direction.normalized();
            if (d.norm() < 1e-9) d = g.direction;
            obj = std::make_shared<DirectionGoal>(sk, c.frame, g.axis, d);
            break;
          }
          case Kind::kBalance: {
            const double s = Ramp(g, t);
            if (s <= 0.0) break;
            std::vector<Eigen::Vector3d> poly = SupportPolygon(c, t);
            if (poly.empty()) break;
            if (!c.window_open) {
              // The ramp starts from a polygon scaled about its centre until it contains the
              // edited figure's centre of mass, and shrinks it to the true one.
              c.window_open = true;
              c.ramp_scale = 1.0;
              if (q_prev.size() == sk.num_dofs() && g.ramp_frames > 0) {
                if (!kin_prev) {
                  kin_prev.emplace(sk);
                  kin_prev->Update(q_prev);
                }
                c.ramp_scale = ScaleToContain(poly, kin_prev->CenterOfMass(), up_);
              }
            }
            const double lambda = 1.0 + (1.0 - s) * (c.ramp_scale - 1.0);
            st->support_polygon = poly;  // the feet's polygon (the ramp's scaled one is internal)
            if (lambda != 1.0) poly = ScalePolygon(std::move(poly), lambda);
            obj = std::make_shared<SupportPolygonGoal>(sk, poly, std::nullopt, up_);
            break;
          }
          case Kind::kCollision:
            if (g.weight <= 0.0) break;  // switched off
            obj = all_pairs ? c.collision : NearCollisionGoal(c, ref_clip, &collision_dofs);
            if (all_pairs) collision_dofs = c.dofs;
            collision_partial = collision_partial || obj != c.collision;
            break;
          case Kind::kPosture:
          case Kind::kSmoothness: {
            // Folded into one term below: Σ w_i k_i (θ − ref_i)² = Σ W (θ − c)² + const with
            // W = Σ w_i k_i and c = Σ w_i k_i ref_i / W — the same minimiser and Jacobian sum,
            // with one residual row per DOF instead of one per DOF and term.
            if (!c.any_k || g.weight <= 0.0) break;
            const Eigen::VectorXd& ref = g.kind == Kind::kPosture              ? qc_[t]
                                         : g.smooth_previous_only && have_prev ? q_prev
                                                                               : ref_clip;
            pref_refs.push_back({static_cast<int>(i), ref});
            pref_W += g.weight * c.k;
            pref_c += g.weight * c.k.cwiseProduct(ref);
            break;
          }
        }
      } catch (const std::exception& e) {
        return Where(g, static_cast<int>(i)) + ": frame " + std::to_string(t) + ": " + e.what();
      }
      const bool soft_track = g.kind == Kind::kFootLock && !c.locked_now;
      const double w = soft_track ? g.weight * g.track_weight : g.weight;
      if (!obj || w <= 0.0) continue;
      // Priority levels (lexicographic mode): the judged goals at 0; a foot that is tracked or
      // released rather than locked is not judged and shares level 1 with the preferences, so
      // it never bends a lock or a reach.
      Term& term = problem.AddGoal(obj, w, c.name);
      if (soft_track) term.priority = 1;
      if (has_collision_) {
        // With a collision goal: the locks and the collision goal at level 0, the other judged
        // goals (reaches, aims, balance) at 1 — a reach never pulls a bone into another —,
        // tracking and preferences at 2.
        const bool first_level = g.kind == Kind::kCollision || g.kind == Kind::kFootLock;
        term.priority = soft_track ? 2 : first_level ? 0 : 1;
      }
      term_goal.push_back(static_cast<int>(i));
      judged.push_back(!soft_track);
      for (int d : g.kind == Kind::kCollision ? collision_dofs : c.dofs) needed[d] = true;
    }

    if (!pref_refs.empty() && (pref_W.array() > 0.0).any()) {
      const Eigen::VectorXd rest =
          (pref_W.array() > 0.0).select(pref_c.cwiseQuotient(pref_W.cwiseMax(1e-300)), qc_[t]);
      // A DOF no goal depends on appears only in its own preference row W_i (θ_i − rest_i)²:
      // its minimiser within the bounds is clamp(rest_i, l_i, u_i), exactly, whatever the other
      // DOF do. Holding it there (a locked DOF) gives the same solution with fewer variables.
      Eigen::VectorXd W = pref_W;
      JointBounds& b = problem.bounds();
      for (int d = 0; d < sk.num_dofs(); ++d) {
        if (needed[d] || b.is_locked(d)) continue;
        const double v = pref_W[d] > 0.0
                             ? std::min(b.upper()[d], std::max(b.lower()[d], rest[d]))
                             : std::min(b.upper()[d], std::max(b.lower()[d], ref_clip[d]));
        b.Lock(sk, sk.dof_name(d), v);
        W[d] = 0.0;
      }
      if ((W.array() > 0.0).any()) {
        Term& term =
            problem.AddGoal(std::make_shared<PostureGoal>(sk, rest, W), 1.0, "preferences");
        if (has_collision_) term.priority = 2;
        term_goal.push_back(-1);
        judged.push_back(false);
      }
    }

    // Minimise to a stationary point: the goals are judged below, with their own tolerances.
    SolverOptions opt = spec_.solver_options;
    opt.position_tolerance = 0.0;
    opt.rotation_tolerance = 0.0;
    opt.other_tolerance = 0.0;
    const double cpu0 = ThreadCpuMicroseconds();
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult r = solver_->Solve(problem, opt);
    st->solve_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    st->solve_cpu_us = ThreadCpuMicroseconds() - cpu0;
    st->iterations = r.iterations;
    st->solver_status = SolveStatusName(r.status);
    if (r.status == SolveStatus::kInvalidInput) {
      return (spec_.source.empty() ? std::string("goals") : spec_.source) + ": frame " +
             std::to_string(t) + ": invalid problem: " + r.message;
    }
    if (r.status == SolveStatus::kNumericalFailure || r.q.size() != sk.num_dofs() ||
        !r.q.allFinite()) {
      st->status = "numerical-failure";
      st->reason = r.message;
      *q_out = problem.bounds().Project(ref_clip);
      return "";
    }
    *q_out = r.q;
    // Judge each goal with its tolerance.
    double worst_excess = 0.0;
    std::string worst;
    for (const auto& [i, ref] : pref_refs) {
      st->goal_error[i] = (goals_[i].k.cwiseSqrt().cwiseProduct(r.q - ref)).norm();
    }
    for (size_t k = 0; k < r.terms.size() && k < term_goal.size(); ++k) {
      if (term_goal[k] < 0) continue;
      const Compiled& c = goals_[term_goal[k]];
      const TermReport& tr = r.terms[k];
      const GoalError& e = tr.error;
      double err = e.other;
      double tol = spec_.solver_options.other_tolerance;
      std::string text;
      switch (c.spec->kind) {
        case Kind::kFootLock:
        case Kind::kPosition:
        case Kind::kBalance:
          err = e.position;
          tol = c.pos_tol;
          text = Millimetres(err) + " (tolerance " + Millimetres(tol) + ")";
          break;
        case Kind::kCollision:  // judged below, on every pair
          continue;
        case Kind::kAim:
        case Kind::kDirection:
          err = e.rotation;
          tol = c.rot_tol;
          text = Degrees(err) + " (tolerance " + Degrees(tol) + ")";
          break;
        case Kind::kPosture:
        case Kind::kSmoothness:
          break;
      }
      st->goal_error[term_goal[k]] = err;
      if (tr.preference || !judged[k]) continue;
      const double excess = err / std::max(tol, 1e-300);
      if (err > tol && excess > worst_excess) {
        worst_excess = excess;
        worst = c.name + ": " + text;
      }
    }
    // Collision goals: judged on every pair at the answer, also those left out of this problem
    // (NearCollisionGoal); one inside the margin there means: solve again with all pairs.
    std::optional<Kinematics> kin_answer;
    for (size_t i = 0; i < goals_.size(); ++i) {
      const Compiled& c = goals_[i];
      if (c.spec->kind != Kind::kCollision || c.spec->weight <= 0.0) continue;
      if (!kin_answer) {
        kin_answer.emplace(sk);
        kin_answer->Update(r.q);
      }
      Eigen::VectorXd rc(c.collision->num_residuals());
      c.collision->Evaluate(*kin_answer, rc, nullptr);
      const double err = c.collision->ErrorOf(rc).position;
      st->goal_error[i] = err;
      if (err <= c.pos_tol) continue;
      if (collision_partial && !all_pairs) *retry = true;
      const double excess = err / std::max(c.pos_tol, 1e-300);
      if (excess > worst_excess) {
        const CollisionSummary closest = c.collision->Closest(*kin_answer);
        worst_excess = excess;
        worst = c.name + ": " + Millimetres(err) + " inside the margin (tolerance " +
                Millimetres(c.pos_tol) + "), " + closest.a + " / " + closest.b + " at " +
                Millimetres(closest.distance);
      }
    }
    if (worst.empty()) {
      st->status = "converged";
    } else {
      st->status = "best-effort";
      st->reason = "goal not met: " + worst;
    }
    return "";
  }

  const Motion& clip_;
  const AnimationSpec& spec_;
  const AnimateOptions& options_;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitY();
  int first_ = 0, last_ = 0;
  FigureSkeleton figure_;
  std::unique_ptr<Solver> solver_;
  std::vector<Eigen::VectorXd> qc_;
  std::unique_ptr<JointBounds> base_bounds_;
  std::vector<bool> locked_;
  std::vector<Compiled> goals_;
  std::vector<Trajectory> trajectories_;
  bool has_collision_ = false;  // a collision goal with weight > 0: three priority levels
};

}  // namespace

Expected<AnimationResult> AnimateClip(const Motion& clip, const AnimationSpec& spec,
                                      const AnimateOptions& options) {
  try {
    Animator a(clip, spec, options);
    return a.Run();
  } catch (const std::exception& e) {
    return Expected<AnimationResult>::Error(std::string("animate: internal error: ") + e.what());
  }
}

}  // namespace ikopt
