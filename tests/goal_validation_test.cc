// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Bad input to a goal, a problem or a constraint throws std::invalid_argument whose message
// names the field at fault.
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "constraints/linear_constraints.h"
#include "objectives/aim_goal.h"
#include "objectives/banded_goal.h"
#include "objectives/direction_goal.h"
#include "objectives/distance_goal.h"
#include "objectives/half_space_goal.h"
#include "objectives/joint_limit_avoidance_goal.h"
#include "objectives/line_goal.h"
#include "objectives/orientation_goal.h"
#include "objectives/plane_goal.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "objectives/posture_goal.h"
#include "objectives/smoothness_goal.h"
#include "objectives/support_polygon_goal.h"
#include "objectives/vector_pair_orientation_goal.h"
#include "solver/problem.h"
#include "tests/support/test_support.h"

namespace ikopt {
namespace {

// Runs `f`, expects std::invalid_argument whose message contains `field`.
template <class F>
void ExpectFieldError(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming '" << field << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message '" << e.what() << "' does not name '" << field << "'";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

class GoalValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
    hand_ = sk_.GetFrame("panda_hand");
  }
  Skeleton sk_ = testing::LoadModelOrEmpty("panda/panda.urdf");
  FrameId hand_;
  FrameId bad_{9999};
  Eigen::Vector3d p_{0.3, 0.1, 0.5}, zero_ = Eigen::Vector3d::Zero(), nan_{0.0, kNaN, 0.0},
                                     inf_{kInf, 0.0, 0.0}, z_ = Eigen::Vector3d::UnitZ();
};

TEST_F(GoalValidation, UnknownFrame) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  ExpectFieldError([&] { PositionGoal(sk_, bad_, p_); }, "position.frame");
  ExpectFieldError([&] { OrientationGoal(sk_, bad_, I); }, "orientation.frame");
  ExpectFieldError([&] { PoseGoal(sk_, bad_, Eigen::Isometry3d::Identity()); }, "pose.frame");
  ExpectFieldError([&] { VectorPairOrientationGoal(sk_, bad_, I); },
                   "vector_pair_orientation.frame");
  ExpectFieldError([&] { AimGoal(sk_, bad_, z_, p_); }, "aim.frame");
  ExpectFieldError([&] { DirectionGoal(sk_, bad_, z_, z_); }, "direction.frame");
  ExpectFieldError([&] { LineGoal(sk_, bad_, p_, z_); }, "line.frame");
  ExpectFieldError([&] { PlaneGoal(sk_, bad_, z_, 0.0); }, "plane.frame");
  ExpectFieldError([&] { HalfSpaceGoal(sk_, bad_, z_, 0.0); }, "half_space.frame");
  ExpectFieldError([&] { DistanceGoal(sk_, bad_, zero_, hand_, zero_, 0.1); }, "distance.frame");
  ExpectFieldError([&] { DistanceGoal(sk_, hand_, zero_, bad_, zero_, 0.1); },
                   "distance.other_frame");
  ExpectFieldError(
      [&] {
        SupportPolygonGoal(sk_, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, bad_);
      },
      "support_polygon.root");
  // The by-name lookups of the skeleton name the field too.
  ExpectFieldError([&] { sk_.GetFrame("panda_hnd", "aim.frame"); }, "aim.frame");
}

TEST_F(GoalValidation, ZeroLengthAxisOrDirection) {
  ExpectFieldError([&] { AimGoal(sk_, hand_, zero_, p_); }, "aim.axis");
  ExpectFieldError([&] { DirectionGoal(sk_, hand_, zero_, z_); }, "direction.axis");
  ExpectFieldError([&] { DirectionGoal(sk_, hand_, z_, zero_); }, "direction.direction");
  ExpectFieldError([&] { LineGoal(sk_, hand_, p_, zero_); }, "line.direction");
  ExpectFieldError([&] { PlaneGoal(sk_, hand_, zero_, 0.0); }, "plane.normal");
  ExpectFieldError([&] { HalfSpaceGoal(sk_, hand_, 1e-14 * z_, 0.0); }, "half_space.normal");
  ExpectFieldError(
      [&] {
        SupportPolygonGoal(sk_, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, zero_);
      },
      "support_polygon.up");
}

