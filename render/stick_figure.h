// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Stick-figure renders of skeleton poses as SVG (via render/svg.h): a strip of columns (one per
// frame or case), each with a front and a side orthographic view; in each view any number of
// poses overlaid (e.g. "before" grey and "after" blue), goal markers and support polygons.
//
// Projection (orthographic, world frame W, m): with û the unit up axis and f̂ the figure's
// forward axis (made orthogonal to û),
//   front view: screen right = û × f̂, screen up = û   (looking at the figure's face)
//   side view:  screen right = f̂,     screen up = û   (the figure faces right)
// One scale (pixels per metre) for every panel of the strip, so sizes compare, fitted to the
// poses and polygons (not the markers: a far target would shrink the figure; targets outside a
// panel are drawn on its border, labelled "(off panel)"); each column is centred on its own
// poses horizontally, and all panels share the ground line (the lowest point drawn). BVH figures: û
// = +y, f̂ = +z (the defaults); URDF robots: û = +z, f̂ = +x.
//
// What is drawn, with CSS classes so tests and style sheets can find them:
//   a bone    <line class="bone <pose class>">: from a joint's parent link origin to its child
//             link origin, and from a link origin to each user frame (End Site) on it, when the
//             two are more than 1e-6 m apart; floating joints (the root's motion) are not bones.
//   a marker  <circle class="marker">, with its label as text;
//   a polygon <polygon class="support">;
//   a guide   <line class="guide"> (dashed red).
// Guides count for the fit like the poses do.
// StickFigureBones() lists exactly the bones RenderStickFigures draws for a pose.
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "common/expected.h"
#include "skeleton/skeleton.h"

namespace ikopt {

/// One pose to draw.
struct StickFigurePose {
  Eigen::VectorXd q;                ///< configuration (num_dofs)
  std::string css_class = "after";  ///< added to every bone's class ("before", "after", ...)
  std::string color = "#1f77b4";
  double stroke_width = 2.0;  ///< px
  double opacity = 1.0;
  std::string dash;  ///< stroke-dasharray, empty = solid
};

/// A point to mark (a goal's target), world frame, m.
struct StickFigureMarker {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  std::string label;
  std::string color = "#d62728";
  bool filled = false;  ///< a small filled dot (e.g. foot locks) instead of a ring
};

/// Bones given as world segments (m): a figure of another skeleton drawn in the same panels
/// (the source figure beside a retargeted robot). Drawn like a pose's bones, class
/// "bone <css_class>", and counted for the fit.
struct StickFigureSegments {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments;
  std::string css_class = "other";
  std::string color = "#7f7f7f";
  double stroke_width = 2.0;  ///< px
  double opacity = 1.0;
  std::string dash;
};

/// One column of the strip.
struct StickFigureColumn {
  std::string title;
  std::vector<StickFigurePose> poses;
  std::vector<StickFigureSegments> figures;  ///< other skeletons' bones, world segments
  std::vector<StickFigureMarker> markers;
  std::vector<std::vector<Eigen::Vector3d>> polygons;  ///< world points, e.g. support polygons
  /// Guide segments (world points): a table edge, the line a hand must stay on.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> guides;
};

struct StickFigureOptions {
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitY();
  Eigen::Vector3d forward_W = Eigen::Vector3d::UnitZ();
  bool front_view = true;
  bool side_view = true;
  double panel_width = 200.0;   ///< px
  double panel_height = 240.0;  ///< px
  std::string title;            ///< strip title (top); empty: none
  /// Legend entries (colour, text) drawn under the strip; empty: none.
  std::vector<std::pair<std::string, std::string>> legend;
};

/// A bone: the segment between two frames' origins.
struct StickFigureBone {
  FrameId from, to;
};

/// The bones drawn for `skeleton` at configuration q (see the file comment).
std::vector<StickFigureBone> StickFigureBones(const Skeleton& skeleton, const Eigen::VectorXd& q);

/// The SVG document of the strip. Throws std::invalid_argument naming the field on an empty
/// strip ("columns"), a pose of the wrong size or not finite ("columns[i].poses[k].q"), up and
/// forward parallel or zero ("forward_W"), or non-positive panel sizes.
std::string RenderStickFigures(const Skeleton& skeleton,
                               const std::vector<StickFigureColumn>& columns,
                               const StickFigureOptions& options = {});

}  // namespace ikopt
