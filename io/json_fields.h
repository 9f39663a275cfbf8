// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Private to io/, never installed; nlohmann behind it.
//
// The field checks every JSON reader of io/ repeats, worded once. Each takes the value and its
// JSON path, and throws JsonFieldError{path, what} (io/json_document.h) at a value it refuses;
// ReadJson turns that into "<file>:<line>: <path>: <what>". The words:
//   expected an object | expected a number | expected an integer | expected true or false |
//   expected a string | expected <n> numbers | expected an array of names | not finite |
//   must be >= 0, got <v> | must be > 0, got <v> | must be in [<lo>, <hi>] | missing |
//   must be a non-zero vector | unknown key (expected one of: <keys>)
// (JSON text has no NaN or infinity: "not finite" guards values built in memory.)
//
// Thread-safety: reentrant.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/json_document.h"

namespace ikopt::json_fields {

using Json = nlohmann::json;

/// Throws JsonFieldError{path, what}: the value at `path` is refused.
[[noreturn]] void Fail(const std::string& path, const std::string& what);

/// Path of member `key` of the value at `path` ("a.key"; "key" below the root).
std::string Sub(const std::string& path, const std::string& key);
/// Path of element `i` of the array at `path` ("a[i]").
std::string Index(const std::string& path, std::size_t i);
/// 'name', as names are quoted in messages.
std::string Quote(const std::string& s);

/// Member `key` of `obj`, or nullptr if absent (or `obj` is not an object).
const Json* Find(const Json& obj, const char* key);
/// Member `key` of `obj`; "<path>.<key>: missing" if absent.
const Json& Required(const Json& obj, const std::string& path, const char* key);
/// "expected an object" unless `j` is one.
void RequireObject(const Json& j, const std::string& path);
/// `obj` must be an object whose every key is in `allowed` or `also`; an unknown key is refused
/// at its own path, listing the allowed keys in the order given.
void CheckKeys(const Json& obj, const std::string& path, std::initializer_list<const char*> allowed,
               std::initializer_list<const char*> also = {});

/// A finite number.
double Number(const Json& j, const std::string& path);
/// A finite number, or `if_null` for null (an unbounded side).
double NumberOrNull(const Json& j, const std::string& path, double if_null);
/// A finite number >= 0.
double NonNegative(const Json& j, const std::string& path);
/// A finite number > 0.
double Positive(const Json& j, const std::string& path);
/// An integer in [lo, hi].
long long Integer(const Json& j, const std::string& path, long long lo, long long hi);
bool Bool(const Json& j, const std::string& path);
std::string String(const Json& j, const std::string& path);
/// An array of exactly `n` finite numbers.
Eigen::VectorXd Numbers(const Json& j, const std::string& path, int n);
/// An array of 3 finite numbers.
Eigen::Vector3d Vec3(const Json& j, const std::string& path);
/// An array of 3 finite numbers, not all zero ("must be a non-zero vector").
Eigen::Vector3d NonZeroVec3(const Json& j, const std::string& path);
/// An array of strings.
std::vector<std::string> Names(const Json& j, const std::string& path);

}  // namespace ikopt::json_fields