TEST_F(GoalValidation, NanOrInfInATarget) {
  ExpectFieldError([&] { PositionGoal(sk_, hand_, nan_); }, "position.target");
  ExpectFieldError([&] { PositionGoal(sk_, hand_, p_, inf_); }, "position.point");
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R(1, 1) = kNaN;
  ExpectFieldError([&] { OrientationGoal(sk_, hand_, R); }, "orientation.target");
  ExpectFieldError(
      [&] { VectorPairOrientationGoal(sk_, hand_, 2.0 * Eigen::Matrix3d::Identity()); },
      "vector_pair_orientation.target");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = inf_;
  ExpectFieldError([&] { PoseGoal(sk_, hand_, X); }, "pose.target.position");
  ExpectFieldError([&] { AimGoal(sk_, hand_, z_, nan_); }, "aim.target");
  ExpectFieldError([&] { AimGoal(sk_, hand_, inf_, p_); }, "aim.axis");
  ExpectFieldError([&] { LineGoal(sk_, hand_, inf_, z_); }, "line.origin");
  ExpectFieldError([&] { PlaneGoal(sk_, hand_, z_, kNaN); }, "plane.offset");
  ExpectFieldError([&] { HalfSpaceGoal(sk_, hand_, z_, kInf); }, "half_space.offset");
  ExpectFieldError([&] { DistanceGoal(sk_, hand_, nan_, hand_, zero_, 0.1); }, "distance.point");
  ExpectFieldError([&] { DistanceGoal(sk_, hand_, zero_, hand_, zero_, 0.1, kNaN); },
                   "distance.max");
  ExpectFieldError(
      [&] {
        SupportPolygonGoal(sk_, {{0, 0, 0}, {1, kNaN, 0}, {0, 1, 0}});
      },
      "support_polygon.polygon[1]");
  ExpectFieldError(
      [&] {
        SupportPolygonGoal(sk_, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}, z_, kInf);
      },
      "support_polygon.height");
  Eigen::VectorXd rest = sk_.MidConfiguration();
  rest[2] = kNaN;
  ExpectFieldError([&] { PostureGoal(sk_, rest, Eigen::VectorXd::Ones(sk_.num_dofs())); },
                   "posture.rest");
  ExpectFieldError([&] { SmoothnessGoal(sk_, rest, 1.0); }, "smoothness.previous");
}

TEST_F(GoalValidation, NegativeWeightOrTolerance) {
  Problem p(std::make_shared<Skeleton>(sk_));
  const auto goal = std::make_shared<PositionGoal>(sk_, hand_, p_);
  ExpectFieldError([&] { p.AddGoal(goal, -1.0, "reach"); }, "reach.weight");
  ExpectFieldError([&] { p.AddGoal(goal, kNaN); }, ".weight");
  ExpectFieldError([&] { p.AddHardGoal(goal, -1e-3, "touch"); }, "touch.tolerance");
  EXPECT_EQ(p.terms().size(), 0u);
  ExpectFieldError([&] { BandedGoal(goal, Eigen::Vector3d(0.1, -0.1, 0.1)); }, "banded.band[1]");
  ExpectFieldError([&] { BandedGoal(goal, Eigen::Vector2d(0.1, 0.1)); }, "banded.band");
  ExpectFieldError(
      [&] { BandedGoal(goal, Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(1, 1, 0.1)); },
      "banded.upper[2]");
  ExpectFieldError([&] { BandedGoal(nullptr, Eigen::Vector3d::Zero()); }, "banded.goal");
  ExpectFieldError([&] { DistanceGoal(sk_, hand_, zero_, hand_, zero_, -0.1); }, "distance.min");
  ExpectFieldError([&] { DistanceGoal(sk_, hand_, zero_, hand_, zero_, 0.3, 0.2); },
                   "distance.max");
  ExpectFieldError([&] { PoseGoal(sk_, hand_, Eigen::Isometry3d::Identity(), -1.0); },
                   "pose.length_scale");
  Eigen::VectorXd k = Eigen::VectorXd::Ones(sk_.num_dofs());
  k[1] = -1.0;
  ExpectFieldError([&] { PostureGoal(sk_, sk_.MidConfiguration(), k); }, "posture.stiffness");
  ExpectFieldError([&] { SmoothnessGoal(sk_, sk_.MidConfiguration(), 0.0); },
                   "smoothness.stiffness");
  ExpectFieldError([&] { JointLimitAvoidanceGoal(sk_, 0.0); }, "joint_limit_avoidance.margin");
  ExpectFieldError([&] { JointLimitAvoidanceGoal(sk_, 0.6); }, "joint_limit_avoidance.margin");
  ExpectFieldError([&] { JointLimitAvoidanceGoal(sk_, 0.1, -2.0); },
                   "joint_limit_avoidance.stiffness");
}

