// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

#include "io/urdf_loader.h"

namespace ikopt::testing {

std::string DataPath(const std::string& relative) {
  return std::string(IKOPT_TEST_DATA_DIR) + "/" + relative;
}

std::string ModelPath(const std::string& relative) {
  return std::string(IKOPT_MODELS_DIR) + "/" + relative;
}

std::string MissingModels(std::initializer_list<std::string> relative) {
  for (const std::string& r : relative) {
    const std::string path = ModelPath(r);
    if (!std::filesystem::is_regular_file(path)) {
      return "models not found: " + path + " (set IKOPT_MODELS_DIR)";
    }
  }
  return "";
}

std::vector<ModelFile> RealModels() {
  std::vector<ModelFile> models = {{"panda", "panda/panda.urdf", "", false},
                                   {"ur5e", "ur5e/ur5e.urdf", "", false},
                                   {"iiwa14", "iiwa14/iiwa14_no_collision.urdf", "", false},
                                   {"atlas", "atlas/atlas_minimal_contact.urdf", "", true}};
  for (ModelFile& m : models) m.path = ModelPath(m.file);
  return models;
}

Skeleton LoadModel(const std::string& relative_path, bool floating_base) {
  UrdfOptions opt;
  opt.floating_base = floating_base;
  auto sk = LoadUrdfFile(ModelPath(relative_path), opt);
  if (!sk.ok()) throw std::runtime_error(sk.error());
  return std::move(sk).value();
}

Skeleton LoadModelOrEmpty(const std::string& relative_path, bool floating_base) {
  if (!MissingModels({relative_path}).empty()) {
    return SkeletonBuilder("missing model").AddLink("missing").Build();
  }
  return LoadModel(relative_path, floating_base);
}

Eigen::VectorXd RandomConfiguration(const Skeleton& sk, std::mt19937_64& rng) {
  Eigen::VectorXd q(sk.num_dofs());
  for (int i = 0; i < sk.num_dofs(); ++i) {
    double lo = sk.lower_limits()[i], hi = sk.upper_limits()[i];
    const double span = sk.dof_is_translation(i) ? 1.0 : M_PI;
    if (!std::isfinite(lo)) lo = -span;
    if (!std::isfinite(hi)) hi = span;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

Eigen::MatrixXd NumericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& q, double h) {
  const Eigen::VectorXd f0 = f(q);
  Eigen::MatrixXd J(f0.size(), q.size());
  for (int j = 0; j < q.size(); ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    J.col(j) = (f(qp) - f(qm)) / (2.0 * h);
  }
  return J;
}

double RelativeError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  if (A.rows() != B.rows() || A.cols() != B.cols()) return INFINITY;
  if (A.size() == 0) return 0.0;
  return (A - B).cwiseAbs().maxCoeff() / std::max(1.0, B.cwiseAbs().maxCoeff());
}

namespace {

KDL::Frame ToKdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

}  // namespace

KdlChain MakeKdlChain(const std::string& urdf_path, const std::string& base,
                      const std::string& tip) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf_path);
  if (!model) throw std::runtime_error("KDL chain: cannot parse " + urdf_path);
  // Walk up from the tip to the base collecting joints.
  std::vector<urdf::JointConstSharedPtr> joints;
  urdf::LinkConstSharedPtr link = model->getLink(tip);
  if (!link) throw std::runtime_error("KDL chain: no link " + tip);
  while (link->name != base) {
    if (!link->parent_joint) throw std::runtime_error("KDL chain: " + base + " not above " + tip);
    joints.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
  }
  KdlChain out;
  for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
    const urdf::Joint& j = **it;
    const KDL::Frame X_PJ = ToKdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
    KDL::Joint kj;
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        kj = KDL::Joint(j.name, X_PJ.p, X_PJ.M * axis, KDL::Joint::RotAxis);
        out.joint_names.push_back(j.name);
        break;
      case urdf::Joint::PRISMATIC:
        kj = KDL::Joint(j.name, X_PJ.p, X_PJ.M * axis, KDL::Joint::TransAxis);
        out.joint_names.push_back(j.name);
        break;
      default:
        kj = KDL::Joint(j.name, KDL::Joint::None);
        break;
    }
    out.chain.addSegment(KDL::Segment(j.child_link_name, kj, X_PJ));
  }
  return out;
}

