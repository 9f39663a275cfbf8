// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// Private to io/, never installed; nlohmann behind it. (CMakeLists.txt leaves io/json_*.h out of
// the install, so no installed header reaches nlohmann_json.)
//
// JsonDocument: the one JSON layer under every JSON reader of ikopt (goal files, pose/seed files,
// animate goal files, BVH limits files). It parses text with // and /* */ comments into the
// nlohmann value, remembers the 1-based line of every value by its JSON path, and words every
// error one way:
//   "<file>:<line>: <path>: <what>"   e.g. "reach.json:14: goals[2].target: expected 3 numbers"
//   "<file>:<line>: <what>"           when no path applies (the root, a syntax error)
//   "<file>: <what>"                  when the line is unknown
// Paths name members by key and elements by index: "goals[2].target", "LeftKnee.Xrotation";
// the root is "".
//
// Parse() rejects, with the same words for every reader:
//   nesting deeper than kMaxDepth containers   "deep.json:1: nesting deeper than 100 levels"
//   a key twice in one object                  "a.json:3: seed.panda_joint1: duplicate key"
//   a number beyond the double range (1e999)   "a.json:5: goals[0].target[1]: number out of range"
//   a syntax error                             "a.json:2: invalid JSON at column 7: <what>"
// nlohmann silently keeps the last of duplicate keys and reports an overflowing number without
// a position; a second, iterative scan of the text finds both, and the line of every value.
// Work and memory are linear in the text (the scan never recurses and stops at the depth limit).
// Of several faults, the first the parser meets is reported; duplicate keys are looked for once
// the text has parsed.
//
// Thread-safety: a JsonDocument is immutable after Parse; the functions are reentrant.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/expected.h"

namespace ikopt {

/// A parsed JSON text with the line of each of its values.
class JsonDocument {
 public:
  /// Containers (objects, arrays) may nest this deep; one more is an error. No file of ikopt
  /// needs more than a handful of levels.
  static constexpr int kMaxDepth = 100;

  /// Parses `text`; `source` stands for the file name in messages. The error is fully worded.
  static Expected<JsonDocument> Parse(const std::string& text, const std::string& source);

  const nlohmann::json& root() const { return root_; }
  const std::string& source() const { return source_; }

  /// 1-based line where the value at `path` starts, or where its nearest ancestor present in the
  /// text starts (a missing key: the line of its object); 0 if not even the root is known.
  int Line(const std::string& path) const;
  /// "<file>:<line>" of the value at `path`, or "<file>" when the line is unknown.
  std::string Where(const std::string& path) const;
  /// The error about the value at `path` ("" for none), worded as above.
  std::string Message(const std::string& path, const std::string& what) const;

 private:
  JsonDocument() = default;

  std::string source_;
  nlohmann::json root_;
  std::vector<int> line_;  // by value in text order; value 0 is the root
  // The value below a container: "<container>.<key>" for a member, "<container>[<index>" for an
  // element, the container by its number.
  std::unordered_map<std::string, int> child_;
};

/// The one wording: "<source>:<line>: <path>: <what>", without ":<line>" when line <= 0 and
/// without "<path>: " when path is empty.
std::string JsonMessage(const std::string& source, int line, const std::string& path,
                        const std::string& what);

/// What a field reader throws at a value it refuses (json_fields::Fail, io/json_fields.h);
/// ReadJson words it with the line of the value.
struct JsonFieldError {
  std::string path;
  std::string what;
};

/// Parses `text` and runs `read(const JsonDocument&) -> T` on it. A JsonFieldError thrown by
/// `read` becomes "<source>:<line>: <path>: <what>"; std::invalid_argument and the other
/// std::exceptions (a constructor refusing a value) become "<source>: <what>". Never throws.
template <typename T, typename Read>
Expected<T> ReadJson(const std::string& text, const std::string& source, Read&& read) {
  Expected<JsonDocument> doc = JsonDocument::Parse(text, source);
  if (!doc.ok()) return Expected<T>::Error(doc.error());
  try {
    return read(*doc);
  } catch (const JsonFieldError& e) {
    return Expected<T>::Error(doc->Message(e.path, e.what));
  } catch (const std::exception& e) {
    return Expected<T>::Error(JsonMessage(source, 0, "", e.what()));
  }
}

/// The text of the file at `path`, or "<path>: cannot open file" / "<path>: read error".
Expected<std::string> ReadJsonText(const std::string& path);

}  // namespace ikopt
