// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Forward kinematics against Orocos KDL on the real URDFs, and every analytic Jacobian (frame,
// point, centre of mass) against central finite differences.
#include "skeleton/kinematics.h"

#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <cstring>
#include <random>

#include "tests/support/test_support.h"

namespace ikopt {
namespace {

struct ChainCase {
  std::string file;
  bool floating;
  std::string base, tip;
};

// Every chain listed in ../shared/models/README.md.
std::vector<ChainCase> Chains() {
  return {{"panda/panda.urdf", false, "panda_link0", "panda_link8"},
          {"panda/panda.urdf", false, "panda_link0", "panda_hand"},
          {"panda/panda.urdf", false, "panda_link0", "panda_hand_tcp"},
          {"ur5e/ur5e.urdf", false, "base_link", "tool0"},
          {"ur5e/ur5e.urdf", false, "base_link", "flange"},
          {"ur5e/ur5e.urdf", false, "world", "tool0"},
          {"iiwa14/iiwa14_no_collision.urdf", false, "base", "iiwa_link_7"},
          {"iiwa14/iiwa14_no_collision.urdf", false, "base", "iiwa_link_ee"},
          {"iiwa14/iiwa14_no_collision.urdf", false, "iiwa_link_0", "iiwa_link_7"},
          {"atlas/atlas_minimal_contact.urdf", true, "pelvis", "l_hand"},
          {"atlas/atlas_minimal_contact.urdf", true, "pelvis", "r_hand"},
          {"atlas/atlas_minimal_contact.urdf", true, "pelvis", "l_foot"},
          {"atlas/atlas_minimal_contact.urdf", true, "pelvis", "r_foot"},
          {"atlas/atlas_minimal_contact.urdf", true, "pelvis", "head"},
          {"atlas/atlas_minimal_contact.urdf", true, "utorso", "l_hand"}};
}

TEST(Kinematics, ForwardKinematicsMatchesKdlOnEveryListedChain) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "ur5e/ur5e.urdf", "iiwa14/iiwa14_no_collision.urdf",
                            "atlas/atlas_minimal_contact.urdf");
  std::mt19937_64 rng(42);
  for (const ChainCase& c : Chains()) {
    SCOPED_TRACE(c.file + " " + c.base + " -> " + c.tip);
    const Skeleton sk = testing::LoadModel(c.file, c.floating);
    Kinematics kin(sk);
    const auto kdl = testing::MakeKdlChain(testing::ModelPath(c.file), c.base, c.tip);
    KDL::ChainFkSolverPos_recursive fk(kdl.chain);
    const FrameId base = sk.GetFrame(c.base), tip = sk.GetFrame(c.tip);
    std::vector<int> dof_of_kdl;
    for (const auto& n : kdl.joint_names) dof_of_kdl.push_back(sk.GetDof(n));
    EXPECT_EQ(sk.DofsBetween(base, tip).size(), kdl.joint_names.size());
    double worst_p = 0, worst_r = 0;
    for (int trial = 0; trial < 1000; ++trial) {
      const Eigen::VectorXd q = testing::RandomConfiguration(sk, rng);
      kin.Update(q);
      const Eigen::Isometry3d X_BT = kin.FramePose(base).inverse() * kin.FramePose(tip);
      KDL::JntArray qk(kdl.chain.getNrOfJoints());
      for (size_t i = 0; i < dof_of_kdl.size(); ++i) qk(i) = q[dof_of_kdl[i]];
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(qk, F), 0);
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) R(r, k) = F.M(r, k);
      const Eigen::Vector3d p(F.p.x(), F.p.y(), F.p.z());
      worst_p = std::max(worst_p, (X_BT.translation() - p).norm());
      worst_r = std::max(worst_r, Eigen::AngleAxisd(X_BT.linear().transpose() * R).angle());
    }
    EXPECT_LT(worst_p, 1e-12);
    EXPECT_LT(worst_r, 1e-12);
  }
}

