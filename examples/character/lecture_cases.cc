// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "examples/character/lecture_cases.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "character/figure_masses.h"
#include "io/mass_table_file.h"
#include "render/stick_figure.h"
#include "objectives/convex_hull.h"
#include "objectives/direction_goal.h"
#include "objectives/distance_goal.h"
#include "objectives/line_goal.h"
#include "objectives/plane_goal.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/smoothness_goal.h"
#include "objectives/support_polygon_goal.h"
#include "skeleton/kinematics.h"
#include "solver/solver.h"

namespace ikopt::character {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitY();

bool AllOk(const std::vector<CaseCheck>& checks) {
  for (const CaseCheck& c : checks) {
    if (!c.ok()) return false;
  }
  return true;
}

// The solver settings of every case: one attempt from the standing pose (random restarts of a
// 96-DOF figure would find strange poses), let it run until the goals are met.
SolverOptions CaseOptions() {
  SolverOptions o;
  o.max_restarts = 0;
  o.stall_steps = 0;
  o.max_iterations = 300;
  return o;
}

// A problem on the figure: limits as bounds, the hands, fingers, thumbs and toes held as they
// stand (none of the cases moves them), seeded with the standing pose.
Problem MakeProblem(const Figure& f) {
  Problem p(f.bvh.skeleton);
  ApplyFigureLimits(f.limits, f.bvh, &p.bounds());
  const Skeleton& sk = *f.bvh.skeleton;
  for (const char* j : {"lhand", "rhand", "LFingers", "RFingers", "LThumb", "RThumb", "LeftToe",
                        "RightToe", "LHipJoint", "RHipJoint"}) {
    const JointInfo& ji = sk.joint(sk.GetJoint(j));
    for (int k = 0; k < ji.num_dofs; ++k) {
      p.bounds().Lock(sk, sk.dof_name(ji.first_dof + k), f.q_stand[ji.first_dof + k]);
    }
  }
  p.set_seed(f.q_stand);
  return p;
}

// Both feet held where they stand (position and orientation of the foot bones).
void AddFeet(const Figure& f, Problem* p) {
  const Skeleton& sk = *f.bvh.skeleton;
  Kinematics kin(sk);
  kin.Update(f.q_stand);
  for (const char* foot : {"LeftAnkle", "RightAnkle"}) {
    const FrameId id = sk.GetFrame(foot);
    p->AddGoal(std::make_shared<PoseGoal>(sk, id, kin.FramePose(id), 0.2), 1.0,
               std::string(foot) + "_fixed");
  }
}

// Convex hull (counter-clockwise about +y) of points projected on the ground (x, z): in
// (u, v) = (z, x) the orientation z × x = +y is counter-clockwise.
std::vector<Eigen::Vector3d> GroundHull(const std::vector<Eigen::Vector3d>& pts) {
  std::vector<Eigen::Vector2d> uv;
  for (const Eigen::Vector3d& p : pts) uv.emplace_back(p.z(), p.x());
  std::vector<Eigen::Vector3d> hull;
  for (const Eigen::Vector2d& h : ConvexHull(uv)) hull.emplace_back(h.y(), 0.0, h.x());
  return hull;
}

// The support polygon of both standing feet: each foot a strip ±5 cm around ankle → toe tip.
std::vector<Eigen::Vector3d> FeetPolygon(const Figure& f) {
  const Skeleton& sk = *f.bvh.skeleton;
  Kinematics kin(sk);
  kin.Update(f.q_stand);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& [heel, toe] : {std::pair<const char*, const char*>{"LeftAnkle", "LeftToe_end"},
                                  {"RightAnkle", "RightToe_end"}}) {
    const Eigen::Vector3d a = kin.FramePosition(sk.GetFrame(heel));
    const Eigen::Vector3d b = kin.FramePosition(sk.GetFrame(toe));
    Eigen::Vector3d u = b - a;
    u.y() = 0.0;
    const Eigen::Vector3d side = kUp.cross(u.normalized()) * 0.05;
    for (const Eigen::Vector3d& p : {a, b}) {
      pts.push_back(p + side);
      pts.push_back(p - side);
    }
  }
  return GroundHull(pts);
}

