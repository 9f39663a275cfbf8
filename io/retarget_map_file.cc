// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/retarget_map_file.h"

#include <nlohmann/json.hpp>

#include "io/json_document.h"
#include "io/json_fields.h"
#include "io/option_fields.h"

namespace ikopt {
namespace {

using json = nlohmann::json;
using json_fields::Bool;
using json_fields::CheckKeys;
using json_fields::Fail;
using json_fields::Index;
using json_fields::NonNegative;
using json_fields::Number;
using json_fields::Positive;
using json_fields::Required;
using json_fields::RequireObject;
using json_fields::String;
using json_fields::Sub;
using json_fields::Vec3;

Eigen::Vector3d NonZero(const json& v, const std::string& path) {
  const Eigen::Vector3d x = Vec3(v, path);
  if (x.norm() < 1e-12) Fail(path, "must be a non-zero vector");
  return x;
}

RetargetMap Read(const JsonDocument& doc) {
  const json& root = doc.root();
  RequireObject(root, "");
  CheckKeys(root, "",
            {"comment", "description", "bvh_scale", "bvh_up", "bvh_forward", "robot_root", "scale",
             "rest_pose", "max_joint_speed", "contacts", "release_frames", "touchdown_frames",
             "smoothness_weight", "posture_weight", "solver", "links"});
  RetargetMap m;
  m.source = doc.source();
  if (const json* v = json_fields::Find(root, "bvh_scale")) {
    m.bvh_scale = option_fields::BvhScaleField(*v, "bvh_scale");
  }
  if (const json* v = json_fields::Find(root, "bvh_up")) m.bvh_up = NonZero(*v, "bvh_up");
  if (const json* v = json_fields::Find(root, "bvh_forward")) {
    m.bvh_forward = NonZero(*v, "bvh_forward");
  }
  m.robot_root = String(Required(root, "", "robot_root"), "robot_root");
  m.robot_root_where = doc.Where("robot_root") + ": robot_root";
  if (const json* v = json_fields::Find(root, "scale")) {
    if (v->is_string() && v->get<std::string>() == "auto") {
      m.scale.reset();
    } else if (v->is_number()) {
      m.scale = Positive(*v, "scale");
    } else {
      Fail("scale", "expected \"auto\" or a number (robot length per clip length)");
    }
  }
  if (const json* v = json_fields::Find(root, "rest_pose")) {
    RequireObject(*v, "rest_pose");
    for (auto it = v->begin(); it != v->end(); ++it) {
      const std::string path = Sub("rest_pose", it.key());
      m.rest_pose[it.key()] = Number(it.value(), path);
      m.rest_pose_where[it.key()] = doc.Where(path) + ": " + path;
    }
  }
  if (const json* v = json_fields::Find(root, "max_joint_speed")) {
    m.max_joint_speed = Positive(*v, "max_joint_speed");
  }
  m.contacts.up = m.bvh_up.normalized();
  if (const json* v = json_fields::Find(root, "contacts")) {
    m.contacts = option_fields::ContactsField(*v, "contacts", m.contacts, m.contacts.up);
  }
  if (const json* v = json_fields::Find(root, "release_frames")) {
    m.release_frames = static_cast<int>(json_fields::Integer(*v, "release_frames", 0, 100000));
  }
  if (const json* v = json_fields::Find(root, "touchdown_frames")) {
    m.touchdown_frames = static_cast<int>(json_fields::Integer(*v, "touchdown_frames", 0, 100000));
  }
  if (const json* v = json_fields::Find(root, "smoothness_weight")) {
    m.smoothness_weight = NonNegative(*v, "smoothness_weight");
  }
  if (const json* v = json_fields::Find(root, "posture_weight")) {
    m.posture_weight = NonNegative(*v, "posture_weight");
  }
  if (const json* s = json_fields::Find(root, "solver")) {
    CheckKeys(*s, "solver",
              {"name", "max_iterations", "max_refine_iterations", "step_tolerance",
               "gradient_tolerance", "priorities", "position_tolerance", "comment"});
    SolverOptions& o = m.solver_options;
    if (const json* v = json_fields::Find(*s, "name")) m.solver = String(*v, "solver.name");
    if (const json* v = json_fields::Find(*s, "max_iterations")) {
      o.max_iterations =
          static_cast<int>(json_fields::Integer(*v, "solver.max_iterations", 1, 1000000));
    }
    if (const json* v = json_fields::Find(*s, "max_refine_iterations")) {
      o.max_refine_iterations =
          static_cast<int>(json_fields::Integer(*v, "solver.max_refine_iterations", 0, 1000000));
    }
    if (const json* v = json_fields::Find(*s, "step_tolerance")) {
      o.step_tolerance = NonNegative(*v, "solver.step_tolerance");
    }
    if (const json* v = json_fields::Find(*s, "gradient_tolerance")) {
      o.gradient_tolerance = NonNegative(*v, "solver.gradient_tolerance");
    }
    if (const json* v = json_fields::Find(*s, "priorities")) {
      o.priorities = option_fields::PrioritiesField(*v, "solver.priorities");
    }
    if (const json* v = json_fields::Find(*s, "position_tolerance")) {
      m.position_tolerance = Positive(*v, "solver.position_tolerance");
    }
  }
  const json& links = Required(root, "", "links");
  if (!links.is_array() || links.empty()) Fail("links", "expected a non-empty array of links");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string path = Index("links", i);
    const json& l = links[i];
    CheckKeys(l, path,
              {"robot", "bvh", "point", "position_weight", "orientation_weight", "contact",
               "floor_points", "comment"});
    RetargetLink link;
    link.robot = String(Required(l, path, "robot"), Sub(path, "robot"));
    link.bvh = String(Required(l, path, "bvh"), Sub(path, "bvh"));
    if (const json* v = json_fields::Find(l, "point")) link.point = Vec3(*v, Sub(path, "point"));
    if (const json* v = json_fields::Find(l, "position_weight")) {
      link.position_weight = NonNegative(*v, Sub(path, "position_weight"));
    }
    if (const json* v = json_fields::Find(l, "orientation_weight")) {
      link.orientation_weight = NonNegative(*v, Sub(path, "orientation_weight"));
    }
    if (const json* v = json_fields::Find(l, "contact"))
      link.contact = Bool(*v, Sub(path, "contact"));
    if (const json* v = json_fields::Find(l, "floor_points")) {
      const std::string fp = Sub(path, "floor_points");
      if (!v->is_array()) Fail(fp, "expected an array of points");
      if (!link.contact && !v->empty()) Fail(fp, "only a contact link has floor points");
      for (std::size_t k = 0; k < v->size(); ++k) {
        link.floor_points.push_back(Vec3((*v)[k], Index(fp, k)));
      }
    }
    link.where = doc.Where(path) + ": " + path;
    m.links.push_back(std::move(link));
  }
  return m;
}

}  // namespace

Expected<RetargetMap> ParseRetargetMap(const std::string& json_text,
                                       const std::string& source_name) {
  return ReadJson<RetargetMap>(json_text, source_name, Read);
}

Expected<RetargetMap> ReadRetargetMapFile(const std::string& path) {
  Expected<std::string> text = ReadJsonText(path);
  if (!text.ok()) return Expected<RetargetMap>::Error(text.error());
  return ParseRetargetMap(*text, path);
}

}  // namespace ikopt
