// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/animation_file.h"

#include <nlohmann/json.hpp>

#include "io/bvh.h"
#include "io/json_document.h"
#include "io/json_fields.h"
#include "io/mass_table_file.h"
#include "io/option_fields.h"

namespace ikopt {
namespace {

using json = nlohmann::json;

using json_fields::Bool;
using json_fields::CheckKeys;
using json_fields::Fail;
using json_fields::Names;
using json_fields::NonNegative;
using json_fields::Number;
using json_fields::Positive;
using json_fields::Required;
using json_fields::RequireObject;
using json_fields::String;
using json_fields::Sub;
using json_fields::Vec3;

// Frame numbers and counts: within int, with room to add them.
int Integer(const json& v, const std::string& path) {
  return static_cast<int>(json_fields::Integer(v, path, -1000000000LL, 1000000000LL));
}

// Keys every goal may have besides those of its type.
const std::initializer_list<const char*> kCommonKeys = {
    "type", "name", "weight", "comment", "position_tolerance", "rotation_tolerance"};

class Reader {
 public:
  explicit Reader(const JsonDocument& doc) : doc_(doc) {}

  void Window(const json& g, const std::string& path, AnimationGoal* out) {
    if (g.contains("frames")) {
      const json& f = g["frames"];
      const std::string p = Sub(path, "frames");
      if (!f.is_array() || f.size() != 2) Fail(p, "expected [first, last] frame numbers");
      if (!f[0].is_null()) out->first_frame = Integer(f[0], p + "[0]");
      if (!f[1].is_null()) out->last_frame = Integer(f[1], p + "[1]");
      if (out->first_frame > out->last_frame) Fail(p, "first > last");
    }
    if (g.contains("ramp_frames")) {
      out->ramp_frames = Integer(g["ramp_frames"], Sub(path, "ramp_frames"));
      if (out->ramp_frames < 0) Fail(Sub(path, "ramp_frames"), "must be >= 0");
    }
  }

  void Stiffness(const json& g, const std::string& path, AnimationGoal* out) {
    if (g.contains("stiffness"))
      out->stiffness = NonNegative(g["stiffness"], Sub(path, "stiffness"));
    if (g.contains("joints")) {
      const json& j = g["joints"];
      const std::string p = Sub(path, "joints");
      if (!j.is_object()) Fail(p, "expected {\"<joint or channel>\": stiffness}");
      for (auto it = j.begin(); it != j.end(); ++it) {
        out->joint_stiffness[it.key()] = NonNegative(it.value(), Sub(p, it.key()));
      }
    }
  }

  // Names are checked against the clip by the engine (character/motion_edit.cc).
  void Collision(const json& g, const std::string& path, AnimationGoal* out) {
    if (g.contains("margin")) out->margin = NonNegative(g["margin"], Sub(path, "margin"));
    if (g.contains("smoothing")) out->smoothing = Positive(g["smoothing"], Sub(path, "smoothing"));
    if (g.contains("ignore_pairs")) {
      const json& ip = g["ignore_pairs"];
      const std::string pp = Sub(path, "ignore_pairs");
      if (!ip.is_array()) Fail(pp, "expected an array of [bone, bone] pairs");
      for (size_t k = 0; k < ip.size(); ++k) {
        const std::string kp = json_fields::Index(pp, k);
        const json& pair = ip[k];
        if (!pair.is_array() || pair.size() != 2) Fail(kp, "expected [bone, bone]");
        out->ignore_pairs.emplace_back(String(pair[0], json_fields::Index(kp, 0)),
                                       String(pair[1], json_fields::Index(kp, 1)));
      }
    }
    if (g.contains("bones")) out->bones = Names(g["bones"], Sub(path, "bones"));
  }

