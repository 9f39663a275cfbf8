// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "character/retarget.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "character/figure.h"
#include "common/thread_cpu_time.h"
#include "objectives/collision_goal.h"
#include "objectives/half_space_goal.h"
#include "objectives/orientation_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"

namespace ikopt {

RetargetMap::RetargetMap() {
  solver_options.max_iterations = 30;
  solver_options.max_restarts = 0;
  solver_options.step_tolerance = 1e-10;
  solver_options.stall_steps = 0;
  solver_options.max_refine_iterations = 10;
}

int RetargetResult::num_converged() const {
  int n = 0;
  for (const RetargetFrameStats& f : frames) n += f.status == "converged" ? 1 : 0;
  return n;
}

double RetargetResult::worst_contact_slide() const {
  double w = 0.0;
  for (const RetargetFrameStats& f : frames) {
    for (double s : f.contact_slide) {
      if (std::isfinite(s)) w = std::max(w, s);
    }
  }
  return w;
}

double RetargetResult::worst_floor_penetration() const {
  double w = 0.0;
  for (const RetargetFrameStats& f : frames) w = std::max(w, -f.lowest_floor_point);
  return w;
}

double RetargetResult::min_self_distance() const {
  double m = std::numeric_limits<double>::quiet_NaN();
  for (const RetargetFrameStats& f : frames) {
    if (std::isfinite(f.min_self_distance) && !(m <= f.min_self_distance)) m = f.min_self_distance;
  }
  return m;
}

double RetargetResult::worst_speed_ratio() const {
  double w = 0.0;
  for (const RetargetFrameStats& f : frames) w = std::max(w, f.max_speed_ratio);
  return w;
}

namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// The prefix of a message about a field: `where` ("map.json:3: robot_root", as the map file
// reader records it), or "<source>: <field>" for a map built in code.
std::string At(const std::string& where, const std::string& source, const std::string& field) {
  if (!where.empty()) return where;
  return (source.empty() ? std::string("map") : source) + ": " + field;
}

class Retargeter {
 public:
  Retargeter(const Motion& clip, std::shared_ptr<const Skeleton> robot, std::string robot_source,
             const RetargetMap& map, const RetargetOptions& options)
      : clip_(clip),
        robot_(std::move(robot)),
        robot_source_(std::move(robot_source)),
        map_(map),
        options_(options) {}

  Expected<RetargetResult> Run() {
    using E = Expected<RetargetResult>;
    if (std::string err = Setup(); !err.empty()) return E::Error(err);
    RetargetResult result;
    result.robot = robot_;
    result.first_frame = first_;
    result.last_frame = last_;
    result.frame_time = clip_.frame_time;
    result.scale = scale_;
    result.ground = ground_;
    result.up_B = up_;
    result.R_WB = R_WB_;
    for (const Link& l : links_) {
      result.link_names.push_back(l.spec->robot + "<-" + l.spec->bvh);
      result.contacts.push_back(l.contacts);
    }
    Eigen::VectorXd q_prev;
    for (int t = first_; t <= last_; ++t) {
      RetargetFrameStats st;
      st.frame = t;
      Eigen::VectorXd q;
      if (std::string err = SolveFrame(t, q_prev, &q, &st); !err.empty()) return E::Error(err);
      result.q.push_back(q);
      result.frames.push_back(std::move(st));
      q_prev = q;
    }
    return result;
  }

 private:
  struct Link {
    const RetargetLink* spec = nullptr;
    FrameId robot_frame, bone_frame;
    Eigen::Matrix3d offset = Eigen::Matrix3d::Identity();  // O_i
    Eigen::Vector3d p_B_rest = Eigen::Vector3d::Zero();    // bone position, clip rest pose
    std::vector<Eigen::Vector3d> p_B;                      // bone position per clip frame
    std::vector<Eigen::Matrix3d> R_B;                      // bone rotation per clip frame
    // contact links
    std::vector<ContactInterval> contacts;
    ContactTimeline timeline;           // per frame: contact, release and its blend
    std::vector<Eigen::Vector3d> lock;  // per contact, set online
  };

  const std::string& Src() const { return map_.source; }

