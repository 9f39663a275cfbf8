// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Pieces of `ikopt view` that `ikopt serve` reuses (tools/view_command.cc).
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "collision/allowed_pairs.h"
#include "collision/collision_model.h"
#include "skeleton/skeleton.h"
#include "tools/cli_support.h"
#include "tools/view_geometry.h"

namespace ikopt::cli {

/// A robot as the viewer draws it: its skeleton, the shapes of its links (tools/view_geometry.h)
/// and, when a goal file needs it, its collision model.
struct ViewModel {
  const Skeleton* skeleton = nullptr;  ///< not owned
  LinkGeometryJson geometry;
  std::shared_ptr<const CollisionModel> collision;  ///< null unless LoadViewModel was asked
  AllowedCollisionMatrix allowed;                   ///< with `collision`
  std::string label;
};

/// Loads the drawn geometry of the model (missing meshes: one warning line on stderr, those
/// links drawn as bones) and, if `with_collision`, its collision model (for a goal file with a
/// "collision" goal). Throws CommandError.
ViewModel LoadViewModel(const ModelOptions& model, const Skeleton& skeleton,
                        const std::vector<std::string>& package_paths, bool with_collision);

/// True if the goal file's text names the "collision" goal type (then its reader needs the
/// collision model).
bool GoalFileNeedsCollision(const std::string& path);

/// The scene's top-level fields (tools/view_scene.h), no figure or marker yet.
nlohmann::json SceneHeader(const std::string& title, const std::string& up, double frame_time);

/// The FIGURE of a robot with the given poses (tools/view_scene.h FramePoses).
nlohmann::json RobotFigure(const ViewModel& view, const std::vector<std::vector<float>>& poses);

}  // namespace ikopt::cli