// Signed distance of the centre of mass outside the polygon (m, ≤ 0 inside).
double ComOutside(const Figure& f, const Eigen::VectorXd& q,
                  const std::vector<Eigen::Vector3d>& poly) {
  Kinematics kin(*f.bvh.skeleton);
  kin.Update(q);
  const Eigen::Vector3d c = kin.CenterOfMass();
  double worst = -1e9;
  for (size_t k = 0; k < poly.size(); ++k) {
    const Eigen::Vector3d e = poly[(k + 1) % poly.size()] - poly[k];
    const Eigen::Vector3d n = e.cross(kUp).normalized();  // outward (counter-clockwise)
    Eigen::Vector3d d = c - poly[k];
    d.y() = 0.0;
    worst = std::max(worst, n.dot(d));
  }
  return worst;
}

// Largest position / rotation / other error of the goal terms of a result.
void AddGoalChecks(const SolveResult& r, const std::string& prefix, std::vector<CaseCheck>* out) {
  for (const TermReport& t : r.terms) {
    if (t.preference) continue;
    out->push_back({prefix + t.name + " position error (m)", t.error.position, 1e-5});
    out->push_back({prefix + t.name + " rotation error (rad)", t.error.rotation, 1e-5});
  }
}

StickFigurePose Before(const Eigen::VectorXd& q) {
  StickFigurePose p;
  p.q = q;
  p.css_class = "before";
  p.color = "#999999";
  p.dash = "3 2";
  p.stroke_width = 1.5;
  return p;
}

StickFigurePose After(const Eigen::VectorXd& q) {
  StickFigurePose p;
  p.q = q;
  return p;
}

std::string Render(const Figure& f, const std::vector<StickFigureColumn>& columns,
                   const std::string& title) {
  StickFigureOptions o;
  o.title = title;
  if (columns.size() <= 2) o.panel_width = 260.0;
  o.legend = {{"#999999", "standing (before)"},
              {"#1f77b4", "solved (after)"},
              {"#d62728", "targets and guides"},
              {"#2ca02c", "support polygon"}};
  return RenderStickFigures(*f.bvh.skeleton, columns, o);
}

}  // namespace

bool CaseResult::ok() const {
  if (!AllOk(checks)) return false;
  for (const SolveResult& r : results) {
    if (!r.converged()) return false;
  }
  return !results.empty();
}

Figure LoadFigure(const std::string& bvh_path, const std::string& limits_path) {
  Figure f;
  auto clip = ReadBvhFile(bvh_path, BvhReadOptions::Cmu());
  if (!clip.ok()) throw std::runtime_error(clip.error());
  f.clip = clip.value();
  auto lim = ReadBvhLimitsFile(limits_path, f.clip);
  if (!lim.ok()) throw std::runtime_error(lim.error());
  f.limits = lim.value();
  FigureMassOptions masses;
  masses.table = DefaultSegmentMassTable();  // de Leva on CMU bone names (data/masses/)
  f.bvh = MakeFigureSkeletonWithMasses(f.clip, masses);
  f.q_stand = f.bvh.FrameConfiguration(f.clip, 0);
  const Skeleton& sk = *f.bvh.skeleton;
  f.q_stand[sk.GetDof("Hips_Xposition")] = 0.0;
  f.q_stand[sk.GetDof("Hips_Zposition")] = 0.0;
  return f;
}

