// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Geometry of each goal: where its residual is zero and how it grows elsewhere, on Panda and
// on small hand-built skeletons whose answers are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "objectives/aim_goal.h"
#include "objectives/banded_goal.h"
#include "objectives/convex_hull.h"
#include "objectives/direction_goal.h"
#include "objectives/distance_goal.h"
#include "objectives/gradient_check.h"
#include "objectives/half_space_goal.h"
#include "objectives/joint_limit_avoidance_goal.h"
#include "objectives/line_goal.h"
#include "objectives/plane_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/smoothness_goal.h"
#include "objectives/so3.h"
#include "objectives/support_polygon_goal.h"
#include "objectives/vector_pair_orientation_goal.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

// Every random draw of this file: uniform in [lo, hi) from the raw bits of a seeded
// std::mt19937_64, the same numbers with every standard library (std::rand, Eigen's Random()
// and the std:: distributions are not).
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

Eigen::Vector3d UniformInCube(std::mt19937_64& rng, double half_side) {
  const double x = Uniform(rng, -half_side, half_side);
  const double y = Uniform(rng, -half_side, half_side);
  const double z = Uniform(rng, -half_side, half_side);
  return Eigen::Vector3d(x, y, z);
}

Eigen::VectorXd Eval(const Objective& g, const Kinematics& kin, Eigen::MatrixXd* J = nullptr) {
  Eigen::VectorXd r;
  EvaluateObjective(g, kin, &r, J);
  return r;
}

class PandaGeometry : public ::testing::Test {
 protected:
  void SetUp() override {
    IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
    q_ = Eigen::VectorXd::Zero(sk_.num_dofs());
    const double ref[] = {0.3, -0.785, 0.2, -2.356, 0.1, 1.571, 0.785};
    for (int i = 0; i < 7; ++i) q_[sk_.GetDof("panda_joint" + std::to_string(i + 1))] = ref[i];
    kin_.Update(q_);
    hand_ = sk_.GetFrame("panda_hand");
    p_ = kin_.FramePosition(hand_);
    R_ = kin_.FrameRotation(hand_);
  }
  Skeleton sk_ = testing::LoadModelOrEmpty("panda/panda.urdf");
  Kinematics kin_{sk_};
  Eigen::VectorXd q_;
  FrameId hand_;
  Eigen::Vector3d p_;
  Eigen::Matrix3d R_;
};

// ---- aim ----------------------------------------------------------------------------------

TEST_F(PandaGeometry, AimIsZeroIffTheAxisPointsAtTheTarget) {
  const Eigen::Vector3d axis_F(0, 0, 1), a_W = R_ * axis_F;
  // Straight ahead at several distances: zero.
  for (double d : {0.01, 0.3, 2.0}) {
    const AimGoal at(sk_, hand_, 3.0 * axis_F, p_ + d * a_W);
    EXPECT_LT(Eval(at, kin_).norm(), 1e-12) << d;
    EXPECT_LT(at.ErrorOf(Eval(at, kin_)).rotation, 1e-7);
  }
  // Behind (the axis points AWAY from the target): the largest residual, not a solution.
  const AimGoal behind(sk_, hand_, axis_F, p_ - 0.5 * a_W);
  EXPECT_NEAR(Eval(behind, kin_).norm(), 2.0, 1e-12);
  EXPECT_NEAR(behind.ErrorOf(Eval(behind, kin_)).rotation, M_PI, 1e-7);
  // Sideways: 90 degrees.
  const Eigen::Vector3d side = R_ * Eigen::Vector3d::UnitX();
  const AimGoal sideways(sk_, hand_, axis_F, p_ + 0.4 * side);
  EXPECT_NEAR(sideways.ErrorOf(Eval(sideways, kin_)).rotation, M_PI / 2, 1e-9);
  // Any target off the ray is not attained.
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d t = p_ + UniformInCube(rng, 0.8);
    const Eigen::Vector3d u = (t - p_).normalized();
    const AimGoal g(sk_, hand_, axis_F, t);
    const double angle = std::acos(std::clamp(u.dot(a_W), -1.0, 1.0));
    EXPECT_NEAR(g.ErrorOf(Eval(g, kin_)).rotation, angle, 1e-9);
  }
}