TEST(Kinematics, PandaTipAtZeroMatchesPublishedPosition) {
  IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf");
  const Skeleton sk = testing::LoadModel("panda/panda.urdf");
  Kinematics kin(sk);
  kin.Update(sk.ZeroConfiguration());
  const Eigen::Vector3d p = kin.FramePosition(sk.GetFrame("panda_hand_tcp"));
  EXPECT_NEAR(p.x(), 0.088, 1e-4);
  EXPECT_NEAR(p.y(), 0.0, 1e-4);
  EXPECT_NEAR(p.z(), 0.8226, 1e-4);
}

// Checks the frame, point and centre-of-mass Jacobians of every frame of `sk`.
void CheckJacobians(const Skeleton& sk, int trials, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Kinematics kin(sk), kin_fd(sk);
  const Eigen::Vector3d p_F(0.03, -0.02, 0.05);
  for (int t = 0; t < trials; ++t) {
    const Eigen::VectorXd q = testing::RandomConfiguration(sk, rng);
    kin.Update(q);
    for (int f = 0; f < sk.num_frames(); ++f) {
      const FrameId F{f};
      SCOPED_TRACE(sk.frame(F).name);
      Eigen::MatrixXd J;
      kin.FrameJacobian(F, &J);
      // Linear rows: derivative of the origin; angular rows: ω from dR Rᵀ.
      const Eigen::Matrix3d R0 = kin.FrameRotation(F);
      auto pose_fd = [&](const Eigen::VectorXd& x) {
        kin_fd.Update(x);
        Eigen::VectorXd out(6);
        out.head<3>() = kin_fd.FramePosition(F);
        const Eigen::AngleAxisd aa(kin_fd.FrameRotation(F) * R0.transpose());
        out.tail<3>() = aa.angle() * aa.axis();
        return out;
      };
      EXPECT_LT(testing::RelativeError(J, testing::NumericJacobian(pose_fd, q)), 1e-6);
      Eigen::MatrixXd Jp;
      kin.PointJacobian(F, p_F, &Jp);
      auto point_fd = [&](const Eigen::VectorXd& x) {
        kin_fd.Update(x);
        return Eigen::VectorXd(kin_fd.PointPosition(F, p_F));
      };
      EXPECT_LT(testing::RelativeError(Jp, testing::NumericJacobian(point_fd, q)), 1e-6);
      if (sk.frame(F).is_link && sk.SubtreeMass(F) > 0) {
        Eigen::MatrixXd Jc;
        kin.CenterOfMassJacobian(F, &Jc);
        auto com_fd = [&](const Eigen::VectorXd& x) {
          kin_fd.Update(x);
          return Eigen::VectorXd(kin_fd.CenterOfMass(F));
        };
        EXPECT_LT(testing::RelativeError(Jc, testing::NumericJacobian(com_fd, q)), 1e-6);
      }
    }
  }
}

TEST(Kinematics, JacobiansMatchFiniteDifferencesOnRealModels) {
  for (const auto& m : testing::RealModels()) {
    IKOPT_SKIP_WITHOUT_MODELS(m.file);
  }
  for (const auto& m : testing::RealModels()) {
    SCOPED_TRACE(m.name);
    const Skeleton sk = testing::LoadModel(m.file, m.floating_base);
    CheckJacobians(sk, m.name == "atlas" ? 20 : 100, 7);
  }
}

TEST(Kinematics, JacobiansMatchFiniteDifferencesOnMixedJointTypes) {
  const Skeleton sk = testing::MixedJointSkeleton();
  CheckJacobians(sk, 100, 11);
}

