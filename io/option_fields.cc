// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/option_fields.h"

#include <stdexcept>

#include "io/bvh.h"

namespace ikopt::option_fields {

using json_fields::CheckKeys;
using json_fields::Fail;
using json_fields::Json;
using json_fields::NonNegative;
using json_fields::Number;
using json_fields::Quote;
using json_fields::String;
using json_fields::Sub;

Priorities PrioritiesField(const Json& j, const std::string& path) {
  const std::string m = String(j, path);
  Priorities p = Priorities::kLexicographic;
  if (!ParsePriorities(m, &p)) {
    Fail(path, "expected \"lexicographic\" or \"weighted\", got " + Quote(m));
  }
  return p;
}

double BvhScaleField(const Json& j, const std::string& path) {
  if (j.is_string() && j.get<std::string>() == "cmu") return kCmuLengthScale;
  if (j.is_number()) return json_fields::Positive(j, path);
  Fail(path, "expected \"cmu\" or a number of metres per BVH unit");
}

ContactDetectionOptions ContactsField(const Json& v, const std::string& path,
                                      ContactDetectionOptions c, const Eigen::Vector3d& up) {
  CheckKeys(v, path,
            {"ground", "height_on", "height_off", "speed_on", "speed_off", "min_frames",
             "max_gap_frames", "comment"});
  c.up = up;
  if (v.contains("ground")) {
    if (v["ground"].is_null()) {
      c.ground.reset();
    } else {
      c.ground = Number(v["ground"], Sub(path, "ground"));
    }
  }
  if (v.contains("height_on")) c.height_on = NonNegative(v["height_on"], Sub(path, "height_on"));
  if (v.contains("height_off"))
    c.height_off = NonNegative(v["height_off"], Sub(path, "height_off"));
  if (v.contains("speed_on")) c.speed_on = NonNegative(v["speed_on"], Sub(path, "speed_on"));
  if (v.contains("speed_off")) c.speed_off = NonNegative(v["speed_off"], Sub(path, "speed_off"));
  if (v.contains("min_frames")) {
    c.min_frames = static_cast<int>(json_fields::Integer(v["min_frames"], Sub(path, "min_frames"),
                                                         -1000000000LL, 1000000000LL));
  }
  if (v.contains("max_gap_frames")) {
    c.max_gap_frames = static_cast<int>(json_fields::Integer(
        v["max_gap_frames"], Sub(path, "max_gap_frames"), -1000000000LL, 1000000000LL));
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
    Fail(Sub(path, field), colon == std::string::npos ? what : what.substr(colon + 2));
  }
  return c;
}

}  // namespace ikopt::option_fields
