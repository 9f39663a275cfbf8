// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Pieces of `ikopt view` that `ikopt serve` reuses (tools/view_command.cc).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "collision/collision_model.h"
#include "skeleton/skeleton.h"
#include "tools/cli_support.h"

namespace ikopt::cli {

/// A robot as the viewer draws it: its skeleton and collision geometry (may be empty).
struct ViewModel {
  const Skeleton* skeleton = nullptr;  ///< not owned
  std::shared_ptr<const CollisionModel> collision;
  std::string label;
};

/// Loads the collision geometry of the model (missing meshes: a warning, that link drawn as
/// bones). Throws CommandError.
ViewModel LoadViewModel(const ModelOptions& model, const Skeleton& skeleton,
                        const std::vector<std::string>& package_paths);

/// The scene's top-level fields (tools/view_scene.h), no figure or marker yet.
nlohmann::json SceneHeader(const std::string& title, const std::string& up, double frame_time);

/// The FIGURE of a robot with the given poses (tools/view_scene.h FramePoses).
nlohmann::json RobotFigure(const ViewModel& view, const std::vector<std::vector<float>>& poses);

}  // namespace ikopt::cli
