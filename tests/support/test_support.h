// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Shared test helpers: the real models from the shared models folder (IKOPT_MODELS_DIR) and the
// skip when they are absent, seeded random configurations, central finite differences, and an
// Orocos KDL chain built from the same URDF (reference FK).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <initializer_list>
#include <kdl/chain.hpp>
#include <random>
#include <string>
#include <vector>

#include "skeleton/kinematics.h"
#include "skeleton/skeleton.h"

namespace ikopt::testing {

/// Absolute path of a file in tests/data: inputs the project wrote itself (fuzz regressions,
/// hand-made files).
std::string DataPath(const std::string& relative);

/// Absolute path of a file in the shared models folder: the CMake cache variable
/// IKOPT_MODELS_DIR, by default ../shared/models beside the source tree. These models were not
/// written by this project and are not in the repository; a test that needs one starts with
/// IKOPT_SKIP_WITHOUT_MODELS.
std::string ModelPath(const std::string& relative);

/// Empty if every named file exists in the models folder; otherwise the reason to skip,
/// "models not found: <absolute path> (set IKOPT_MODELS_DIR)", naming the first missing file.
std::string MissingModels(std::initializer_list<std::string> relative);

/// Skips the current test (GTEST_SKIP: GoogleTest prints "[  SKIPPED ]" with the reason and
/// CTest counts it as skipped) unless every named model file exists, e.g.
/// IKOPT_SKIP_WITHOUT_MODELS("panda/panda.urdf", "atlas/atlas_minimal_contact.urdf").
/// Returns from the enclosing function: use it at the top of a TEST body or of a fixture's
/// SetUp(), never inside a helper whose caller goes on.
#define IKOPT_SKIP_WITHOUT_MODELS(...)                                                        \
  do {                                                                                        \
    const std::string ikopt_missing_models_ = ::ikopt::testing::MissingModels({__VA_ARGS__}); \
    if (!ikopt_missing_models_.empty()) GTEST_SKIP() << ikopt_missing_models_;                \
  } while (false)

/// The real models of the shared models folder that the multi-model tests iterate over.
struct ModelFile {
  std::string name;    // "panda"
  std::string file;    // "panda/panda.urdf", relative to the models folder
  std::string path;    // ModelPath(file)
  bool floating_base;  // Atlas: implicit floating base
};
std::vector<ModelFile> RealModels();

/// Loads a URDF from the models folder; throws std::runtime_error with the loader's message on
/// error (a missing file too: skip first with IKOPT_SKIP_WITHOUT_MODELS).
Skeleton LoadModel(const std::string& relative_path, bool floating_base = false);

/// For fixture members built before SetUp() runs: LoadModel(), or an empty one-link skeleton
/// named "missing model" if the file is absent. The fixture's SetUp() must then skip with
/// IKOPT_SKIP_WITHOUT_MODELS before anything looks a frame up (a frame lookup on the stand-in
/// throws, which fails the test).
Skeleton LoadModelOrEmpty(const std::string& relative_path, bool floating_base = false);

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
