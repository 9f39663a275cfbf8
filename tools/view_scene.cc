// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "tools/view_scene.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "character/support_polygon.h"
#include "objectives/aim_goal.h"
#include "objectives/banded_goal.h"
#include "objectives/collision_goal.h"
#include "objectives/plane_goal.h"
#include "objectives/pose_goal.h"
#include "objectives/position_goal.h"
#include "skeleton/kinematics.h"
#include "tools/view_bundle.h"

namespace ikopt::cli {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json Pose7(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  const Eigen::Vector3d p = X.translation();
  return json::array({p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()});
}

void AppendPose(const Eigen::Isometry3d& X, std::vector<float>* out) {
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  const Eigen::Vector3d p = X.translation();
  for (double v : {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w()}) {
    out->push_back(static_cast<float>(v));
  }
}

template <typename T>
std::string Base64Of(const std::vector<T>& v) {
  return Base64(v.data(), v.size() * sizeof(T));
}

// A shape in its node's frame; nullopt-like empty json for half spaces (not on links).
json ShapeJson(const Shape& s, const Eigen::Isometry3d& X_LS) {
  json j;
  j["pose"] = Pose7(X_LS);
  switch (s.type()) {
    case ShapeType::kSphere:
      j["type"] = "sphere";
      j["radius"] = s.radius();
      break;
    case ShapeType::kBox:
      j["type"] = "box";
      j["size"] = Vec(2.0 * s.half_extents());
      break;
    case ShapeType::kCylinder:
      j["type"] = "cylinder";
      j["radius"] = s.radius();
      j["length"] = 2.0 * s.half_length();
      break;
    case ShapeType::kCapsule:
      j["type"] = "capsule";
      j["radius"] = s.radius();
      j["length"] = 2.0 * s.half_length();
      break;
    case ShapeType::kConvex: {
      const ConvexHullData* h = s.hull();
      std::vector<float> vertices;
      std::vector<std::uint32_t> indices;
      for (const Eigen::Vector3d& v : h->vertices) {
        for (int k = 0; k < 3; ++k) vertices.push_back(static_cast<float>(v[k]));
      }
      for (const auto& f : h->faces) {
        for (int k = 0; k < 3; ++k) indices.push_back(static_cast<std::uint32_t>(f[k]));
      }
      j["type"] = "mesh";
      j["vertices"] = Base64Of(vertices);
      j["indices"] = Base64Of(indices);
      break;
    }
    case ShapeType::kHalfSpace:
      j["type"] = "half_space";
      j["normal"] = Vec(X_LS.linear().col(2));
      j["point"] = Vec(X_LS.translation());
      break;
  }
  return j;
}

// The objective under a tolerance band (objectives/banded_goal.h), if any.
const Objective* Unwrapped(const Objective* o) {
  while (const auto* banded = dynamic_cast<const BandedGoal*>(o)) o = banded->inner().get();
  return o;
}

}  // namespace