TEST_F(PandaGeometry, AimWithAnOffsetOriginAndRollIsFree) {
  const Eigen::Vector3d p_FQ(0.02, -0.01, 0.1), axis_F(1, 0, 0);
  const Eigen::Vector3d Q = p_ + R_ * p_FQ, t = Q + 0.7 * (R_ * axis_F);
  const AimGoal g(sk_, hand_, axis_F, t, p_FQ);
  EXPECT_LT(Eval(g, kin_).norm(), 1e-12);
  // Rolling the hand about the aim axis (joint 7 is not that axis, so check via the Jacobian):
  // the Jacobian has rank at most 2.
  Eigen::MatrixXd J;
  Eval(g, kin_, &J);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  EXPECT_LT(svd.singularValues()[2], 1e-9 * svd.singularValues()[0]);
}

TEST_F(PandaGeometry, AimAtItsOwnOriginIsFiniteAndContinuous) {
  const Eigen::Vector3d axis_F(0, 0, 1);
  const AimGoal on(sk_, hand_, axis_F, p_);
  Eigen::MatrixXd J;
  const Eigen::VectorXd r = Eval(on, kin_, &J);
  EXPECT_TRUE(r.allFinite());
  EXPECT_TRUE(J.allFinite());
  EXPECT_NEAR(r.norm(), 1.0, 1e-9);  // u fades to 0: r = the axis itself
  // Continuity across the fallback radius.
  const Eigen::Vector3d side = R_ * Eigen::Vector3d::UnitX();
  const double eps = AimGoal::kMinDistance;
  const AimGoal in(sk_, hand_, axis_F, p_ + (eps * (1 - 1e-9)) * side);
  const AimGoal out(sk_, hand_, axis_F, p_ + (eps * (1 + 1e-9)) * side);
  EXPECT_LT((Eval(in, kin_) - Eval(out, kin_)).norm(), 1e-6);
}

// ---- direction ------------------------------------------------------------------------------

TEST_F(PandaGeometry, DirectionIsZeroWhenParallelAndLargestWhenOpposite) {
  const Eigen::Vector3d axis_F(0, 1, 0), a_W = R_ * axis_F;
  const DirectionGoal same(sk_, hand_, axis_F, 5.0 * a_W);
  EXPECT_LT(Eval(same, kin_).norm(), 1e-12);
  const DirectionGoal opposite(sk_, hand_, axis_F, -a_W);
  EXPECT_NEAR(Eval(opposite, kin_).norm(), 2.0, 1e-12);
  EXPECT_NEAR(opposite.ErrorOf(Eval(opposite, kin_)).rotation, M_PI, 1e-7);
  const Eigen::Vector3d tilted = Eigen::AngleAxisd(0.3, R_.col(0)) * a_W;
  const DirectionGoal t(sk_, hand_, axis_F, tilted);
  EXPECT_NEAR(t.ErrorOf(Eval(t, kin_)).rotation, 0.3, 1e-9);
}

// ---- line, plane, half-space --------------------------------------------------------------

TEST_F(PandaGeometry, LineIsZeroOnTheLineAndMeasuresTheDistanceOffIt) {
  const Eigen::Vector3d d = Eigen::Vector3d(1, 2, -0.5).normalized();
  const Eigen::Vector3d perp = d.unitOrthogonal();
  for (double s : {-1.0, 0.0, 0.37}) {
    const LineGoal on(sk_, hand_, p_ + s * d, 4.0 * d);
    EXPECT_LT(Eval(on, kin_).norm(), 1e-12);
    const LineGoal off(sk_, hand_, p_ + s * d + 0.05 * perp, d);
    EXPECT_NEAR(Eval(off, kin_).norm(), 0.05, 1e-12);
    EXPECT_NEAR(off.ErrorOf(Eval(off, kin_)).position, 0.05, 1e-12);
    EXPECT_LT(std::abs(Eval(off, kin_).dot(d)), 1e-12);  // the perpendicular
  }
}