  std::string Setup() {
    const std::string src = Src().empty() ? std::string("map") : Src();
    try {
      ValidateMotion(clip_);
    } catch (const std::exception& e) {
      return "bvh: " + std::string(e.what());
    }
    if (clip_.num_frames() == 0) return "bvh: the clip has no frames (Frames: 0)";
    if (!robot_) return "retarget: no robot model";
    const Skeleton& sk = *robot_;
    if (!(map_.bvh_up.allFinite() && map_.bvh_up.norm() > 1e-12)) {
      return src + ": bvh_up: must be a non-zero vector";
    }
    up_ = map_.bvh_up.normalized();
    Eigen::Vector3d fwd = map_.bvh_forward;
    if (!fwd.allFinite()) return src + ": bvh_forward: not finite";
    fwd -= up_ * up_.dot(fwd);
    if (fwd.norm() < 1e-6) return src + ": bvh_forward: must not be parallel to bvh_up";
    fwd.normalize();
    R_WB_.row(0) = fwd.transpose();
    R_WB_.row(1) = up_.cross(fwd).transpose();
    R_WB_.row(2) = up_.transpose();

    const int n = clip_.num_frames();
    first_ = options_.first_frame.value_or(0);
    last_ = options_.last_frame.value_or(n - 1);
    if (first_ < 0 || last_ >= n || first_ > last_) {
      return "frames: [" + std::to_string(first_) + ", " + std::to_string(last_) +
             "] is not within the clip's frames [0, " + std::to_string(n - 1) + "]";
    }
    const std::string solver_name = options_.solver.empty() ? map_.solver : options_.solver;
    solver_ = MakeSolver(solver_name);
    if (!solver_) return src + ": solver: unknown solver '" + solver_name + "'";

    // Robot root: the link the floating base carries.
    const auto root = sk.FindFrame(map_.robot_root);
    const std::string root_at = At(map_.robot_root_where, Src(), "robot_root");
    if (!root || sk.frame(*root).parent_link.value != root->value) {
      return root_at + ": '" + map_.robot_root + "' is not a link of " + robot_source_;
    }
    base_joint_.reset();
    for (int j = 0; j < sk.num_joints(); ++j) {
      const JointInfo& ji = sk.joint(JointId{j});
      if (ji.child_frame.value == root->value) base_joint_ = j;
    }
    if (!base_joint_ || sk.joint(JointId{*base_joint_}).type != JointType::kFloating ||
        sk.joint(JointId{*base_joint_}).parent_frame.value != sk.root_frame().value) {
      return root_at + ": '" + map_.robot_root + "' is not the root link of " + robot_source_ +
             " (the floating base must carry it)";
    }
    const JointInfo& base = sk.joint(JointId{*base_joint_});
    base_first_ = base.first_dof;
    is_base_.assign(sk.num_dofs(), false);
    for (int k = 0; k < base.num_dofs; ++k) is_base_[base.first_dof + k] = true;
    root_frame_ = *root;

    // Rest pose.
    q_rest_ = Eigen::VectorXd::Zero(sk.num_dofs());
    for (const auto& [name, value] : map_.rest_pose) {
      const auto w = map_.rest_pose_where.find(name);
      const std::string at =
          At(w == map_.rest_pose_where.end() ? "" : w->second, Src(), "rest_pose." + name);
      const auto d = sk.FindDof(name);
      if (!d) return at + ": '" + name + "' is not a joint of " + robot_source_;
      if (is_base_[*d]) return at + ": '" + name + "' is the floating base, not a joint";
      if (!std::isfinite(value) || value < sk.lower_limits()[*d] || value > sk.upper_limits()[*d]) {
        return at + ": " + Num(value) + " is outside the joint's limits [" +
               Num(sk.lower_limits()[*d]) + ", " + Num(sk.upper_limits()[*d]) + "]";
      }
      q_rest_[*d] = value;
    }

    // The clip's figure.
    FigureSkeleton fig;
    try {
      fig = MakeFigureSkeleton(clip_);
    } catch (const std::exception& e) {
      return "bvh: " + std::string(e.what());
    }
    const Skeleton& fs = *fig.skeleton;
    Kinematics fk(fs);
    fk.Update(Eigen::VectorXd::Zero(fs.num_dofs()));
    {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int f = 0; f < fs.num_frames(); ++f) {
        if (f == fs.root_frame().value) continue;
        const double h = up_.dot(fk.FramePosition(FrameId{f}));
        lo = std::min(lo, h);
        hi = std::max(hi, h);
      }
      const double height = hi > lo ? hi - lo : 0.0;
      if (!(height >= 0.2 && height <= 4.0)) {
        return src + ": bvh_scale: at " + Num(map_.bvh_scale) +
               " m per BVH unit the clip's figure is " + Num(height) +
               " m tall in its rest pose (a humanoid is 0.2-4 m): set bvh_scale";
      }
    }