TEST_F(GoalValidation, SupportPolygonNeedsThreeConvexPoints) {
  const std::string f = "support_polygon.polygon";
  ExpectFieldError([&] { SupportPolygonGoal(sk_, {}); }, f);
  ExpectFieldError([&] { SupportPolygonGoal(sk_, {{0, 0, 0}, {1, 0, 0}}); }, f);
  // An L shape (concave), either orientation.
  std::vector<Eigen::Vector3d> l = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0},
                                    {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  ExpectFieldError([&] { SupportPolygonGoal(sk_, l); }, f);
  std::reverse(l.begin(), l.end());
  ExpectFieldError([&] { SupportPolygonGoal(sk_, l); }, f);
  // A pentagram: every corner turns the same way, but it winds twice.
  std::vector<Eigen::Vector3d> star;
  for (int k = 0; k < 5; ++k) {
    const double t = 2.0 * M_PI * (2 * k % 5) / 5.0;
    star.emplace_back(std::cos(t), std::sin(t), 0.0);
  }
  ExpectFieldError([&] { SupportPolygonGoal(sk_, star); }, f);
  // Collinear points (zero area) and a repeated point.
  ExpectFieldError([&] { SupportPolygonGoal(sk_, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}); }, f);
  ExpectFieldError(
      [&] {
        SupportPolygonGoal(sk_, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
      },
      f);
  // Points that only degenerate when projected along "up".
  ExpectFieldError([&] { SupportPolygonGoal(sk_, {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}}); }, f);
  // Valid: a convex quadrilateral in either orientation, and a polygon with a collinear vertex.
  std::vector<Eigen::Vector3d> quad = {{0, 0, 0}, {1, 0, 0}, {1.2, 1, 0}, {0, 1, 0}};
  EXPECT_NO_THROW(SupportPolygonGoal(sk_, quad));
  std::reverse(quad.begin(), quad.end());
  EXPECT_NO_THROW(SupportPolygonGoal(sk_, quad));
  EXPECT_NO_THROW(SupportPolygonGoal(sk_, {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
}

TEST_F(GoalValidation, JointSpaceSizesAndNames) {
  const int n = sk_.num_dofs();
  ExpectFieldError(
      [&] { PostureGoal(sk_, Eigen::VectorXd::Zero(n - 1), Eigen::VectorXd::Ones(n)); },
      "posture.rest");
  ExpectFieldError([&] { PostureGoal(sk_, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(2)); },
                   "posture.stiffness");
  ExpectFieldError([&] { PostureGoal(sk_, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)); },
                   "posture.stiffness");
  ExpectFieldError([&] { PostureGoal::FromNames(sk_, {{"elbow", 0.1}}, {}); }, "posture.rest");
  ExpectFieldError([&] { PostureGoal::FromNames(sk_, {}, {{"elbow", 1.0}}); }, "posture.stiffness");
  ExpectFieldError([&] { JointLimitAvoidanceGoal(sk_, 0.1, 1.0, {"nope"}); },
                   "joint_limit_avoidance.joints");
  // A free-floating body has no bounded DOF at all.
  SkeletonBuilder b("free");
  b.AddLink("body");
  b.AddFloatingBase();
  const Skeleton free_body = b.Build();
  ExpectFieldError([&] { JointLimitAvoidanceGoal{free_body}; }, "joint_limit_avoidance.joints");
  ExpectFieldError(
      [&] {
        SupportPolygonGoal(free_body, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
      },
      "support_polygon.root");  // no mass
}

TEST_F(GoalValidation, LinearConstraints) {
  LinearConstraints lc;
  ExpectFieldError(
      [&] {
        lc.Add(sk_, "spine", {"panda_joint1", "panda_joint2"}, {1.0},
               LinearConstraint::Sense::kEqual, 0.0);
      },
      "spine");
  ExpectFieldError(
      [&] {
        lc.Add(sk_, "couple", {"panda_joint1", "elbow"}, {1.0, -1.0},
               LinearConstraint::Sense::kEqual, 0.0);
      },
      "'couple'.joints: unknown joint or DOF 'elbow'");
  ExpectFieldError(
      [&] {
        lc.Add(sk_, "nan", {"panda_joint1"}, {kNaN}, LinearConstraint::Sense::kLessEqual, 0.0);
      },
      "coefficients");
  EXPECT_TRUE(lc.empty());
  EXPECT_NO_THROW(lc.Add(sk_, "ok", {"panda_joint1", "panda_joint3"}, {1.0, -1.0},
                         LinearConstraint::Sense::kEqual, 0.0));
}

}  // namespace
}  // namespace ikopt