// Joint placements that are quarter turns (rpy of ±π/2 and π, whose rounded cosines are
// ~6e-17) take Kinematics' permutation path; any other placement, even one a few µrad from a
// quarter turn, the full product. Both against a pose composed here from the joint origins
// and Eigen's angle-axis rotations, for random joint values on a chain that mixes them.
TEST(Kinematics, QuarterTurnPlacementsMatchTheComposedPose) {
  const double h = M_PI / 2;
  const std::vector<Eigen::Vector3d> rpy = {
      {h, 0, 0},  {-h, 0, 0},      {0, h, M_PI}, {h, 0, h},   {M_PI, 0, 0},
      {1.5708, 0, 0},  // 3.7e-6 rad from a quarter turn: must not be treated as one
      {0.3, -1.1, 2.0}, {0, 0, 0}};
  const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY(),
                                             Eigen::Vector3d(1, 2, 3).normalized()};
  SkeletonBuilder b("quarter_turns");
  b.AddLink("l0");
  std::vector<Eigen::Isometry3d> origins;
  for (size_t i = 0; i < rpy.size(); ++i) {
    JointSpec j;
    j.name = "j" + std::to_string(i);
    j.type = JointType::kRevolute;
    j.parent_link = "l" + std::to_string(i);
    j.child_link = "l" + std::to_string(i + 1);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(0.1 * i, -0.05, 0.2);
    X.linear() = (Eigen::AngleAxisd(rpy[i].z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(rpy[i].y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(rpy[i].x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    j.X_PJ = X;
    j.axis = axes[i % axes.size()];
    j.lower = -3.0;
    j.upper = 3.0;
    origins.push_back(X);
    b.AddLink(j.child_link);
    b.AddJoint(j);
  }
  const Skeleton sk = b.Build();
  Kinematics kin(sk);
  const FrameId tip = sk.GetFrame("l" + std::to_string(rpy.size()));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(sk.num_dofs());
    for (int i = 0; i < q.size(); ++i) q[i] = u(rng);
    kin.Update(q);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (size_t i = 0; i < origins.size(); ++i) {
      X = X * origins[i];
      X.linear() = X.linear() * Eigen::AngleAxisd(q[sk.GetDof("j" + std::to_string(i))],
                                                  axes[i % axes.size()])
                                    .toRotationMatrix();
    }
    EXPECT_LT((kin.FramePosition(tip) - X.translation()).norm(), 1e-14) << "trial " << trial;
    EXPECT_LT((kin.FrameRotation(tip) - X.linear()).cwiseAbs().maxCoeff(), 1e-14)
        << "trial " << trial;
  }
}

TEST(Kinematics, MimicFollowerMovesWithLeader) {
  const Skeleton sk = testing::MixedJointSkeleton();
  const JointInfo& j = sk.joint(sk.GetJoint("grip_mimic"));
  ASSERT_TRUE(j.mimic_leader.has_value());
  EXPECT_EQ(j.num_dofs, 0);
  EXPECT_FALSE(sk.FindDof("grip_mimic").has_value());
  Kinematics kin(sk);
  Eigen::VectorXd q = sk.ZeroConfiguration();
  kin.Update(q);
  const Eigen::Vector3d a0 = kin.FramePosition(sk.GetFrame("finger_b"));
  q[sk.GetDof("grip")] = 0.02;
  kin.Update(q);
  const Eigen::Vector3d a1 = kin.FramePosition(sk.GetFrame("finger_b"));
  EXPECT_NEAR((a1 - a0).norm(), 1.5 * 0.02, 1e-12);
}

TEST(Kinematics, FloatingBaseAndBallNamesAndSizes) {
  const Skeleton sk = testing::MixedJointSkeleton();
  // 6 floating + slide + spin + 3 ball + elbow + grip = 13.
  EXPECT_EQ(sk.num_dofs(), 13);
  EXPECT_TRUE(sk.FindDof("root_x").has_value());
  EXPECT_TRUE(sk.FindDof("shoulder_Zrotation").has_value());
  EXPECT_TRUE(std::isinf(sk.lower_limits()[sk.GetDof("spin")]));
}

TEST(Kinematics, AtlasTreeHasThirtySixDofsAndSubtreeMass) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  const Skeleton sk = testing::LoadModel("atlas/atlas_minimal_contact.urdf", true);
  EXPECT_EQ(sk.num_dofs(), 36);
  EXPECT_GT(sk.TotalMass(), 100.0);
  EXPECT_LT(sk.SubtreeMass(sk.GetFrame("l_uglut")), sk.TotalMass());
  EXPECT_EQ(sk.DofsBetween(sk.GetFrame("pelvis"), sk.GetFrame("l_hand")).size(), 10u);
}

// SetHeldDofs: the segments placed by held DOF alone are recomputed only when those values
// change; every pose and Jacobian is still, bit for bit, a fresh Kinematics' at the same q,
// whether the held values stayed, changed, or a non-held DOF moved; also with the passes
// restricted to some frames, and after the held set is cleared.
void ExpectSameAsFresh(const Skeleton& sk, const Kinematics& kin, const std::vector<FrameId>& frames,
                       const std::string& what) {
  Kinematics fresh(sk);
  fresh.Update(kin.q());
  auto same = [](const double* a, const double* b, size_t n) {
    return std::memcmp(a, b, n * sizeof(double)) == 0;
  };
  for (const FrameId f : frames) {
    const Eigen::Isometry3d X = kin.FramePose(f), Y = fresh.FramePose(f);
    EXPECT_TRUE(same(X.matrix().data(), Y.matrix().data(), 16)) << what << ", " << sk.frame(f).name;
    Eigen::MatrixXd J, K;
    kin.FrameJacobian(f, &J);
    fresh.FrameJacobian(f, &K);
    EXPECT_TRUE(same(J.data(), K.data(), static_cast<size_t>(J.size())))
        << what << ", " << sk.frame(f).name;
  }
}

void CheckHeldDofs(const Skeleton& sk, const std::vector<int>& held, std::vector<FrameId> frames,
                   bool restrict) {
  std::mt19937_64 rng(41);
  Kinematics kin(sk);
  if (restrict) kin.SetActiveFrames(frames);
  kin.SetHeldDofs(held);
  Eigen::VectorXd q = testing::RandomConfiguration(sk, rng);
  for (int step = 0; step < 12; ++step) {
    const Eigen::VectorXd r = testing::RandomConfiguration(sk, rng);
    const bool change_held = step % 4 == 3;
    for (int d = 0; d < sk.num_dofs(); ++d) {
      const bool is_held = std::find(held.begin(), held.end(), d) != held.end();
      if (!is_held || change_held) q[d] = r[d];
    }
    kin.Update(q);
    ExpectSameAsFresh(sk, kin, frames,
                      "step " + std::to_string(step) + (change_held ? " (held changed)" : ""));
  }
  kin.SetHeldDofs({});
  kin.Update(testing::RandomConfiguration(sk, rng));
  ExpectSameAsFresh(sk, kin, frames, "held set cleared");
}

TEST(Kinematics, HeldDofsGiveTheSameBitsAsAFreshPass) {
  const Skeleton sk = testing::MixedJointSkeleton();
  std::vector<FrameId> frames;
  for (int f = 0; f < sk.num_frames(); ++f) frames.push_back(FrameId{f});
  // The floating base: the DOF between the tree's root frame and the link it carries.
  const std::vector<int> base = sk.DofsBetween(FrameId{0}, sk.GetFrame("base"));
  ASSERT_EQ(base.size(), 6u);
  CheckHeldDofs(sk, base, frames, false);
  std::vector<int> more = base;
  more.push_back(sk.GetDof("slide"));
  CheckHeldDofs(sk, more, frames, false);
  CheckHeldDofs(sk, {sk.GetDof("elbow")}, frames, false);  // holds no segment alone
  CheckHeldDofs(sk, more, {frames.back()}, true);
}

TEST(Kinematics, HeldFloatingBaseOnAtlasGivesTheSameBits) {
  IKOPT_SKIP_WITHOUT_MODELS("atlas/atlas_minimal_contact.urdf");
  const Skeleton sk = testing::LoadModel("atlas/atlas_minimal_contact.urdf", true);
  std::vector<int> base;
  const std::vector<int> chain = sk.DofsBetween(sk.GetFrame("pelvis"), sk.GetFrame("l_hand"));
  for (int d = 0; d < sk.num_dofs(); ++d) {
    if (std::find(chain.begin(), chain.end(), d) == chain.end()) base.push_back(d);
  }
  CheckHeldDofs(sk, base, {sk.GetFrame("l_hand"), sk.GetFrame("head")}, false);
  CheckHeldDofs(sk, base, {sk.GetFrame("l_hand")}, true);
}

}  // namespace
}  // namespace ikopt