    if (map_.links.empty()) return src + ": links: at least one link is required";
    Kinematics rk(sk);
    rk.Update(q_rest_);
    for (size_t i = 0; i < map_.links.size(); ++i) {
      const RetargetLink& ls = map_.links[i];
      const std::string where =
          ls.where.empty() ? src + ": links[" + std::to_string(i) + "]" : ls.where;
      Link l;
      l.spec = &ls;
      const auto rf = sk.FindFrame(ls.robot);
      if (!rf || rf->value == sk.root_frame().value) {
        return where + ".robot: '" + ls.robot + "' is not a link of " + robot_source_;
      }
      const auto bf = fs.FindFrame(ls.bvh);
      if (!bf || bf->value == fs.root_frame().value) {
        return where + ".bvh: '" + ls.bvh +
               "' is neither a joint nor an End Site of the BVH (End Sites are named <joint>_end)";
      }
      if (!(std::isfinite(ls.position_weight) && ls.position_weight >= 0.0)) {
        return where + ".position_weight: must be finite and >= 0";
      }
      if (!(std::isfinite(ls.orientation_weight) && ls.orientation_weight >= 0.0)) {
        return where + ".orientation_weight: must be finite and >= 0";
      }
      if (!ls.point.allFinite()) return where + ".point: not finite";
      for (const Eigen::Vector3d& p : ls.floor_points) {
        if (!p.allFinite()) return where + ".floor_points: not finite";
      }
      for (const Link& other : links_) {
        if (other.spec->robot == ls.robot && other.spec->point == ls.point) {
          return where + ".robot: '" + ls.robot + "' is mapped twice";
        }
      }
      l.robot_frame = *rf;
      l.bone_frame = *bf;
      l.offset = (R_WB_ * fk.FrameRotation(*bf)).transpose() * rk.FrameRotation(*rf);
      l.p_B_rest = fk.FramePosition(*bf);
      if (*rf == root_frame_ && root_link_ < 0) root_link_ = static_cast<int>(links_.size());
      links_.push_back(std::move(l));
    }

    // Bone trajectories over the whole clip (contacts look at all of it).
    for (Link& l : links_) {
      l.p_B.resize(n);
      l.R_B.resize(n);
    }
    for (int t = 0; t < n; ++t) {
      fk.Update(fig.FrameConfiguration(clip_, t));
      for (Link& l : links_) {
        l.p_B[t] = fk.FramePosition(l.bone_frame);
        l.R_B[t] = fk.FrameRotation(l.bone_frame);
      }
    }