CaseResult Reach(const Figure& f) {
  CaseResult out;
  out.name = "reach";
  out.description =
      "Right hand to a point 0.5 m in front at knee height; feet fixed; the centre of mass "
      "stays over the feet";
  const Skeleton& sk = *f.bvh.skeleton;
  const Eigen::Vector3d target(-0.15, 0.45, 0.5);
  const FrameId hand = sk.GetFrame("RFingers_end");
  const std::vector<Eigen::Vector3d> poly = FeetPolygon(f);

  // Without balance: the same reach.
  Problem free = MakeProblem(f);
  AddFeet(f, &free);
  free.AddGoal(std::make_shared<PositionGoal>(sk, hand, target), 1.0, "hand");
  free.AddGoal(std::make_shared<PostureGoal>(sk, f.q_stand, Eigen::VectorXd::Ones(sk.num_dofs())),
               1e-6, "posture");
  std::unique_ptr<Solver> solver = MakeSolver("default");
  const SolveResult unbalanced = solver->Solve(free, CaseOptions());

  // With balance.
  Problem p = MakeProblem(f);
  AddFeet(f, &p);
  p.AddGoal(std::make_shared<PositionGoal>(sk, hand, target), 1.0, "hand");
  p.AddGoal(std::make_shared<SupportPolygonGoal>(sk, poly, std::nullopt, kUp), 1.0, "balance");
  p.AddGoal(std::make_shared<PostureGoal>(sk, f.q_stand, Eigen::VectorXd::Ones(sk.num_dofs())),
            1e-6, "posture");
  const SolveResult r = solver->Solve(p, CaseOptions());
  out.results = {r};
  AddGoalChecks(r, "", &out.checks);
  out.checks.push_back(
      {"centre of mass outside the feet polygon (m)", ComOutside(f, r.q, poly), 1e-5});
  // The balance goal does something: without it the centre of mass leaves the polygon.
  out.checks.push_back({"without balance: centre of mass 1 cm or more outside (negated, m)",
                        -ComOutside(f, unbalanced.q, poly), -0.01});

  StickFigureColumn without;
  without.title = "reach without balance";
  without.poses = {Before(f.q_stand), After(unbalanced.q)};
  without.markers = {{target, "target"}};
  without.polygons = {poly};
  StickFigureColumn with;
  with.title = "reach with balance";
  with.poses = {Before(f.q_stand), After(r.q)};
  with.markers = {{target, "target"}};
  with.polygons = {poly};
  out.svg = Render(f, {without, with}, "Reach: hand to a point, centre of mass over the feet");
  return out;
}

CaseResult Vaulter(const Figure& f) {
  CaseResult out;
  out.name = "vaulter";
  out.description =
      "Both hands on the line from the right shoulder to the vault box 1.4 m ahead on the "
      "ground, at least 0.25 m apart; feet fixed";
  const Skeleton& sk = *f.bvh.skeleton;
  Kinematics kin(sk);
  kin.Update(f.q_stand);
  const Eigen::Vector3d shoulder = kin.FramePosition(sk.GetFrame("RightShoulder"));
  const Eigen::Vector3d box(-0.1, 0.0, 1.4);
  const Eigen::Vector3d dir = (box - shoulder).normalized();
  const FrameId rh = sk.GetFrame("rhand"), lh = sk.GetFrame("lhand");

  Problem p = MakeProblem(f);
  AddFeet(f, &p);
  p.AddGoal(std::make_shared<LineGoal>(sk, rh, shoulder, dir), 1.0, "right_hand_on_line");
  p.AddGoal(std::make_shared<LineGoal>(sk, lh, shoulder, dir), 1.0, "left_hand_on_line");
  p.AddGoal(std::make_shared<DistanceGoal>(sk, rh, Eigen::Vector3d::Zero(), lh,
                                           Eigen::Vector3d::Zero(), 0.25),
            1.0, "hands_apart");
  p.AddGoal(std::make_shared<PostureGoal>(sk, f.q_stand, Eigen::VectorXd::Ones(sk.num_dofs())),
            1e-6, "posture");
  const SolveResult r = MakeSolver("default")->Solve(p, CaseOptions());
  out.results = {r};
  AddGoalChecks(r, "", &out.checks);
  // Independent check of the geometry: distances of both hands from the line, and apart.
  kin.Update(r.q);
  for (const auto& [name, id] :
       {std::pair<const char*, FrameId>{"right hand", rh}, {"left hand", lh}}) {
    const Eigen::Vector3d d = kin.FramePosition(id) - shoulder;
    out.checks.push_back(
        {std::string(name) + " distance from the line (m)", (d - d.dot(dir) * dir).norm(), 1e-5});
  }
  out.checks.push_back({"hands closer than 0.25 m (0.25 − distance, m)",
                        0.25 - (kin.FramePosition(rh) - kin.FramePosition(lh)).norm(), 1e-5});

  StickFigureColumn col;
  col.title = "hands on the pole line";
  col.poses = {Before(f.q_stand), After(r.q)};
  col.markers = {{shoulder, "shoulder (start)"}, {box, "vault box"}};
  col.guides = {{shoulder - 0.3 * dir, box}};
  out.svg = Render(f, {col}, "Vaulter: both hands on the line from the shoulder to the vault");
  return out;
}