  AnimationGoal Goal(const json& g, const std::string& path, const AnimationSpec& spec) {
    AnimationGoal out;
    out.where = doc_.Where(path) + ": " + path;
    RequireObject(g, path);
    const std::string type = String(Required(g, path, "type"), Sub(path, "type"));
    if (type == "foot_lock") {
      out.kind = AnimationGoal::Kind::kFootLock;
      CheckKeys(g, path, {"frame", "point", "contacts", "release_frames", "track", "track_weight"},
                kCommonKeys);
    } else if (type == "position") {
      out.kind = AnimationGoal::Kind::kPosition;
      CheckKeys(g, path, {"frame", "point", "target", "offset", "frames", "ramp_frames"},
                kCommonKeys);
    } else if (type == "aim") {
      out.kind = AnimationGoal::Kind::kAim;
      CheckKeys(g, path, {"frame", "point", "axis", "target", "frames", "ramp_frames"},
                kCommonKeys);
    } else if (type == "direction") {
      out.kind = AnimationGoal::Kind::kDirection;
      CheckKeys(g, path, {"frame", "axis", "direction", "frames", "ramp_frames"}, kCommonKeys);
    } else if (type == "balance") {
      out.kind = AnimationGoal::Kind::kBalance;
      CheckKeys(g, path, {"feet", "frames", "ramp_frames"}, kCommonKeys);
    } else if (type == "posture") {
      out.kind = AnimationGoal::Kind::kPosture;
      CheckKeys(g, path, {"stiffness", "joints"}, kCommonKeys);
    } else if (type == "smoothness") {
      out.kind = AnimationGoal::Kind::kSmoothness;
      CheckKeys(g, path, {"stiffness", "joints", "reference"}, kCommonKeys);
    } else if (type == "collision") {
      out.kind = AnimationGoal::Kind::kCollision;
      CheckKeys(g, path, {"margin", "smoothing", "ignore_pairs", "bones"}, kCommonKeys);
    } else {
      Fail(Sub(path, "type"), "unknown goal type '" + type +
                                  "' (expected foot_lock, position, aim, direction, balance, "
                                  "posture, smoothness or collision)");
    }
    if (g.contains("name")) out.name = String(g["name"], Sub(path, "name"));
    if (g.contains("weight")) out.weight = NonNegative(g["weight"], Sub(path, "weight"));
    if (g.contains("position_tolerance")) {
      out.position_tolerance =
          NonNegative(g["position_tolerance"], Sub(path, "position_tolerance"));
    }
    if (g.contains("rotation_tolerance")) {
      out.rotation_tolerance =
          NonNegative(g["rotation_tolerance"], Sub(path, "rotation_tolerance"));
    }
    const bool needs_frame =
        out.kind == AnimationGoal::Kind::kFootLock || out.kind == AnimationGoal::Kind::kPosition ||
        out.kind == AnimationGoal::Kind::kAim || out.kind == AnimationGoal::Kind::kDirection;
    if (needs_frame) {
      out.frame = String(Required(g, path, "frame"), Sub(path, "frame"));
      if (g.contains("point")) out.point = Vec3(g["point"], Sub(path, "point"));
    }
    switch (out.kind) {
      case AnimationGoal::Kind::kFootLock:
        if (g.contains("contacts")) {
          out.contacts = option_fields::ContactsField(g["contacts"], Sub(path, "contacts"),
                                                      spec.contacts, spec.up);
        }
        if (g.contains("release_frames")) {
          out.release_frames = Integer(g["release_frames"], Sub(path, "release_frames"));
          if (out.release_frames < 0) Fail(Sub(path, "release_frames"), "must be >= 0");
        }
        if (g.contains("track")) out.track = Bool(g["track"], Sub(path, "track"));
        if (g.contains("track_weight")) {
          out.track_weight = NonNegative(g["track_weight"], Sub(path, "track_weight"));
        }
        break;
      case AnimationGoal::Kind::kPosition:
        if (g.contains("target") == g.contains("offset")) {
          Fail(path, "a position goal needs exactly one of \"target\" and \"offset\"");
        }
        if (g.contains("target")) out.target = Vec3(g["target"], Sub(path, "target"));
        if (g.contains("offset")) out.offset = Vec3(g["offset"], Sub(path, "offset"));
        Window(g, path, &out);
        break;
      case AnimationGoal::Kind::kAim:
        out.target = Vec3(Required(g, path, "target"), Sub(path, "target"));
        out.axis = json_fields::NonZeroVec3(Required(g, path, "axis"), Sub(path, "axis"));
        Window(g, path, &out);
        break;
      case AnimationGoal::Kind::kDirection:
        out.axis = json_fields::NonZeroVec3(Required(g, path, "axis"), Sub(path, "axis"));
        out.direction =
            json_fields::NonZeroVec3(Required(g, path, "direction"), Sub(path, "direction"));
        Window(g, path, &out);
        break;
      case AnimationGoal::Kind::kBalance: {
        const json& feet = Required(g, path, "feet");
        const std::string fp = Sub(path, "feet");
        if (!feet.is_array() || feet.empty()) Fail(fp, "expected a non-empty array of feet");
        for (size_t k = 0; k < feet.size(); ++k) {
          const std::string p = fp + "[" + std::to_string(k) + "]";
          CheckKeys(feet[k], p, {"frames", "half_width", "contacts", "comment"});
          BalanceFoot foot;
          foot.frames = Names(Required(feet[k], p, "frames"), Sub(p, "frames"));
          if (foot.frames.empty()) Fail(Sub(p, "frames"), "at least one frame is required");
          if (feet[k].contains("half_width")) {
            foot.half_width = Positive(feet[k]["half_width"], Sub(p, "half_width"));
          }
          if (feet[k].contains("contacts")) {
            foot.contacts = option_fields::ContactsField(feet[k]["contacts"], Sub(p, "contacts"),
                                                         spec.contacts, spec.up);
          }
          out.feet.push_back(std::move(foot));
        }
        Window(g, path, &out);
        break;
      }
      case AnimationGoal::Kind::kPosture:
        Stiffness(g, path, &out);
        break;
      case AnimationGoal::Kind::kSmoothness:
        Stiffness(g, path, &out);
        if (g.contains("reference")) {
          const std::string r = String(g["reference"], Sub(path, "reference"));
          if (r == "previous") {
            out.smooth_previous_only = true;
          } else if (r != "previous+clip") {
            Fail(Sub(path, "reference"), "expected \"previous+clip\" or \"previous\"");
          }
        }
        break;
      case AnimationGoal::Kind::kCollision:
        Collision(g, path, &out);
        break;
    }
    return out;
  }