TEST_F(PandaGeometry, PlaneIsZeroIffOnThePlane) {
  const Eigen::Vector3d n(0.0, 0.0, 2.0);  // not unit: normalised, offset along n̂
  const PlaneGoal on(sk_, hand_, n, p_.z());
  EXPECT_LT(std::abs(Eval(on, kin_)[0]), 1e-12);
  for (double delta : {-0.2, -1e-3, 1e-3, 0.3}) {
    const PlaneGoal g(sk_, hand_, n, p_.z() - delta);
    EXPECT_NEAR(Eval(g, kin_)[0], delta, 1e-12);  // signed distance
    EXPECT_NEAR(g.ErrorOf(Eval(g, kin_)).position, std::abs(delta), 1e-12);
  }
  // A point of the hand that is on the plane.
  const Eigen::Vector3d p_FQ(0.0, 0.0, 0.1);
  const PlaneGoal tip(sk_, hand_, n, (p_ + R_ * p_FQ).z(), p_FQ);
  EXPECT_LT(std::abs(Eval(tip, kin_)[0]), 1e-12);
}

TEST_F(PandaGeometry, HalfSpaceIsZeroInsideAndGrowsLinearlyOutside) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -1.0, 0.2).normalized();
  const double s0 = n.dot(p_);
  Eigen::MatrixXd J;
  for (double inside : {0.0, 1e-6, 0.1, 2.0}) {
    const HalfSpaceGoal g(sk_, hand_, n, s0 + inside);
    EXPECT_EQ(Eval(g, kin_, &J)[0], 0.0);
    EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0);
  }
  double last = 0.0;
  for (double outside : {1e-4, 0.01, 0.1, 0.5}) {
    const HalfSpaceGoal g(sk_, hand_, n, s0 - outside);
    const double r = Eval(g, kin_, &J)[0];
    EXPECT_NEAR(r, outside, 1e-12);
    EXPECT_GT(r, last);
    last = r;
    EXPECT_GT(J.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LE(CheckObjectiveJacobian(g, kin_).max_relative_error, 1e-6);
  }
}

// ---- distance -----------------------------------------------------------------------------

TEST_F(PandaGeometry, DistanceIsZeroInsideTheRangeAndSignedOutside) {
  const FrameId base = sk_.GetFrame("panda_link0");
  const double rho = (p_ - kin_.FramePosition(base)).norm();
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  EXPECT_EQ(Eval(DistanceGoal(sk_, hand_, o, base, o, rho - 0.1, rho + 0.1), kin_)[0], 0.0);
  EXPECT_NEAR(Eval(DistanceGoal(sk_, hand_, o, base, o, rho, rho), kin_)[0], 0.0, 1e-12);
  EXPECT_NEAR(Eval(DistanceGoal(sk_, hand_, o, base, o, 0.0, rho - 0.2), kin_)[0], 0.2, 1e-12);
  EXPECT_NEAR(Eval(DistanceGoal(sk_, hand_, o, base, o, rho + 0.3), kin_)[0], -0.3, 1e-12);
  const DistanceGoal exact(sk_, hand_, o, base, o, rho + 0.05, rho + 0.05);
  EXPECT_NEAR(Eval(exact, kin_)[0], -0.05, 1e-12);
  EXPECT_NEAR(exact.ErrorOf(Eval(exact, kin_)).position, 0.05, 1e-12);
}