    // Ground, contacts and scale.
    ContactDetectionOptions copt = map_.contacts;
    copt.up = up_;
    try {
      copt.Validate();
    } catch (const std::exception& e) {
      return src + ": " + e.what();
    }
    bool any_contact = false;
    double lowest = std::numeric_limits<double>::infinity();
    for (const Link& l : links_) any_contact = any_contact || l.spec->contact;
    for (const Link& l : links_) {
      if (any_contact && !l.spec->contact) continue;
      for (const Eigen::Vector3d& p : l.p_B) lowest = std::min(lowest, up_.dot(p));
    }
    ground_ = copt.ground.value_or(lowest);
    for (Link& l : links_) {
      if (!l.spec->contact) continue;
      l.contacts = DetectContacts(l.p_B, clip_.frame_time, copt);
      l.timeline = MakeContactTimeline(l.contacts, n, map_.release_frames);
      l.lock.assign(l.contacts.size(), Eigen::Vector3d::Zero());
    }
    if (map_.scale) {
      if (!(std::isfinite(*map_.scale) && *map_.scale > 0.0)) return src + ": scale: must be > 0";
      scale_ = *map_.scale;
    } else {
      if (!any_contact) {
        return src + ": scale: \"auto\" needs at least one contact link (or give a number)";
      }
      if (root_link_ < 0) {
        return src + ": scale: \"auto\" needs the robot_root '" + map_.robot_root +
               "' among the links (or give a number)";
      }
      double robot_feet = 0.0, clip_feet = 0.0;
      int m = 0;
      for (const Link& l : links_) {
        if (!l.spec->contact) continue;
        robot_feet += rk.PointPosition(l.robot_frame, l.spec->point).z();
        clip_feet += up_.dot(l.p_B_rest);
        ++m;
      }
      const double robot_leg = rk.FramePosition(root_frame_).z() - robot_feet / m;
      const double clip_leg = up_.dot(links_[root_link_].p_B_rest) - clip_feet / m;
      if (!(robot_leg > 1e-3 && clip_leg > 1e-3)) {
        return src +
               ": scale: \"auto\" found no leg (the root is not above the contact links "
               "in the rest poses): give a number";
      }
      scale_ = robot_leg / clip_leg;
    }

    // Bounds and speed limits.
    speed_ = sk.speed_limits();
    if (map_.max_joint_speed) {
      if (!(std::isfinite(*map_.max_joint_speed) && *map_.max_joint_speed > 0.0)) {
        return src + ": max_joint_speed: must be > 0";
      }
      for (int d = 0; d < sk.num_dofs(); ++d) {
        if (!is_base_[d]) speed_[d] = std::min(speed_[d], *map_.max_joint_speed);
      }
    }
    for (int d = 0; d < sk.num_dofs(); ++d) {
      if (is_base_[d]) speed_[d] = std::numeric_limits<double>::infinity();
    }
    if (!(std::isfinite(map_.smoothness_weight) && map_.smoothness_weight >= 0.0)) {
      return src + ": smoothness_weight: must be finite and >= 0";
    }
    if (!(std::isfinite(map_.posture_weight) && map_.posture_weight >= 0.0)) {
      return src + ": posture_weight: must be finite and >= 0";
    }
    if (map_.release_frames < 0) return src + ": release_frames: must be >= 0";
    if (map_.touchdown_frames < 0) return src + ": touchdown_frames: must be >= 0";
    if (map_.self_collision_margin) {
      const std::string at = At(map_.self_collision_where, Src(), "self_collision");
      if (!options_.collision) return at + ": the robot's collision geometry was not loaded";
      CollisionGoalOptions co;
      co.self = true;
      co.margin = *map_.self_collision_margin;
      co.ignore_pairs = map_.self_collision_ignore;
      try {
        collision_ = std::make_shared<CollisionGoal>(sk, options_.collision, options_.allowed, co);
      } catch (const std::exception& e) {
        return at + ": " + e.what();
      }
    }
    return "";
  }

  Eigen::Vector3d TargetPosition(const Link& l, int t) const {
    Eigen::Vector3d p = scale_ * (R_WB_ * (l.p_B[t] - ground_ * up_));
    if (l.spec->contact) p.z() = std::max(0.0, p.z());
    return p;
  }
  Eigen::Matrix3d TargetRotation(const Link& l, int t) const { return R_WB_ * l.R_B[t] * l.offset; }

  // The floating-base values putting the root link at (p, R): x, y, z, then rz, ry, rx with
  // R = Rz Ry Rx (skeleton/skeleton.h FloatingJointChannels).
  void SetBase(const Eigen::Vector3d& p, const Eigen::Matrix3d& R, Eigen::VectorXd* q) const {
    const Eigen::Vector3d zyx = R.eulerAngles(2, 1, 0);
    (*q)[base_first_ + 0] = p.x();
    (*q)[base_first_ + 1] = p.y();
    (*q)[base_first_ + 2] = p.z();
    (*q)[base_first_ + 3] = zyx[0];
    (*q)[base_first_ + 4] = zyx[1];
    (*q)[base_first_ + 5] = zyx[2];
  }