CaseResult Glass(const Figure& f) {
  CaseResult out;
  out.name = "glass";
  out.description =
      "The right hand slides across a table top (plane goal: height; vertical line goal: the "
      "point on the path) in five steps, the glass kept upright (direction goal)";
  const Skeleton& sk = *f.bvh.skeleton;
  const double height = 0.8;
  const Eigen::Vector3d from(-0.3, height, 0.3), to(0.05, height, 0.38);
  const FrameId hand = sk.GetFrame("rhand");
  std::unique_ptr<Solver> solver = MakeSolver("default");
  auto problem = [&](const Eigen::Vector3d& at, const Eigen::VectorXd& previous,
                     const Eigen::Vector3d* glass_axis) {
    Problem p = MakeProblem(f);
    AddFeet(f, &p);
    p.AddGoal(std::make_shared<PlaneGoal>(sk, hand, kUp, height), 1.0, "on_table");
    p.AddGoal(std::make_shared<LineGoal>(sk, hand, at, kUp), 1.0, "on_path");
    if (glass_axis) {
      p.AddGoal(std::make_shared<DirectionGoal>(sk, hand, *glass_axis, kUp), 1.0, "upright");
    }
    p.AddGoal(std::make_shared<PostureGoal>(sk, f.q_stand, Eigen::VectorXd::Ones(sk.num_dofs())),
              1e-6, "posture");
    p.AddGoal(std::make_shared<SmoothnessGoal>(sk, previous, 1.0), 1e-6, "smoothness");
    p.set_seed(previous);
    return p;
  };
  // The glass axis: the hand axis that is vertical when the hand first touches the table.
  const SolveResult touch = solver->Solve(problem(from, f.q_stand, nullptr), CaseOptions());
  Kinematics kin(sk);
  kin.Update(touch.q);
  const Eigen::Vector3d axis = kin.FrameRotation(hand).transpose() * kUp;

  std::vector<StickFigureColumn> columns;
  Eigen::VectorXd previous = touch.q;
  const int steps = 5;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector3d at = from + (to - from) * (static_cast<double>(i) / (steps - 1));
    const SolveResult r = solver->Solve(problem(at, previous, &axis), CaseOptions());
    out.results.push_back(r);
    AddGoalChecks(r, "step " + std::to_string(i) + ": ", &out.checks);
    kin.Update(r.q);
    const Eigen::Vector3d up_now = kin.FrameRotation(hand) * axis;
    out.checks.push_back({"step " + std::to_string(i) + ": glass tilt (rad)",
                          std::acos(std::min(1.0, up_now.dot(kUp))), 1e-5});
    out.checks.push_back({"step " + std::to_string(i) + ": hand from its path point (m)",
                          (kin.FramePosition(hand) - at).norm(), 1e-5});
    StickFigureColumn col;
    col.title = "step " + std::to_string(i + 1) + " of " + std::to_string(steps);
    col.poses = {Before(previous), After(r.q)};
    col.markers = {{at, ""}};
    col.guides = {{from + Eigen::Vector3d(0, 0, -0.05), to + Eigen::Vector3d(0, 0, -0.05)},
                  {kin.FramePosition(hand), kin.FramePosition(hand) + 0.15 * kUp}};
    columns.push_back(col);
    previous = r.q;
  }
  out.svg = Render(
      f, columns, "Glass: the hand slides along the table top, the glass (vertical guide) upright");
  return out;
}