Skeleton MixedJointSkeleton() {
  SkeletonBuilder b("mixed");
  auto mass = [](double m, double x, double y, double z) {
    Inertial in;
    in.mass = m;
    in.p_LC = Eigen::Vector3d(x, y, z);
    return in;
  };
  b.AddLink("base", mass(2.0, 0.0, 0.0, 0.1));
  b.AddLink("slider", mass(1.0, 0.1, 0.0, 0.0));
  b.AddLink("wheel", mass(0.5, 0.0, 0.05, 0.0));
  b.AddLink("ball", mass(0.8, 0.0, 0.0, 0.2));
  b.AddLink("arm", mass(0.6, 0.2, 0.0, 0.0));
  b.AddLink("finger_a", mass(0.1, 0.02, 0.0, 0.0));
  b.AddLink("finger_b", mass(0.1, -0.02, 0.0, 0.0));
  b.AddLink("branch", mass(0.3, 0.0, 0.1, 0.0));
  auto origin = [](double x, double y, double z, double r, double p, double yaw) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    X.translation() = Eigen::Vector3d(x, y, z);
    return X;
  };
  JointSpec j;
  j = {};
  j.name = "slide";
  j.type = JointType::kPrismatic;
  j.parent_link = "base";
  j.child_link = "slider";
  j.X_PJ = origin(0.1, 0.0, 0.2, 0.1, 0.0, 0.3);
  j.axis = Eigen::Vector3d(1, 1, 0);
  j.lower = -0.5;
  j.upper = 0.5;
  b.AddJoint(j);
  j = {};
  j.name = "spin";
  j.type = JointType::kContinuous;
  j.parent_link = "slider";
  j.child_link = "wheel";
  j.X_PJ = origin(0.0, 0.2, 0.0, 0.0, 0.4, 0.0);
  j.axis = Eigen::Vector3d(0.2, 0.3, 1.0);
  b.AddJoint(j);
  j = {};
  j.name = "shoulder";
  j.type = JointType::kBall;
  j.parent_link = "wheel";
  j.child_link = "ball";
  j.X_PJ = origin(0.0, 0.0, 0.3, 0.0, 0.0, 0.0);
  j.channels = EulerChannels("ZXY");
  b.AddJoint(j);
  j = {};
  j.name = "elbow";
  j.type = JointType::kRevolute;
  j.parent_link = "ball";
  j.child_link = "arm";
  j.X_PJ = origin(0.0, 0.0, 0.4, 0.2, -0.1, 0.5);
  j.axis = Eigen::Vector3d(0, 1, 0);
  j.lower = -2.0;
  j.upper = 2.0;
  b.AddJoint(j);
  j = {};
  j.name = "grip";
  j.type = JointType::kPrismatic;
  j.parent_link = "arm";
  j.child_link = "finger_a";
  j.X_PJ = origin(0.3, 0.0, 0.0, 0.0, 0.0, 0.0);
  j.axis = Eigen::Vector3d(0, 1, 0);
  j.lower = 0.0;
  j.upper = 0.04;
  b.AddJoint(j);
  j = {};
  j.name = "grip_mimic";
  j.type = JointType::kPrismatic;
  j.parent_link = "arm";
  j.child_link = "finger_b";
  j.X_PJ = origin(0.3, 0.0, 0.0, 0.0, 0.0, 0.0);
  j.axis = Eigen::Vector3d(0, -1, 0);
  j.lower = 0.0;
  j.upper = 0.04;
  j.mimic_joint = "grip";
  j.mimic_multiplier = 1.5;
  j.mimic_offset = 0.01;
  b.AddJoint(j);
  j = {};
  j.name = "wrist_mimic";
  j.type = JointType::kRevolute;
  j.parent_link = "ball";
  j.child_link = "branch";
  j.X_PJ = origin(0.1, 0.0, 0.1, 0.0, 0.3, 0.0);
  j.axis = Eigen::Vector3d(1, 0, 0);
  j.lower = -3.0;
  j.upper = 3.0;
  j.mimic_joint = "elbow";
  j.mimic_multiplier = -0.7;
  j.mimic_offset = 0.2;
  b.AddJoint(j);
  b.AddFrame("tool", "arm", origin(0.35, 0.01, -0.02, 0.3, 0.2, 0.1));
  b.AddFloatingBase("root", "world");
  return b.Build();
}

}  // namespace ikopt::testing