std::string Base64(const void* data, std::size_t size) {
  static const char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const std::uint32_t v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < size) {
    std::uint32_t v = b[i] << 16;
    if (i + 1 < size) v |= b[i + 1] << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::vector<float> PosesAt(const Skeleton& skeleton, const Eigen::VectorXd& q) {
  Kinematics kin(skeleton);
  kin.Update(q);
  std::vector<float> row;
  row.reserve(7 * skeleton.num_frames());
  for (int f = 0; f < skeleton.num_frames(); ++f) AppendPose(kin.FramePose(FrameId{f}), &row);
  return row;
}

std::vector<std::vector<float>> FramePoses(const Skeleton& skeleton,
                                           const std::vector<Eigen::VectorXd>& qs,
                                           const std::vector<Eigen::Isometry3d>& X_WR) {
  Kinematics kin(skeleton);
  std::vector<std::vector<float>> rows;
  rows.reserve(qs.size());
  for (std::size_t t = 0; t < qs.size(); ++t) {
    kin.Update(qs[t]);
    const Eigen::Isometry3d X = t < X_WR.size() ? X_WR[t] : Eigen::Isometry3d::Identity();
    std::vector<float> row;
    row.reserve(7 * skeleton.num_frames());
    for (int f = 0; f < skeleton.num_frames(); ++f) AppendPose(X * kin.FramePose(FrameId{f}), &row);
    rows.push_back(std::move(row));
  }
  return rows;
}

json FigureJson(const Skeleton& skeleton, const std::map<std::string, json>* link_shapes,
                const std::vector<std::vector<float>>& poses, const FigureStyle& style) {
  json fig;
  fig["name"] = style.name;
  fig["label"] = style.label;
  fig["color"] = style.ghost ? "#8f8f8f" : style.color;
  fig["shape_color"] = style.ghost ? "#b0b0b0" : style.shape_color;
  fig["style"] = style.ghost ? "ghost" : "solid";
  fig["bone_radius"] = style.bone_radius;
  fig["axes_length"] = std::max(0.05, 6.0 * style.bone_radius);
  json nodes = json::array();
  for (int f = 0; f < skeleton.num_frames(); ++f) {
    json node;
    node["name"] = skeleton.frame(FrameId{f}).name;
    json shapes = json::array();
    const FrameInfo& info = skeleton.frame(FrameId{f});
    if (link_shapes && info.parent_link.value == f) {
      auto it = link_shapes->find(info.name);
      if (it != link_shapes->end()) shapes = it->second;
    }
    node["shapes"] = std::move(shapes);
    nodes.push_back(std::move(node));
  }
  fig["nodes"] = std::move(nodes);
  json bones = json::array();
  for (int j = 0; j < skeleton.num_joints(); ++j) {
    const JointInfo& joint = skeleton.joint(JointId{j});
    bool translates = false;
    for (int k = 0; k < joint.num_dofs; ++k) {
      translates = translates || skeleton.dof_is_translation(joint.first_dof + k);
    }
    if (translates) continue;  // a floating root: no bone from the world to the figure
    bones.push_back(json::array({joint.parent_frame.value, joint.child_frame.value}));
  }
  for (int f = 0; f < skeleton.num_frames(); ++f) {
    const FrameInfo& frame = skeleton.frame(FrameId{f});
    if (frame.parent_link.value != f) {
      bones.push_back(json::array({frame.parent_link.value, f}));
    }
  }
  fig["bones"] = std::move(bones);
  std::vector<float> flat;
  for (const auto& row : poses) flat.insert(flat.end(), row.begin(), row.end());
  fig["poses"] = Base64Of(flat);
  return fig;
}

json ProblemMarkersJson(const Problem& problem, const Eigen::VectorXd& q, bool draggable) {
  json markers = json::array();
  Kinematics kin(problem.skeleton());
  if (q.size() == problem.skeleton().num_dofs()) kin.Update(q);
  for (const Term& term : problem.terms()) {
    const Objective* o = Unwrapped(term.objective.get());
    if (const auto* g = dynamic_cast<const PositionGoal*>(o)) {
      markers.push_back({{"type", "target"},
                         {"name", term.name},
                         {"goal", "position"},
                         {"position", Vec(g->target())},
                         {"draggable", draggable}});
    } else if (const auto* g = dynamic_cast<const PoseGoal*>(o)) {
      const Eigen::Quaterniond r(g->target().rotation());
      markers.push_back({{"type", "target"},
                         {"name", term.name},
                         {"goal", "pose"},
                         {"position", Vec(g->target().translation())},
                         {"quaternion", json::array({r.x(), r.y(), r.z(), r.w()})},
                         {"draggable", draggable}});
    } else if (const auto* g = dynamic_cast<const AimGoal*>(o)) {
      markers.push_back({{"type", "target"},
                         {"name", term.name},
                         {"goal", "aim"},
                         {"position", Vec(g->target())},
                         {"draggable", draggable},
                         {"color", "#ff7f0e"}});
    } else if (const auto* g = dynamic_cast<const PlaneGoal*>(o)) {
      markers.push_back({{"type", "plane"},
                         {"name", term.name},
                         {"normal", Vec(g->normal())},
                         {"offset", g->offset()},
                         {"color", "#2ca02c"}});
    } else if (const auto* g = dynamic_cast<const CollisionGoal*>(o)) {
      for (std::size_t k = 0; k < g->options().obstacles.size(); ++k) {
        const CollisionObstacle& ob = g->options().obstacles[k];
        // World obstacles as given; one attached to a link moves with it (drawn at q).
        const Eigen::Isometry3d X_WS = ob.link ? kin.FramePose(*ob.link) * ob.X_PS : ob.X_PS;
        markers.push_back(
            {{"type", "obstacle"}, {"name", ob.name}, {"shape", ShapeJson(ob.shape, X_WS)}});
      }
    }
  }
  return markers;
}

json AnimationMarkersJson(const AnimationSpec& spec, const Skeleton& skeleton,
                          const std::vector<Eigen::VectorXd>& qs) {
  json markers = json::array();
  auto window = [](const AnimationGoal& g) {
    return json::array({g.first_frame, g.last_frame == std::numeric_limits<int>::max()
                                           ? json(nullptr)
                                           : json(g.last_frame)});
  };
  Kinematics kin(skeleton);
  for (const AnimationGoal& g : spec.goals) {
    if ((g.kind == AnimationGoal::Kind::kPosition && g.target) ||
        g.kind == AnimationGoal::Kind::kAim) {
      const Eigen::Vector3d target = g.target ? *g.target : Eigen::Vector3d::Zero();
      markers.push_back({{"type", "target"},
                         {"name", g.name},
                         {"goal", AnimationGoalKindName(g.kind)},
                         {"position", Vec(target)},
                         {"frames", window(g)},
                         {"draggable", false},
                         {"color", g.kind == AnimationGoal::Kind::kAim ? "#ff7f0e" : "#d62728"}});
    } else if (g.kind == AnimationGoal::Kind::kBalance) {
      json per_frame = json::array();
      for (std::size_t t = 0; t < qs.size(); ++t) {
        const int frame = static_cast<int>(t);
        if (frame < g.first_frame || frame > g.last_frame) {
          per_frame.push_back(nullptr);
          continue;
        }
        kin.Update(qs[t]);
        std::vector<Footprint> feet;
        for (const BalanceFoot& foot : g.feet) {
          Footprint fp;
          fp.half_width = foot.half_width;
          for (const std::string& name : foot.frames) {
            if (auto id = skeleton.FindFrame(name)) fp.p_W.push_back(kin.FramePosition(*id));
          }
          if (!fp.p_W.empty()) feet.push_back(std::move(fp));
        }
        json pts = json::array();
        for (const Eigen::Vector3d& p : FootprintSupportPolygon(feet, spec.up.normalized())) {
          pts.push_back(Vec(p));
        }
        per_frame.push_back(pts.empty() ? json(nullptr) : pts);
      }
      markers.push_back({{"type", "polygon"},
                         {"name", g.name + " support polygon"},
                         {"per_frame", std::move(per_frame)},
                         {"color", "#9467bd"}});
    }
  }
  return markers;
}

std::string ViewerPageHtml(const json& scene) {
  // "</" inside a <script> element would end it: JSON allows "\/" for "/".
  std::string data = scene.dump();
  std::string escaped;
  escaped.reserve(data.size() + 64);
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i] == '<' && i + 1 < data.size() && data[i + 1] == '/') {
      escaped += "<\\/";
      ++i;
    } else {
      escaped += data[i];
    }
  }
  std::string title = scene.value("title", std::string("ikopt view"));
  std::string safe_title;
  for (char c : title) {
    if (c == '<')
      safe_title += "&lt;";
    else if (c == '&')
      safe_title += "&amp;";
    else
      safe_title += c;
  }
  std::string page;
  page.reserve(escaped.size() + ViewerBundleSize() + 512);
  page += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  page += "<title>" + safe_title + "</title>\n</head>\n<body>\n";
  page += "<script id=\"ikopt-scene\" type=\"application/json\">";
  page += escaped;
  page += "</script>\n<script>\n";
  page.append(ViewerBundle(), ViewerBundleSize());
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace ikopt::cli