  std::string SolveFrame(int t, const Eigen::VectorXd& q_prev, Eigen::VectorXd* q_out,
                         RetargetFrameStats* st) {
    const Skeleton& sk = *robot_;
    const bool have_prev = q_prev.size() == sk.num_dofs();
    const double dt = clip_.frame_time;
    Problem problem(robot_);
    JointBounds& b = problem.bounds();
    for (int d = 0; d < sk.num_dofs(); ++d) {
      const double lo0 = sk.lower_limits()[d], hi0 = sk.upper_limits()[d];
      double lo = lo0, hi = hi0;
      if (have_prev && std::isfinite(speed_[d])) {
        lo = std::max(lo, q_prev[d] - speed_[d] * dt);
        hi = std::min(hi, q_prev[d] + speed_[d] * dt);
      }
      if (lo != lo0 || hi != hi0) b.Set(sk, sk.dof_name(d), lo, hi);
    }
    Eigen::VectorXd seed;
    if (have_prev) {
      seed = q_prev;
    } else {
      seed = q_rest_;
      if (root_link_ >= 0) {
        // Root link on its target: position of the link origin from the bone's, turned by O.
        const Link& root = links_[root_link_];
        SetBase(TargetPosition(root, t), TargetRotation(root, t), &seed);
      } else {
        SetBase(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), &seed);
      }
    }
    problem.set_seed(seed);

    std::optional<Kinematics> kin_prev;
    if (have_prev) {
      kin_prev.emplace(sk);
      kin_prev->Update(q_prev);
    }
    std::vector<int> lock_link;  // the links locked this frame (judged below)
    st->position_error.assign(links_.size(), std::numeric_limits<double>::quiet_NaN());
    st->rotation_error.assign(links_.size(), std::numeric_limits<double>::quiet_NaN());
    st->contact_slide.assign(links_.size(), std::numeric_limits<double>::quiet_NaN());
    st->lock_error.assign(links_.size(), std::numeric_limits<double>::quiet_NaN());
    std::vector<Eigen::Vector3d> target_now(links_.size());
    std::vector<Eigen::Matrix3d> rotation_now(links_.size());
    try {
      for (size_t i = 0; i < links_.size(); ++i) {
        Link& l = links_[i];
        const RetargetLink& ls = *l.spec;
        Eigen::Vector3d target = TargetPosition(l, t);
        bool locked = false;
        if (ls.contact) {
          const int k = l.timeline.contact_at[t];
          if (k >= 0) {
            const ContactInterval& ci = l.contacts[k];
            if (t == first_ || !have_prev) {
              l.lock[k] = target;  // a contact under way at the first frame: on the floor
              l.lock[k].z() = 0.0;
            } else if (t == ci.first) {
              // Touchdown: held where the point is, at most at its height (≥ 0).
              l.lock[k] = kin_prev->PointPosition(l.robot_frame, ls.point);
              l.lock[k].z() = std::max(0.0, l.lock[k].z());
            }
            // Horizontally fixed; the height settles onto the floor over touchdown_frames.
            target = l.lock[k];
            const int since = t - std::max(ci.first, first_);
            target.z() *=
                1.0 - Smoothstep(static_cast<double>(since + 1) / (map_.touchdown_frames + 1));
            locked = true;
          } else if (l.timeline.release_of[t] >= 0 && t > first_) {
            const double s = l.timeline.release_s[t];
            target = (1.0 - s) * l.lock[l.timeline.release_of[t]] + s * target;
          }
          // The floor, for the contact point and the floor points: z ≥ 0.
          for (int p = -1; p < static_cast<int>(ls.floor_points.size()); ++p) {
            const Eigen::Vector3d& p_L = p < 0 ? ls.point : ls.floor_points[p];
            Term& term =
                problem.AddGoal(std::make_shared<HalfSpaceGoal>(
                                    sk, l.robot_frame, -Eigen::Vector3d::UnitZ(), 0.0, p_L),
                                1.0, "floor");
            term.priority = 0;
          }
        }
        target_now[i] = target;
        rotation_now[i] = TargetRotation(l, t);
        if (locked) {
          Term& term = problem.AddGoal(
              std::make_shared<PositionGoal>(sk, l.robot_frame, target, ls.point), 1.0, "lock");
          term.priority = 0;
          lock_link.push_back(static_cast<int>(i));
          st->locks.push_back(target);
        } else if (ls.position_weight > 0.0) {
          Term& term =
              problem.AddGoal(std::make_shared<PositionGoal>(sk, l.robot_frame, target, ls.point),
                              ls.position_weight, "track");
          term.priority = 1;
        }
        if (ls.orientation_weight > 0.0) {
          Term& term =
              problem.AddGoal(std::make_shared<OrientationGoal>(sk, l.robot_frame, rotation_now[i]),
                              ls.orientation_weight, "track");
          term.priority = 1;
        }
      }
      if (collision_) {
        Term& term = problem.AddGoal(collision_, 1.0, "self_collision");
        term.priority = 0;
      }
      // Smoothness toward the previous frame and posture toward the rest pose, folded into one
      // term: Σ ws (θ − θprev)² + wp (θ − θrest)² = Σ W (θ − c)² + const.
      Eigen::VectorXd W = Eigen::VectorXd::Zero(sk.num_dofs());
      Eigen::VectorXd c = q_rest_;
      for (int d = 0; d < sk.num_dofs(); ++d) {
        const double ws = have_prev ? map_.smoothness_weight : 0.0;
        const double wp = is_base_[d] ? 0.0 : map_.posture_weight;
        W[d] = ws + wp;
        if (W[d] > 0.0) c[d] = ((have_prev ? ws * q_prev[d] : 0.0) + wp * q_rest_[d]) / W[d];
      }
      if ((W.array() > 0.0).any()) {
        Term& term = problem.AddGoal(std::make_shared<PostureGoal>(sk, c, W), 1.0, "preferences");
        term.priority = 1;
      }
    } catch (const std::exception& e) {
      return (Src().empty() ? std::string("map") : Src()) + ": frame " + std::to_string(t) + ": " +
             e.what();
    }