CaseResult LegLength(const Figure& f) {
  CaseResult out;
  out.name = "leg_length";
  out.description =
      "The left knee's flexion channel that makes the hip-to-ankle distance 0.62 m; every other "
      "channel locked";
  const Skeleton& sk = *f.bvh.skeleton;
  const double wanted = 0.62;
  const int knee = sk.GetDof("LeftKnee_Xrotation");
  Problem p(f.bvh.skeleton);
  ApplyFigureLimits(f.limits, f.bvh, &p.bounds());
  for (int d = 0; d < sk.num_dofs(); ++d) {
    if (d != knee) p.bounds().Lock(sk, sk.dof_name(d), f.q_stand[d]);
  }
  p.set_seed(f.q_stand);
  const FrameId hip = sk.GetFrame("LeftHip"), ankle = sk.GetFrame("LeftAnkle");
  p.AddGoal(std::make_shared<DistanceGoal>(sk, hip, Eigen::Vector3d::Zero(), ankle,
                                           Eigen::Vector3d::Zero(), wanted, wanted),
            1.0, "hip_to_ankle");
  const SolveResult r = MakeSolver("default")->Solve(p, CaseOptions());
  out.results = {r};
  AddGoalChecks(r, "", &out.checks);

  // Independent answer: the leg's own geometry from the BVH offsets. In the knee's frame the
  // ankle sits at R_z(z) R_y(y) R_x(θ) b (channels Z Y X, b the ankle OFFSET); the hip → knee
  // vector a (the knee OFFSET) is fixed in the hip frame, which the knee frame shares up to the
  // knee rotation, so d(θ) = |a + R_z R_y R_x(θ) b|. Bisection on θ over the knee's limits.
  const MotionJoint& kj = f.clip.joints[*f.clip.FindJoint("LeftKnee")];
  const MotionJoint& aj = f.clip.joints[*f.clip.FindJoint("LeftAnkle")];
  const Eigen::Vector3d a = kj.offset_m, b = aj.offset_m;
  const double qz = f.q_stand[sk.GetDof("LeftKnee_Zrotation")];
  const double qy = f.q_stand[sk.GetDof("LeftKnee_Yrotation")];
  auto d = [&](double th) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(qz, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(qy, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(th, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    return (a + R * b).norm();
  };
  double lo = std::max(0.0, p.bounds().lower()[knee]), hi = p.bounds().upper()[knee];
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (d(mid) > wanted ? lo : hi) = mid;  // d decreases as the knee bends
  }
  const double expected = 0.5 * (lo + hi);
  out.checks.push_back({"knee angle vs. bisection (rad)", std::abs(r.q[knee] - expected), 1e-4});
  Kinematics kin(sk);
  kin.Update(r.q);
  const double got = (kin.FramePosition(hip) - kin.FramePosition(ankle)).norm();
  out.checks.push_back({"hip-to-ankle distance error (m)", std::abs(got - wanted), 1e-5});

  StickFigureColumn col;
  col.title = "knee flexion " +
              std::to_string(static_cast<int>(std::lround(r.q[knee] * 180 / M_PI))) + " deg";
  col.poses = {Before(f.q_stand), After(r.q)};
  col.markers = {{kin.FramePosition(hip), "hip"}, {kin.FramePosition(ankle), "ankle"}};
  col.guides = {{kin.FramePosition(hip), kin.FramePosition(ankle)}};
  out.svg = Render(f, {col}, "Leg length: the knee angle for a hip-to-ankle distance");
  return out;
}

std::vector<CaseResult> AllCases(const Figure& figure) {
  return {Reach(figure), Vaulter(figure), Glass(figure), LegLength(figure)};
}

}  // namespace ikopt::character