TEST_F(PandaGeometry, DistanceBetweenCoincidentPointsIsFinite) {
  // Two points of the same frame at the same place: ρ = 0 for every θ.
  const DistanceGoal g(sk_, hand_, Eigen::Vector3d::Zero(), hand_, Eigen::Vector3d::Zero(), 0.1);
  Eigen::MatrixXd J;
  const Eigen::VectorXd r = Eval(g, kin_, &J);
  EXPECT_NEAR(r[0], -0.1, 1e-15);
  EXPECT_TRUE(J.allFinite());
}

// ---- banded -------------------------------------------------------------------------------

TEST_F(PandaGeometry, BandIsZeroInsideAndContinuousOutside) {
  const Eigen::Vector3d band(0.02, 0.05, 0.0);
  const Eigen::Vector3d offset(0.015, -0.04, 0.0);  // inside in x and y, exact in z
  const auto inner = std::make_shared<PositionGoal>(sk_, hand_, p_ - offset);
  const BandedGoal g(inner, band);
  Eigen::MatrixXd J, J_in;
  const Eigen::VectorXd r = Eval(g, kin_, &J);
  EXPECT_EQ(r.cwiseAbs().maxCoeff(), 0.0);
  Eval(*inner, kin_, &J_in);
  EXPECT_EQ(J.row(0).cwiseAbs().maxCoeff(), 0.0);  // inside the band: no pull
  EXPECT_EQ(J.row(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((J.row(2) - J_in.row(2)).cwiseAbs().maxCoeff(), 0.0);  // [0, 0]: the inner goal's

  // Outside: the excess over the band, equal to the inner residual's J there.
  const Eigen::Vector3d far(0.05, -0.08, 0.01);
  const BandedGoal g2(std::make_shared<PositionGoal>(sk_, hand_, p_ - far), band);
  const Eigen::VectorXd r2 = Eval(g2, kin_, &J);
  EXPECT_NEAR(r2[0], 0.05 - 0.02, 1e-12);
  EXPECT_NEAR(r2[1], -0.08 + 0.05, 1e-12);
  EXPECT_NEAR(r2[2], 0.01, 1e-12);
  EXPECT_NEAR(g2.ErrorOf(r2).position, r2.norm(), 1e-15);
  // Continuity at the edge.
  const BandedGoal edge(
      std::make_shared<PositionGoal>(sk_, hand_, p_ - Eigen::Vector3d(0.02 + 1e-12, 0, 0)), band);
  EXPECT_LT(Eval(edge, kin_).norm(), 1e-11);
  // One-sided band: only too-high z is penalised.
  Eigen::VectorXd lo(3), hi(3);
  lo << -INFINITY, -INFINITY, -INFINITY;
  hi << INFINITY, INFINITY, 0.0;
  const BandedGoal ceiling(
      std::make_shared<PositionGoal>(sk_, hand_, p_ + Eigen::Vector3d(3, 3, 0.1)), lo, hi);
  EXPECT_EQ(Eval(ceiling, kin_).norm(), 0.0);
  const BandedGoal ceiling2(
      std::make_shared<PositionGoal>(sk_, hand_, p_ - Eigen::Vector3d(3, 3, 0.1)), lo, hi);
  EXPECT_NEAR(Eval(ceiling2, kin_).norm(), 0.1, 1e-12);
}

// ---- support polygon ----------------------------------------------------------------------

// A free-floating point mass: the centre of mass is the floating base's translation (+ offset),
// so it can be placed anywhere exactly.
Skeleton PointMass(const Eigen::Vector3d& p_LC) {
  SkeletonBuilder b("point_mass");
  Inertial in;
  in.mass = 2.0;
  in.p_LC = p_LC;
  b.AddLink("body", in);
  b.AddFloatingBase("base", "world");
  return b.Build();
}

TEST(SupportPolygonGeometry, ZeroIffTheProjectionIsInside) {
  const Skeleton sk = PointMass(Eigen::Vector3d::Zero());
  Kinematics kin(sk);
  // A square [-0.1, 0.1]² on the ground z = 0, given clockwise, then counter-clockwise.
  const std::vector<Eigen::Vector3d> cw = {
      {-0.1, -0.1, 0}, {-0.1, 0.1, 0}, {0.1, 0.1, 0}, {0.1, -0.1, 0}};
  const std::vector<Eigen::Vector3d> ccw(cw.rbegin(), cw.rend());
  for (const auto& poly : {cw, ccw}) {
    const SupportPolygonGoal g(sk, poly);
    std::mt19937_64 rng(7);
    auto u = [](std::mt19937_64& g) { return Uniform(g, -0.3, 0.3); };
    int inside_seen = 0, outside_seen = 0;
    for (int i = 0; i < 400; ++i) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(sk.num_dofs());
      q[sk.GetDof("base_x")] = u(rng);
      q[sk.GetDof("base_y")] = u(rng);
      q[sk.GetDof("base_z")] = 1.0 + u(rng);  // height does not matter
      q[sk.GetDof("base_rz")] = u(rng);
      kin.Update(q);
      const double x = q[sk.GetDof("base_x")], y = q[sk.GetDof("base_y")];
      const bool inside = std::abs(x) <= 0.1 && std::abs(y) <= 0.1;
      const Eigen::VectorXd r = Eval(g, kin);
      if (inside) {
        ++inside_seen;
        EXPECT_EQ(r.norm(), 0.0);
        EXPECT_LE(g.SignedDistance(kin), 0.0);
      } else {
        ++outside_seen;
        // Distance to the square, from the per-edge excesses.
        const double dx = std::max(0.0, std::abs(x) - 0.1), dy = std::max(0.0, std::abs(y) - 0.1);
        EXPECT_NEAR(r.norm(), std::hypot(dx, dy), 1e-12);
        EXPECT_NEAR(g.ErrorOf(r).position, std::hypot(dx, dy), 1e-12);
        EXPECT_GT(g.SignedDistance(kin), 0.0);
      }
    }
    EXPECT_GT(inside_seen, 20);
    EXPECT_GT(outside_seen, 20);
  }
}

TEST(SupportPolygonGeometry, TiltedGroundAndHeightTarget) {
  const Skeleton sk = PointMass(Eigen::Vector3d(0, 0, 0.2));
  Kinematics kin(sk);
  // Ground ⟂ up = x, at x = 0.5: a triangle in the y–z plane.
  const std::vector<Eigen::Vector3d> tri = {{0.5, 0, 0}, {0.5, 1, 0}, {0.5, 0, 1}};
  const SupportPolygonGoal g(sk, tri, std::nullopt, Eigen::Vector3d(2, 0, 0), 0.25);
  EXPECT_DOUBLE_EQ(g.ground_height(), 0.5);
  EXPECT_EQ(g.num_residuals(), 4);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(sk.num_dofs());
  q[sk.GetDof("base_x")] = 0.75;  // 0.25 above the ground
  q[sk.GetDof("base_y")] = 0.2;
  q[sk.GetDof("base_z")] = 0.2 - 0.2;  // the mass sits 0.2 above the body origin: z = 0.2
  kin.Update(q);
  EXPECT_LT(Eval(g, kin).norm(), 1e-12);
  q[sk.GetDof("base_x")] = 0.8;  // 5 cm too high, still inside
  kin.Update(q);
  const Eigen::VectorXd r = Eval(g, kin);
  EXPECT_NEAR(r[3], 0.05, 1e-12);
  EXPECT_EQ(r.head<3>().norm(), 0.0);
  q[sk.GetDof("base_y")] = -0.1;  // outside the edge y = 0 by 0.1
  kin.Update(q);
  EXPECT_NEAR(Eval(g, kin).head<3>().norm(), 0.1, 1e-12);
}

TEST(SupportPolygonGeometry, AtlasCentreOfMassOverItsFeet) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  const Skeleton sk = testing::LoadModel("atlas/atlas_minimal_contact.urdf", true);
  Kinematics kin(sk);
  kin.Update(sk.MidConfiguration());
  const Eigen::Vector3d c = kin.CenterOfMass();
  auto square = [&](const Eigen::Vector3d& centre, double half) {
    return std::vector<Eigen::Vector3d>{
        centre + Eigen::Vector3d(-half, -half, 0), centre + Eigen::Vector3d(half, -half, 0),
        centre + Eigen::Vector3d(half, half, 0), centre + Eigen::Vector3d(-half, half, 0)};
  };
  const Eigen::Vector3d ground(c.x(), c.y(), 0.0);
  EXPECT_EQ(Eval(SupportPolygonGoal(sk, square(ground, 0.1)), kin).norm(), 0.0);
  const SupportPolygonGoal away(sk, square(ground + Eigen::Vector3d(0.5, 0, 0), 0.1));
  EXPECT_NEAR(Eval(away, kin).norm(), 0.4, 1e-9);
  // The subtree of the left leg has its own centre of mass.
  const FrameId thigh = sk.GetFrame("l_uleg");
  const SupportPolygonGoal leg(sk, square(ground, 0.1), thigh);
  const Eigen::Vector3d c_leg = kin.CenterOfMass(thigh);
  const double dy = std::max(0.0, std::abs(c_leg.y() - c.y()) - 0.1);
  const double dx = std::max(0.0, std::abs(c_leg.x() - c.x()) - 0.1);
  EXPECT_NEAR(Eval(leg, kin).norm(), std::hypot(dx, dy), 1e-9);
}

