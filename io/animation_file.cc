// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/animation_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/bvh.h"
#include "io/json_locations.h"

namespace ikopt {
namespace {

using json = nlohmann::json;

// An error at a JSON path (the line is added by the caller).
struct FieldError {
  std::string path;
  std::string what;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw FieldError{path, what};
  }

  void CheckKeys(const json& obj, const std::string& path, const std::set<std::string>& allowed) {
    if (!obj.is_object()) Fail(path, "expected an object");
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (!allowed.count(it.key())) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(Join(path, it.key()),
             "unknown key '" + it.key() + "' (expected one of: " + list + ")");
      }
    }
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double Number(const json& v, const std::string& path) const {
    if (!v.is_number()) Fail(path, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(path, "not finite");
    return x;
  }
  double NonNegative(const json& v, const std::string& path) const {
    const double x = Number(v, path);
    if (x < 0.0) Fail(path, "must be >= 0");
    return x;
  }
  double Positive(const json& v, const std::string& path) const {
    const double x = Number(v, path);
    if (!(x > 0.0)) Fail(path, "must be > 0");
    return x;
  }
  int Integer(const json& v, const std::string& path) const {
    if (!v.is_number_integer()) Fail(path, "expected an integer");
    const long long x = v.get<long long>();
    if (x < -1000000000LL || x > 1000000000LL) Fail(path, "out of range");
    return static_cast<int>(x);
  }
  bool Bool(const json& v, const std::string& path) const {
    if (!v.is_boolean()) Fail(path, "expected true or false");
    return v.get<bool>();
  }
  std::string String(const json& v, const std::string& path) const {
    if (!v.is_string()) Fail(path, "expected a string");
    return v.get<std::string>();
  }
  Eigen::Vector3d Vector(const json& v, const std::string& path) const {
    if (!v.is_array() || v.size() != 3) Fail(path, "expected 3 numbers");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number()) Fail(path, "expected 3 numbers");
      out[i] = v[i].get<double>();
    }
    if (!out.allFinite()) Fail(path, "not finite");
    return out;
  }
  Eigen::Vector3d NonZero(const json& v, const std::string& path) const {
    const Eigen::Vector3d x = Vector(v, path);
    if (x.norm() < 1e-12) Fail(path, "must be a non-zero vector");
    return x;
  }
  std::vector<std::string> Names(const json& v, const std::string& path) const {
    if (!v.is_array()) Fail(path, "expected an array of names");
    std::vector<std::string> out;
    for (size_t i = 0; i < v.size(); ++i) {
      out.push_back(String(v[i], path + "[" + std::to_string(i) + "]"));
    }
    return out;
  }

  ContactDetectionOptions Contacts(const json& v, const std::string& path,
                                   ContactDetectionOptions c, const Eigen::Vector3d& up) {
    CheckKeys(v, path,
              {"ground", "height_on", "height_off", "speed_on", "speed_off", "min_frames",
               "max_gap_frames", "comment"});
    c.up = up;
    if (v.contains("ground")) {
      if (v["ground"].is_null()) {
        c.ground.reset();
      } else {
        c.ground = Number(v["ground"], Join(path, "ground"));
      }
    }
    if (v.contains("height_on")) c.height_on = NonNegative(v["height_on"], Join(path, "height_on"));
    if (v.contains("height_off")) {
      c.height_off = NonNegative(v["height_off"], Join(path, "height_off"));
    }
    if (v.contains("speed_on")) c.speed_on = NonNegative(v["speed_on"], Join(path, "speed_on"));
    if (v.contains("speed_off")) c.speed_off = NonNegative(v["speed_off"], Join(path, "speed_off"));
    if (v.contains("min_frames")) c.min_frames = Integer(v["min_frames"], Join(path, "min_frames"));
    if (v.contains("max_gap_frames")) {
      c.max_gap_frames = Integer(v["max_gap_frames"], Join(path, "max_gap_frames"));
    }
    try {
      c.Validate();
    } catch (const std::invalid_argument& e) {
      // "contacts.height_off: ..." → the field under this path.
      std::string what = e.what();
      const std::string prefix = "contacts.";
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      const std::size_t colon = what.find(':');
      const std::string field = what.substr(0, colon);
      Fail(Join(path, field), colon == std::string::npos ? what : what.substr(colon + 2));
    }
    return c;
  }

  void Window(const json& g, const std::string& path, AnimationGoal* out) {
    if (g.contains("frames")) {
      const json& f = g["frames"];
      const std::string p = Join(path, "frames");
      if (!f.is_array() || f.size() != 2) Fail(p, "expected [first, last] frame numbers");
      if (!f[0].is_null()) out->first_frame = Integer(f[0], p + "[0]");
      if (!f[1].is_null()) out->last_frame = Integer(f[1], p + "[1]");
      if (out->first_frame > out->last_frame) Fail(p, "first > last");
    }
    if (g.contains("ramp_frames")) {
      out->ramp_frames = Integer(g["ramp_frames"], Join(path, "ramp_frames"));
      if (out->ramp_frames < 0) Fail(Join(path, "ramp_frames"), "must be >= 0");
    }
  }

  void Stiffness(const json& g, const std::string& path, AnimationGoal* out) {
    if (g.contains("stiffness"))
      out->stiffness = NonNegative(g["stiffness"], Join(path, "stiffness"));
    if (g.contains("joints")) {
      const json& j = g["joints"];
      const std::string p = Join(path, "joints");
      if (!j.is_object()) Fail(p, "expected {\"<joint or channel>\": stiffness}");
      for (auto it = j.begin(); it != j.end(); ++it) {
        out->joint_stiffness[it.key()] = NonNegative(it.value(), Join(p, it.key()));
      }
    }
  }

  AnimationGoal Goal(const json& g, const std::string& path, const AnimationSpec& spec,
                     const JsonLocations& lines) {
    AnimationGoal out;
    out.where = lines.Where(source_, path) + ": " + path;
    if (!g.is_object()) Fail(path, "expected a goal object");
    if (!g.contains("type")) Fail(path, "missing \"type\"");
    const std::string type = String(g["type"], Join(path, "type"));
    std::set<std::string> keys = {
        "type", "name", "weight", "comment", "position_tolerance", "rotation_tolerance"};
    auto allow = [&](std::initializer_list<const char*> more) {
      for (const char* k : more) keys.insert(k);
    };
    if (type == "foot_lock") {
      out.kind = AnimationGoal::Kind::kFootLock;
      allow({"frame", "point", "contacts", "release_frames", "track", "track_weight"});
    } else if (type == "position") {
      out.kind = AnimationGoal::Kind::kPosition;
      allow({"frame", "point", "target", "offset", "frames", "ramp_frames"});
    } else if (type == "aim") {
      out.kind = AnimationGoal::Kind::kAim;
      allow({"frame", "point", "axis", "target", "frames", "ramp_frames"});
    } else if (type == "direction") {
      out.kind = AnimationGoal::Kind::kDirection;
      allow({"frame", "axis", "direction", "frames", "ramp_frames"});
    } else if (type == "balance") {
      out.kind = AnimationGoal::Kind::kBalance;
      allow({"feet", "frames", "ramp_frames"});
    } else if (type == "posture") {
      out.kind = AnimationGoal::Kind::kPosture;
      allow({"stiffness", "joints"});
    } else if (type == "smoothness") {
      out.kind = AnimationGoal::Kind::kSmoothness;
      allow({"stiffness", "joints", "reference"});
    } else {
      Fail(Join(path, "type"), "unknown goal type '" + type +
                                   "' (expected foot_lock, position, aim, direction, balance, "
                                   "posture or smoothness)");
    }
    CheckKeys(g, path, keys);
    if (g.contains("name")) out.name = String(g["name"], Join(path, "name"));
    if (g.contains("weight")) out.weight = NonNegative(g["weight"], Join(path, "weight"));
    if (g.contains("position_tolerance")) {
      out.position_tolerance =
          NonNegative(g["position_tolerance"], Join(path, "position_tolerance"));
    }
    if (g.contains("rotation_tolerance")) {
      out.rotation_tolerance =
          NonNegative(g["rotation_tolerance"], Join(path, "rotation_tolerance"));
    }
    const bool needs_frame =
        out.kind == AnimationGoal::Kind::kFootLock || out.kind == AnimationGoal::Kind::kPosition ||
        out.kind == AnimationGoal::Kind::kAim || out.kind == AnimationGoal::Kind::kDirection;
    if (needs_frame) {
      if (!g.contains("frame")) Fail(path, "missing \"frame\"");
      out.frame = String(g["frame"], Join(path, "frame"));
      if (g.contains("point")) out.point = Vector(g["point"], Join(path, "point"));
    }
    switch (out.kind) {
      case AnimationGoal::Kind::kFootLock:
        if (g.contains("contacts")) {
          out.contacts = Contacts(g["contacts"], Join(path, "contacts"), spec.contacts, spec.up);
        }
        if (g.contains("release_frames")) {
          out.release_frames = Integer(g["release_frames"], Join(path, "release_frames"));
          if (out.release_frames < 0) Fail(Join(path, "release_frames"), "must be >= 0");
        }
        if (g.contains("track")) out.track = Bool(g["track"], Join(path, "track"));
        if (g.contains("track_weight")) {
          out.track_weight = NonNegative(g["track_weight"], Join(path, "track_weight"));
        }
        break;
      case AnimationGoal::Kind::kPosition:
        if (g.contains("target") == g.contains("offset")) {
          Fail(path, "a position goal needs exactly one of \"target\" and \"offset\"");
        }
        if (g.contains("target")) out.target = Vector(g["target"], Join(path, "target"));
        if (g.contains("offset")) out.offset = Vector(g["offset"], Join(path, "offset"));
        Window(g, path, &out);
        break;
      case AnimationGoal::Kind::kAim:
        if (!g.contains("target")) Fail(path, "missing \"target\"");
        if (!g.contains("axis")) Fail(path, "missing \"axis\"");
        out.target = Vector(g["target"], Join(path, "target"));
        out.axis = NonZero(g["axis"], Join(path, "axis"));
        Window(g, path, &out);
        break;
      case AnimationGoal::Kind::kDirection:
        if (!g.contains("axis")) Fail(path, "missing \"axis\"");
        if (!g.contains("direction")) Fail(path, "missing \"direction\"");
        out.axis = NonZero(g["axis"], Join(path, "axis"));
        out.direction = NonZero(g["direction"], Join(path, "direction"));
        Window(g, path, &out);
        break;
      case AnimationGoal::Kind::kBalance: {
        if (!g.contains("feet")) Fail(path, "missing \"feet\"");
        const json& feet = g["feet"];
        const std::string fp = Join(path, "feet");
        if (!feet.is_array() || feet.empty()) Fail(fp, "expected a non-empty array of feet");
        for (size_t k = 0; k < feet.size(); ++k) {
          const std::string p = fp + "[" + std::to_string(k) + "]";
          CheckKeys(feet[k], p, {"frames", "half_width", "contacts", "comment"});
          BalanceFoot foot;
          if (!feet[k].contains("frames")) Fail(p, "missing \"frames\"");
          foot.frames = Names(feet[k]["frames"], Join(p, "frames"));
          if (foot.frames.empty()) Fail(Join(p, "frames"), "at least one frame is required");
          if (feet[k].contains("half_width")) {
            foot.half_width = Positive(feet[k]["half_width"], Join(p, "half_width"));
          }
          if (feet[k].contains("contacts")) {
            foot.contacts =
                Contacts(feet[k]["contacts"], Join(p, "contacts"), spec.contacts, spec.up);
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
          const std::string r = String(g["reference"], Join(path, "reference"));
          if (r == "previous") {
            out.smooth_previous_only = true;
          } else if (r != "previous+clip") {
            Fail(Join(path, "reference"), "expected \"previous+clip\" or \"previous\"");
          }
        }
        break;
    }
    return out;
  }

  AnimationSpec Spec(const json& doc, const JsonLocations& lines) {
    AnimationSpec spec;
    spec.source = source_;
    CheckKeys(doc, "",
              {"comment", "description", "bvh_scale", "up", "range", "contacts", "locked_joints",
               "lock_static_channels", "body_mass_kg", "solver", "goals"});
    if (doc.contains("bvh_scale")) {
      const json& s = doc["bvh_scale"];
      if (s.is_string() && s.get<std::string>() == "cmu") {
        spec.bvh_scale = kCmuLengthScale;
      } else if (s.is_number()) {
        spec.bvh_scale = Positive(s, "bvh_scale");
      } else {
        Fail("bvh_scale", "expected \"cmu\" or a number of metres per BVH unit");
      }
    }
    if (doc.contains("up")) spec.up = NonZero(doc["up"], "up").normalized();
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
      spec.contacts = Contacts(doc["contacts"], "contacts", spec.contacts, spec.up);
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
           "rotation_tolerance", "other_tolerance", "time_limit_s", "comment"});
      SolverOptions& o = spec.solver_options;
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
    if (!doc.contains("goals")) Fail("", "missing \"goals\"");
    const json& goals = doc["goals"];
    if (!goals.is_array()) Fail("goals", "expected an array of goals");
    for (size_t i = 0; i < goals.size(); ++i) {
      spec.goals.push_back(Goal(goals[i], "goals[" + std::to_string(i) + "]", spec, lines));
    }
    return spec;
  }

 private:
  std::string source_;
};

}  // namespace

Expected<AnimationSpec> ParseAnimationSpec(const std::string& json_text,
                                           const std::string& source_name) {
  using E = Expected<AnimationSpec>;
  json doc;
  try {
    doc = json::parse(json_text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    return E::Error(source_name + ":" +
                    std::to_string(JsonLocations::LineOfOffset(json_text, e.byte)) +
                    ": not valid JSON: " + e.what());
  } catch (const json::exception& e) {  // e.g. out_of_range.406: a number such as 1e999
    return E::Error(source_name + ": not valid JSON: " + e.what());
  }
  const JsonLocations lines(json_text);
  try {
    return Reader(source_name).Spec(doc, lines);
  } catch (const FieldError& e) {
    return E::Error(lines.Where(source_name, e.path) + ": " +
                    (e.path.empty() ? "" : e.path + ": ") + e.what);
  } catch (const std::exception& e) {
    return E::Error(source_name + ": " + e.what());
  }
}

Expected<AnimationSpec> ReadAnimationSpecFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<AnimationSpec>::Error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseAnimationSpec(ss.str(), path);
}

}  // namespace ikopt
