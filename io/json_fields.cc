// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/json_fields.h"

#include <cmath>

namespace ikopt::json_fields {

void Fail(const std::string& path, const std::string& what) { throw JsonFieldError{path, what}; }

std::string Sub(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string Index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

const Json* Find(const Json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const Json& Required(const Json& obj, const std::string& path, const char* key) {
  const Json* j = Find(obj, key);
  if (!j) Fail(Sub(path, key), "missing");
  return *j;
}

void RequireObject(const Json& j, const std::string& path) {
  if (!j.is_object()) Fail(path, "expected an object");
}

void CheckKeys(const Json& obj, const std::string& path, std::initializer_list<const char*> allowed,
               std::initializer_list<const char*> also) {
  RequireObject(obj, path);
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = false;
    for (const char* k : allowed) known = known || it.key() == k;
    for (const char* k : also) known = known || it.key() == k;
    if (known) continue;
    std::string list;
    for (const auto& keys : {allowed, also}) {
      for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
    }
    Fail(Sub(path, it.key()), "unknown key (expected one of: " + list + ")");
  }
}

double Number(const Json& j, const std::string& path) {
  if (!j.is_number()) Fail(path, "expected a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(path, "not finite");
  return v;
}

double NumberOrNull(const Json& j, const std::string& path, double if_null) {
  return j.is_null() ? if_null : Number(j, path);
}

double NonNegative(const Json& j, const std::string& path) {
  const double v = Number(j, path);
  if (v < 0.0) Fail(path, "must be >= 0, got " + j.dump());
  return v;
}

double Positive(const Json& j, const std::string& path) {
  const double v = Number(j, path);
  if (!(v > 0.0)) Fail(path, "must be > 0, got " + j.dump());
  return v;
}

long long Integer(const Json& j, const std::string& path, long long lo, long long hi) {
  if (!j.is_number_integer()) Fail(path, "expected an integer");
  bool in_range;
  if (j.is_number_unsigned()) {  // beyond long long, possibly
    const unsigned long long u = j.get<unsigned long long>();
    in_range = hi >= 0 && u <= static_cast<unsigned long long>(hi) &&
               (lo <= 0 || u >= static_cast<unsigned long long>(lo));
  } else {
    const long long v = j.get<long long>();
    in_range = v >= lo && v <= hi;
  }
  if (!in_range) {
    Fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return j.get<long long>();
}

bool Bool(const Json& j, const std::string& path) {
  if (!j.is_boolean()) Fail(path, "expected true or false");
  return j.get<bool>();
}

std::string String(const Json& j, const std::string& path) {
  if (!j.is_string()) Fail(path, "expected a string");
  return j.get<std::string>();
}

Eigen::VectorXd Numbers(const Json& j, const std::string& path, int n) {
  const std::string expected = "expected " + std::to_string(n) + " numbers";
  if (!j.is_array() || static_cast<int>(j.size()) != n) Fail(path, expected);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    if (!j[i].is_number()) Fail(path, expected);
    v[i] = Number(j[i], Index(path, i));
  }
  return v;
}

Eigen::Vector3d Vec3(const Json& j, const std::string& path) { return Numbers(j, path, 3); }

Eigen::Vector3d NonZeroVec3(const Json& j, const std::string& path) {
  const Eigen::Vector3d x = Vec3(j, path);
  if (x.norm() < 1e-12) Fail(path, "must be a non-zero vector");
  return x;
}

std::vector<std::string> Names(const Json& j, const std::string& path) {
  if (!j.is_array()) Fail(path, "expected an array of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(String(j[i], Index(path, i)));
  return out;
}

}  // namespace ikopt::json_fields