  AnimationSpec Spec() {
    const json& doc = doc_.root();
    AnimationSpec spec;
    spec.source = doc_.source();
    spec.mass_table = DefaultSegmentMassTable();
    CheckKeys(doc, "",
              {"comment", "description", "bvh_scale", "up", "range", "contacts", "locked_joints",
               "lock_static_channels", "body_mass_kg", "solver", "goals"});
    if (doc.contains("bvh_scale"))
      spec.bvh_scale = option_fields::BvhScaleField(doc["bvh_scale"], "bvh_scale");
    if (doc.contains("up")) spec.up = json_fields::NonZeroVec3(doc["up"], "up").normalized();
    spec.contacts.up = spec.up;
    if (doc.contains("range")) {
      const json& r = doc["range"];
      if (!r.is_array() || r.size() != 2) Fail("range", "expected [first, last] frame numbers");
      if (!r[0].is_null()) spec.first_frame = Integer(r[0], "range[0]");
      if (!r[1].is_null()) spec.last_frame = Integer(r[1], "range[1]");
      if (spec.first_frame && spec.last_frame && *spec.first_frame > *spec.last_frame) {
        Fail("range", "first > last");
      }
      if (spec.first_frame && *spec.first_frame < 0) Fail("range[0]", "must be >= 0");
    }
    if (doc.contains("contacts")) {
      spec.contacts =
          option_fields::ContactsField(doc["contacts"], "contacts", spec.contacts, spec.up);
    }
    if (doc.contains("locked_joints")) {
      spec.locked_joints = Names(doc["locked_joints"], "locked_joints");
    }
    if (doc.contains("lock_static_channels")) {
      spec.lock_static_channels = Bool(doc["lock_static_channels"], "lock_static_channels");
    }
    if (doc.contains("body_mass_kg"))
      spec.body_mass_kg = Positive(doc["body_mass_kg"], "body_mass_kg");
    if (doc.contains("solver")) {
      const json& s = doc["solver"];
      CheckKeys(
          s, "solver",
          {"name", "max_iterations", "step_tolerance", "gradient_tolerance", "position_tolerance",
           "rotation_tolerance", "other_tolerance", "time_limit_s", "priorities", "comment"});
      SolverOptions& o = spec.solver_options;
      if (s.contains("priorities")) {
        o.priorities = option_fields::PrioritiesField(s["priorities"], "solver.priorities");
      }
      if (s.contains("name")) spec.solver = String(s["name"], "solver.name");
      if (s.contains("max_iterations")) {
        o.max_iterations = Integer(s["max_iterations"], "solver.max_iterations");
        if (o.max_iterations < 1) Fail("solver.max_iterations", "must be >= 1");
      }
      if (s.contains("step_tolerance")) {
        o.step_tolerance = NonNegative(s["step_tolerance"], "solver.step_tolerance");
      }
      if (s.contains("gradient_tolerance")) {
        o.gradient_tolerance = NonNegative(s["gradient_tolerance"], "solver.gradient_tolerance");
      }
      if (s.contains("other_tolerance")) {
        o.other_tolerance = NonNegative(s["other_tolerance"], "solver.other_tolerance");
      }
      if (s.contains("time_limit_s")) {
        o.time_limit_s = NonNegative(s["time_limit_s"], "solver.time_limit_s");
      }
      if (s.contains("position_tolerance")) {
        spec.position_tolerance = NonNegative(s["position_tolerance"], "solver.position_tolerance");
      }
      if (s.contains("rotation_tolerance")) {
        spec.rotation_tolerance = NonNegative(s["rotation_tolerance"], "solver.rotation_tolerance");
      }
    }
    const json& goals = Required(doc, "", "goals");
    if (!goals.is_array()) Fail("goals", "expected an array of goals");
    for (size_t i = 0; i < goals.size(); ++i) {
      spec.goals.push_back(Goal(goals[i], "goals[" + std::to_string(i) + "]", spec));
    }
    return spec;
  }

 private:
  const JsonDocument& doc_;
};

}  // namespace

Expected<AnimationSpec> ParseAnimationSpec(const std::string& json_text,
                                           const std::string& source_name) {
  return ReadJson<AnimationSpec>(json_text, source_name,
                                 [](const JsonDocument& doc) { return Reader(doc).Spec(); });
}

Expected<AnimationSpec> ReadAnimationSpecFile(const std::string& path) {
  Expected<std::string> text = ReadJsonText(path);
  if (!text.ok()) return Expected<AnimationSpec>::Error(text.error());
  return ParseAnimationSpec(*text, path);
}

}  // namespace ikopt