// ---- joint-space goals --------------------------------------------------------------------

TEST_F(PandaGeometry, PostureAndSmoothnessPullTowardTheirReference) {
  const int n = sk_.num_dofs();
  Eigen::VectorXd k = Eigen::VectorXd::Zero(n);
  k[0] = 4.0;
  k[3] = 0.25;
  const Eigen::VectorXd rest = q_ + Eigen::VectorXd::Constant(n, 0.1);
  const PostureGoal posture(sk_, rest, k);
  EXPECT_TRUE(posture.is_preference());
  EXPECT_EQ(posture.num_residuals(), 2);
  Eigen::MatrixXd J;
  const Eigen::VectorXd r = Eval(posture, kin_, &J);
  EXPECT_NEAR(r[0], 2.0 * -0.1, 1e-15);
  EXPECT_NEAR(r[1], 0.5 * -0.1, 1e-15);
  EXPECT_EQ(J(0, 0), 2.0);
  EXPECT_EQ(J(1, 3), 0.5);
  EXPECT_EQ(J.cwiseAbs().sum(), 2.5);

  const PostureGoal by_name =
      PostureGoal::FromNames(sk_, {{"panda_joint2", 0.5}}, {{"panda_joint2", 9.0}}, 0.0);
  ASSERT_EQ(by_name.num_residuals(), 1);
  EXPECT_NEAR(Eval(by_name, kin_)[0], 3.0 * (q_[sk_.GetDof("panda_joint2")] - 0.5), 1e-15);
  // Unnamed DOF rest at the mid-limit configuration.
  const PostureGoal mid = PostureGoal::FromNames(sk_, {}, {}, 1.0);
  EXPECT_NEAR((Eval(mid, kin_) - (q_ - sk_.MidConfiguration())).norm(), 0.0, 1e-15);

  const SmoothnessGoal smooth(sk_, q_, 2.0);
  EXPECT_TRUE(smooth.is_preference());
  EXPECT_EQ(Eval(smooth, kin_).norm(), 0.0);
  kin_.Update(q_ + Eigen::VectorXd::Constant(n, 0.01));
  EXPECT_NEAR(Eval(smooth, kin_).norm(), std::sqrt(2.0) * 0.01 * std::sqrt(n), 1e-14);
}