    SolverOptions opt = map_.solver_options;
    opt.position_tolerance = 1e-6;
    opt.rotation_tolerance = 1e-6;
    if (!have_prev) {
      opt.max_iterations = std::max(opt.max_iterations, 200);
      opt.max_refine_iterations = std::max(opt.max_refine_iterations, 200);
    }
    const double cpu0 = ThreadCpuMicroseconds();
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult r = solver_->Solve(problem, opt);
    st->solve_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    st->solve_cpu_us = ThreadCpuMicroseconds() - cpu0;
    st->iterations = r.iterations;
    if (r.status == SolveStatus::kInvalidInput) {
      return (Src().empty() ? std::string("map") : Src()) + ": frame " + std::to_string(t) +
             ": invalid problem: " + r.message;
    }
    if (r.status == SolveStatus::kNumericalFailure || r.q.size() != sk.num_dofs() ||
        !r.q.allFinite()) {
      st->status = "numerical-failure";
      st->reason = r.message;
      *q_out = problem.bounds().Project(seed);
    } else {
      *q_out = r.q;
    }
    const Eigen::VectorXd& q = *q_out;

    // Report and judge.
    Kinematics kin(sk);
    kin.Update(q);
    st->lowest_floor_point = std::numeric_limits<double>::infinity();
    bool any_floor = false;
    for (size_t i = 0; i < links_.size(); ++i) {
      const Link& l = links_[i];
      const RetargetLink& ls = *l.spec;
      const Eigen::Vector3d p = kin.PointPosition(l.robot_frame, ls.point);
      if (ls.position_weight > 0.0 || ls.contact)
        st->position_error[i] = (p - target_now[i]).norm();
      if (ls.orientation_weight > 0.0) {
        const Eigen::Matrix3d E = rotation_now[i].transpose() * kin.FrameRotation(l.robot_frame);
        st->rotation_error[i] = Eigen::AngleAxisd(E).angle();
      }
      if (ls.contact) {
        if (l.timeline.contact_at[t] >= 0) {
          const Eigen::Vector3d d = p - l.lock[l.timeline.contact_at[t]];
          st->contact_slide[i] = std::hypot(d.x(), d.y());
          st->lock_error[i] = (p - target_now[i]).norm();
        }
        any_floor = true;
        st->lowest_floor_point = std::min(st->lowest_floor_point, p.z());
        for (const Eigen::Vector3d& f : ls.floor_points) {
          st->lowest_floor_point =
              std::min(st->lowest_floor_point, kin.PointPosition(l.robot_frame, f).z());
        }
      }
    }
    if (!any_floor) st->lowest_floor_point = 0.0;
    if (collision_) {
      const CollisionSummary c = collision_->Closest(kin);
      st->min_self_distance = c.distance;
      st->closest_pair = c.a + " / " + c.b;
    }
    st->max_speed_ratio = 0.0;
    if (have_prev) {
      for (int d = 0; d < sk.num_dofs(); ++d) {
        if (!std::isfinite(speed_[d])) continue;
        const double ratio = std::abs(q[d] - q_prev[d]) / (speed_[d] * dt);
        if (ratio > st->max_speed_ratio) {
          st->max_speed_ratio = ratio;
          st->max_speed_dof = sk.dof_name(d);
        }
      }
    }
    if (st->status == "numerical-failure") return "";
    double worst = 0.0;
    std::string reason;
    for (const int i : lock_link) {
      const double off = st->lock_error[i];
      if (off > map_.position_tolerance && off > worst) {
        worst = off;
        reason = "contact lock of " + links_[i].spec->robot + " off by " + Num(off * 1000.0) +
                 " mm (tolerance " + Num(map_.position_tolerance * 1000.0) + " mm)";
      }
    }
    if (any_floor && -st->lowest_floor_point > map_.position_tolerance &&
        -st->lowest_floor_point > worst) {
      worst = -st->lowest_floor_point;
      reason = "a floor point is " + Num(worst * 1000.0) + " mm below the floor (tolerance " +
               Num(map_.position_tolerance * 1000.0) + " mm)";
    }
    if (collision_ &&
        st->min_self_distance < *map_.self_collision_margin - map_.position_tolerance) {
      const double depth = *map_.self_collision_margin - st->min_self_distance;
      if (depth > worst) {
        worst = depth;
        reason = "self-collision: " + st->closest_pair + " at " +
                 Num(st->min_self_distance * 1000.0) + " mm (margin " +
                 Num(*map_.self_collision_margin * 1000.0) + " mm)";
      }
    }
    if (reason.empty()) {
      st->status = "converged";
    } else {
      st->status = "best-effort";
      st->reason = reason + (r.status == SolveStatus::kIterationLimit ? " [iteration budget]" : "");
    }
    return "";
  }

  const Motion& clip_;
  std::shared_ptr<const Skeleton> robot_;
  std::string robot_source_;
  const RetargetMap& map_;
  const RetargetOptions& options_;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitY();
  Eigen::Matrix3d R_WB_ = Eigen::Matrix3d::Identity();
  int first_ = 0, last_ = 0;
  std::unique_ptr<Solver> solver_;
  std::optional<int> base_joint_;
  int base_first_ = 0;
  std::vector<bool> is_base_;
  FrameId root_frame_;
  Eigen::VectorXd q_rest_, speed_;
  double scale_ = 1.0, ground_ = 0.0;
  std::vector<Link> links_;
  int root_link_ = -1;  // the map link on the robot_root, or -1
  std::shared_ptr<const CollisionGoal> collision_;
};

}  // namespace

Expected<RetargetResult> RetargetClip(const Motion& clip, std::shared_ptr<const Skeleton> robot,
                                      const std::string& robot_source, const RetargetMap& map,
                                      const RetargetOptions& options) {
  try {
    Retargeter r(clip, std::move(robot), robot_source, map, options);
    return r.Run();
  } catch (const std::exception& e) {
    return Expected<RetargetResult>::Error(std::string("retarget: internal error: ") + e.what());
  }
}

}  // namespace ikopt
