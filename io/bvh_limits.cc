// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/bvh_limits.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "io/json_document.h"
#include "io/json_fields.h"

namespace ikopt {
namespace {

using json = nlohmann::json;

bool IsCommentKey(const std::string& key) {
  return key == "comment" || key == "sources" || key == "assumptions";
}

std::string CommentText(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  std::string out;
  if (v.is_array()) {
    for (const json& e : v) {
      if (!e.is_string()) return "";
      out += (out.empty() ? "" : "\n") + e.get<std::string>();
    }
  }
  return out;
}

bool IsComment(const json& v) {
  if (v.is_string()) return true;
  if (!v.is_array()) return false;
  for (const json& e : v) {
    if (!e.is_string()) return false;
  }
  return true;
}

// A bound: a number or null (unbounded); `deg` converts degrees to radians.
bool ReadBound(const json& v, double infinity, bool deg, double* out) {
  if (v.is_null()) {
    *out = infinity;
    return true;
  }
  if (!v.is_number()) return false;
  const double x = v.get<double>();
  if (!std::isfinite(x)) return false;
  *out = deg ? x * M_PI / 180.0 : x;
  return true;
}

std::string ChannelList(const MotionJoint& j) {
  std::string s;
  for (MotionChannel c : j.channels) s += (s.empty() ? "" : " ") + std::string(MotionChannelName(c));
  return s.empty() ? "none" : s;
}

}  // namespace

Expected<FigureLimits> ParseBvhLimits(const std::string& json_text, const std::string& source_name,
                                   const Motion& clip) {
  using E = Expected<FigureLimits>;
  const Expected<JsonDocument> parsed = JsonDocument::Parse(json_text, source_name);
  if (!parsed.ok()) return E::Error(parsed.error());
  const json& doc = parsed->root();
  auto error = [&parsed](const std::string& path, const std::string& what) {
    return E::Error(parsed->Message(path, what));
  };
  if (!doc.is_object())
    return error("", "expected an object {\"<joint>\": {\"<channel>\": [lower, upper]}}");
  FigureLimits out;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string& key = it.key();
    if (IsCommentKey(key)) {
      if (!IsComment(it.value())) return error(key, "expected a string or an array of strings");
      const std::string text = CommentText(it.value());
      if (key == "comment") out.comment = text;
      continue;
    }
    const std::optional<int> ji = clip.FindJoint(key);
    if (!ji) return error(key, "no joint of that name in the BVH");
    const MotionJoint& joint = clip.joints[*ji];
    if (!it.value().is_object()) {
      return error(key, "expected an object {\"<channel>\": [lower, upper]}");
    }
    for (auto ch = it.value().begin(); ch != it.value().end(); ++ch) {
      const std::string path = json_fields::Sub(key, ch.key());
      if (ch.key() == "comment") {
        if (!IsComment(ch.value())) return error(path, "expected a string");
        continue;
      }
      if (ch.key() == "radius") {
        const json& v = ch.value();
        const double r = v.is_number() ? v.get<double>() : -1.0;
        if (!(std::isfinite(r) && r >= 0.0)) return error(path, "expected a number >= 0 (m)");
        out.bone_radius_m[key] = r;
        continue;
      }
      std::optional<MotionChannel> channel;
      for (MotionChannel c :
           {MotionChannel::kXposition, MotionChannel::kYposition, MotionChannel::kZposition,
            MotionChannel::kXrotation, MotionChannel::kYrotation, MotionChannel::kZrotation}) {
        if (ch.key() == MotionChannelName(c)) channel = c;
      }
      if (!channel) {
        return error(path, "unknown channel '" + ch.key() +
                               "' (expected Xposition, Yposition, Zposition, Xrotation, "
                               "Yrotation or Zrotation)");
      }
      bool has = false;
      for (MotionChannel c : joint.channels) has = has || c == *channel;
      if (!has) {
        return error(path, "joint '" + key + "' has no channel " + ch.key() +
                               " (its channels: " + ChannelList(joint) + ")");
      }
      const bool deg = !IsPositionChannel(*channel);
      const json& v = ch.value();
      ChannelLimit lim;
      lim.joint = key;
      lim.channel = *channel;
      const double inf = std::numeric_limits<double>::infinity();
      if (!v.is_array() || v.size() != 2 || !ReadBound(v[0], -inf, deg, &lim.lower) ||
          !ReadBound(v[1], inf, deg, &lim.upper)) {
        return error(path, "expected [lower, upper] (numbers or null), in " +
                               std::string(deg ? "degrees" : "metres"));
      }
      if (lim.lower > lim.upper) return error(path, "lower > upper");
      out.limits.push_back(lim);
    }
  }
  return out;
}

Expected<FigureLimits> ReadBvhLimitsFile(const std::string& path, const Motion& clip) {
  Expected<std::string> text = ReadJsonText(path);
  if (!text.ok()) return Expected<FigureLimits>::Error(text.error());
  return ParseBvhLimits(*text, path, clip);
}

}  // namespace ikopt
