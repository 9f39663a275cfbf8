// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The scene of the 3D viewer (`ikopt view`, `ikopt serve`; docs/viewer.md): what the page's
// JavaScript (viewer/src/) draws, as one JSON document built here from domain types. The C++
// side computes every pose (forward kinematics); the page only draws.
//
//   {"format": "ikopt-scene", "version": 1, "title": ..., "subtitle": ..., "up": "z" | "y",
//    "frame_time": s, "figures": [FIGURE...], "markers": [MARKER...], "live": {...} | absent}
//   FIGURE: {"name", "label", "color", "shape_color", "style": "solid" | "ghost",
//            "bone_radius": m, "axes_length": m,
//            "nodes": [{"name", "shapes": [SHAPE...]}...]   one per frame of the Skeleton
//            "bones": [[a, b]...]                          node indices: a capsule a -> b
//            "poses": base64 float32 [frame][node][px py pz qx qy qz qw]}  (model world, m)
//   SHAPE: {"type": "sphere" | "box" | "cylinder" | "capsule" | "mesh", "pose": [7 numbers in
//           the node frame], "radius", "size" (full edges), "length" (full; capsule: core),
//           "vertices": base64 float32 xyz, "indices": base64 uint32 triangles}
//   MARKER: {"type": "target", "name", "position", "quaternion" (xyzw, optional),
//            "draggable"} | {"type": "line", "points": [[x,y,z], [x,y,z]]} |
//           {"type": "plane", "normal", "offset"} | {"type": "polygon", "points" |
//            "per_frame": [[[x,y,z]...] | null, ...]} | {"type": "obstacle", "name", "shape"};
//           any marker may carry "frames": [first, last | null] (shown only within)
//
// Thread-safety: plain functions on const inputs.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "character/motion_edit_spec.h"
#include "skeleton/skeleton.h"
#include "solver/problem.h"

namespace ikopt::cli {

/// How a figure looks.
struct FigureStyle {
  std::string name = "robot";   ///< id (the page's toggles and tests use it)
  std::string label = "robot";  ///< shown on the page
  std::string color = "#1f77b4";
  std::string shape_color = "#c7ccd6";
  bool ghost = false;          ///< translucent grey (the source of an edit)
  double bone_radius = 0.012;  ///< m
};

/// The pose of every frame of `skeleton` for each configuration qs[t], premultiplied by
/// X_WR[t] (the pose of the skeleton's root in the world; empty = identity for every frame).
/// Result: one row per frame, 7 numbers per skeleton frame (p, quaternion xyzw).
std::vector<std::vector<float>> FramePoses(const Skeleton& skeleton,
                                           const std::vector<Eigen::VectorXd>& qs,
                                           const std::vector<Eigen::Isometry3d>& X_WR = {});

/// A FIGURE of the scene: the nodes (every frame of the skeleton), bones between a joint's parent
/// and child frames and from a link to its user frames (none for joints with a translation DOF:
/// the floating root of a clip), the SHAPE arrays of `shapes` by link name (may be null;
/// tools/view_geometry.h) and the poses.
nlohmann::json FigureJson(const Skeleton& skeleton,
                          const std::map<std::string, nlohmann::json>* shapes,
                          const std::vector<std::vector<float>>& poses, const FigureStyle& style);

/// The markers of a goal file's problem: position / pose / aim targets (draggable when
/// `draggable`: `ikopt serve`), planes, collision obstacles (one attached to a link placed at
/// configuration `q`). Terms of other types (line, half space, distance, ...) draw nothing yet.
nlohmann::json ProblemMarkersJson(const Problem& problem, const Eigen::VectorXd& q, bool draggable);

/// The markers of an animate goal file on a clip's skeleton: position and aim targets (with their
/// frame windows) and, for a balance goal, the support polygon per frame (the convex hull of the
/// feet points at each frame of `qs`, within the goal's window).
nlohmann::json AnimationMarkersJson(const AnimationSpec& spec, const Skeleton& skeleton,
                                    const std::vector<Eigen::VectorXd>& qs);

/// 7 numbers per frame of the skeleton at configuration q (what POST /solve answers).
std::vector<float> PosesAt(const Skeleton& skeleton, const Eigen::VectorXd& q);

/// The whole page: the embedded viewer bundle (tools/view_bundle.h) and the scene JSON inside
/// one HTML document. Precondition: ViewerBundleAvailable().
std::string ViewerPageHtml(const nlohmann::json& scene);

/// Base64 of raw bytes (the scene's binary arrays).
std::string Base64(const void* data, std::size_t size);

}  // namespace ikopt::cli