TEST_F(PandaGeometry, JointLimitAvoidanceIsZeroInTheMiddleBand) {
  const JointLimitAvoidanceGoal g(sk_, 0.1, 4.0);
  EXPECT_TRUE(g.is_preference());
  EXPECT_EQ(g.num_residuals(), sk_.num_dofs());  // Panda: every DOF bounded (fingers too)
  const Eigen::VectorXd lo = sk_.lower_limits(), hi = sk_.upper_limits();
  kin_.Update(sk_.MidConfiguration());
  EXPECT_EQ(Eval(g, kin_).norm(), 0.0);
  // At the upper limit of joint 4: r = √k = 2; at the lower limit: −2; at the band edge: 0.
  const int j = sk_.GetDof("panda_joint4");
  const int row =
      static_cast<int>(std::find(g.dofs().begin(), g.dofs().end(), j) - g.dofs().begin());
  Eigen::VectorXd q = sk_.MidConfiguration();
  q[j] = hi[j];
  kin_.Update(q);
  EXPECT_NEAR(Eval(g, kin_)[row], 2.0, 1e-12);
  q[j] = lo[j];
  kin_.Update(q);
  EXPECT_NEAR(Eval(g, kin_)[row], -2.0, 1e-12);
  q[j] = hi[j] - 0.1 * (hi[j] - lo[j]);
  kin_.Update(q);
  EXPECT_NEAR(Eval(g, kin_)[row], 0.0, 1e-12);
  q[j] = hi[j] - 0.05 * (hi[j] - lo[j]);  // half way into the margin
  kin_.Update(q);
  EXPECT_NEAR(Eval(g, kin_)[row], 1.0, 1e-12);
  // A subset by name.
  const JointLimitAvoidanceGoal sub(sk_, 0.2, 1.0, {"panda_joint1", "panda_joint7"});
  EXPECT_EQ(sub.num_residuals(), 2);
}

