// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Expected<T>: a value or an error message, the return type of every parser and loader.
// Expected failures (files, parsing) are values, not exceptions (STYLE.md, error tier 3).
// The message names the file and the place (line, joint, link or field) at fault.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace ikopt {

template <typename T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design
  static Expected Error(std::string message) {
    Expected e;
    e.error_ = std::move(message);
    return e;
  }
  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  /// The value; throws std::logic_error carrying the message if this holds an error.
  const T& value() const& {
    if (!ok()) throw std::logic_error("Expected::value() on error: " + error_);
    return *value_;
  }
  T& value() & {
    if (!ok()) throw std::logic_error("Expected::value() on error: " + error_);
    return *value_;
  }
  T&& value() && {
    if (!ok()) throw std::logic_error("Expected::value() on error: " + error_);
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }
  /// Empty when ok().
  const std::string& error() const { return error_; }

 private:
  Expected() = default;
  std::optional<T> value_;
  std::string error_;
};

}  // namespace ikopt
