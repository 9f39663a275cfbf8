// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// JsonLocations: the line of every value of a JSON text, by its path, so that the readers of
// JSON files (limits files, animate goal files) can name "file:line: path: what" in their errors.
// nlohmann_json parses the values but keeps no positions; this is a second, lightweight scan of
// the same text.
//
// Paths: members by key, elements by index, joined as "goals[2].target", "LeftKnee.Xrotation";
// the root is "". The scan accepts what nlohmann_json accepts with comments enabled (// and
// /* */ comments); on malformed text it records what it could and never fails.
//
// Thread-safety: immutable after construction.
#pragma once

#include <string>
#include <unordered_map>

namespace ikopt {

class JsonLocations {
 public:
  /// Scans `text` and records the 1-based line where each value starts.
  explicit JsonLocations(const std::string& text);

  /// Line of the value at `path`, or of its nearest recorded ancestor; 0 if none.
  int Line(const std::string& path) const;
  /// "source:line" (or just "source" when the line is unknown).
  std::string Where(const std::string& source, const std::string& path) const;
  /// Line of a syntax error position given as a byte offset into the text (1-based).
  static int LineOfOffset(const std::string& text, std::size_t offset);

 private:
  std::unordered_map<std::string, int> line_of_;
};

}  // namespace ikopt