// ---- vector-pair error conversion ----------------------------------------------------------

TEST_F(PandaGeometry, VectorPairErrorIsTheRotationAngle) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector4d v;
    do {
      for (int k = 0; k < 4; ++k) v[k] = Uniform(rng, -1.0, 1.0);
    } while (v.norm() < 0.1 || v.norm() > 1.0);  // uniform directions in the unit 4-ball
    const Eigen::Quaterniond qg(v[0], v[1], v[2], v[3]);
    const Eigen::Matrix3d R_WG = qg.normalized().toRotationMatrix();
    const VectorPairOrientationGoal g(sk_, hand_, R_WG);
    const Eigen::VectorXd r = Eval(g, kin_);
    const double angle = Eigen::AngleAxisd(R_WG.transpose() * R_).angle();
    EXPECT_NEAR(g.ErrorOf(r).rotation, angle, 1e-7);
    // The fallback (for vectors that are not residuals of this goal) never under-reports.
    // Scaling by (1 − 1e-6) forces the fallback; the bound is ≥ the angle of the true residual.
    const Eigen::VectorXd scaled = r * (1.0 - 1e-6);
    EXPECT_GE(g.ErrorOf(scaled).rotation, angle * (1.0 - 1e-5) - 1e-9);
  }
}

TEST(ConvexHull, DropsInteriorCollinearAndRepeatedPointsCounterClockwise) {
  // A 2 × 1 rectangle given clockwise with an interior point, an edge midpoint and a repeat.
  const std::vector<Eigen::Vector2d> pts = {{0, 0}, {0, 1},   {1, 1}, {2, 1},
                                            {2, 0}, {1, 0.5}, {1, 0}, {2, 0}};
  const std::vector<Eigen::Vector2d> h = ConvexHull(pts);
  ASSERT_EQ(h.size(), 4u);
  const std::vector<Eigen::Vector2d> expected = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(h[i], expected[i]) << i;
  EXPECT_EQ(ConvexHull({{1, 1}, {1, 1}}).size(), 1u);
}

}  // namespace
}  // namespace ikopt
