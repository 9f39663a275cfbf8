// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Shared test helpers: model fixtures from tests/data, seeded random configurations, central
// finite differences, and an Orocos KDL chain built from the same URDF (reference FK).
#pragma once

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <random>
#include <string>
#include <vector>

#include "skeleton/kinematics.h"
#include "skeleton/skeleton.h"

namespace ikopt::testing {

/// Absolute path of a file in tests/data.
std::string DataPath(const std::string& relative);

/// The real models shipped in tests/data (copied from ../shared/models).
struct ModelFile {
  std::string name;   // "panda"
  std::string path;   // tests/data/panda/panda.urdf
  bool floating_base;  // Atlas: implicit floating base
};
std::vector<ModelFile> RealModels();

/// Loads a URDF from tests/data (fails the test with the loader's message on error).
Skeleton LoadModel(const std::string& relative_path, bool floating_base = false);

/// Uniform random configuration within the limits; DOF with an infinite bound draw from
/// [-pi, pi] (rotation) or [-1, 1] m (translation).
Eigen::VectorXd RandomConfiguration(const Skeleton& sk, std::mt19937_64& rng);

/// Central finite difference of f: R^n -> R^m at q, step h.
Eigen::MatrixXd NumericJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                const Eigen::VectorXd& q, double h = 1e-6);

/// Largest |A - B| relative to max(1, |B|_max).
double RelativeError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

/// A KDL chain from `base` to `tip` of the URDF at `path`, built directly from urdfdom (not
/// through ikopt), with the movable joint names in chain order.
struct KdlChain {
  KDL::Chain chain;
  std::vector<std::string> joint_names;
};
KdlChain MakeKdlChain(const std::string& urdf_path, const std::string& base,
                      const std::string& tip);

/// Test skeletons with every joint type: prismatic, continuous, Euler ball, floating root, mimic,
/// user frame "tool" and masses on every link.
Skeleton MixedJointSkeleton();

}  // namespace ikopt::testing
