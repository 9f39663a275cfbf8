// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/json_locations.h"

#include <cctype>
#include <vector>

namespace ikopt {
namespace {

// Paths are recorded down to this depth; deeper values share the path (and so the line) of
// their ancestor at this depth. Without the cap a text nested d levels deep builds d paths of
// length O(d): 10⁵ nested arrays took all memory (quadratic), where no file of ours needs more
// than a few levels.
constexpr size_t kMaxPathDepth = 100;

// A recursive-descent walk with an explicit stack (no recursion: deep nesting cannot overflow).
class Scanner {
 public:
  Scanner(const std::string& s, std::unordered_map<std::string, int>* out) : s_(s), out_(out) {}

  void Run() {
    struct Level {
      bool object;
      std::string path;
      int index;  // next array index
    };
    std::vector<Level> stack;
    SkipSpace();
    if (i_ >= s_.size()) return;
    // The root value.
    std::string pending = "";  // path of the value about to start
    bool expect_value = true;
    while (i_ < s_.size()) {
      SkipSpace();
      if (i_ >= s_.size()) break;
      const char c = s_[i_];
      if (expect_value) {
        Record(pending);
        expect_value = false;
        if (c == '{') {
          ++i_;
          stack.push_back({true, pending, 0});
          if (!ReadKeyOrClose(&stack, &pending, &expect_value)) continue;
        } else if (c == '[') {
          ++i_;
          stack.push_back({false, pending, 0});
          SkipSpace();
          if (i_ < s_.size() && s_[i_] == ']') {
            ++i_;
            stack.pop_back();
          } else {
            pending = Index(stack.back().path, stack.back().index++, stack.size());
            expect_value = true;
          }
        } else if (c == '"') {
          SkipString();
        } else {
          while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_])) &&
                 s_[i_] != ',' && s_[i_] != ']' && s_[i_] != '}' && s_[i_] != '/') {
            ++i_;
          }
        }
        continue;
      }
      // After a value: ',' or a closing bracket.
      if (stack.empty()) break;
      if (c == ',') {
        ++i_;
        if (stack.back().object) {
          ReadKeyOrClose(&stack, &pending, &expect_value);
        } else {
          pending = Index(stack.back().path, stack.back().index++, stack.size());
          expect_value = true;
        }
      } else if (c == '}' || c == ']') {
        ++i_;
        stack.pop_back();
      } else {
        ++i_;  // malformed: skip a character and go on
      }
    }
  }

 private:
  template <typename Stack>
  bool ReadKeyOrClose(Stack* stack, std::string* pending, bool* expect_value) {
    SkipSpace();
    if (i_ < s_.size() && s_[i_] == '}') {
      ++i_;
      stack->pop_back();
      return false;
    }
    if (i_ >= s_.size() || s_[i_] != '"') return false;
    const std::string key = ReadString();
    SkipSpace();
    if (i_ < s_.size() && s_[i_] == ':') ++i_;
    const std::string& base = stack->back().path;
    *pending = stack->size() > kMaxPathDepth ? base : base.empty() ? key : base + "." + key;
    *expect_value = true;
    return true;
  }

  // Path of element k of the array at `base`, `depth` levels down (capped: kMaxPathDepth).
  static std::string Index(const std::string& base, int k, size_t depth) {
    return depth > kMaxPathDepth ? base : base + "[" + std::to_string(k) + "]";
  }

  void Record(const std::string& path) { out_->emplace(path, line_); }

  void Advance() {
    if (s_[i_] == '\n') ++line_;
    ++i_;
  }

  void SkipSpace() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        Advance();
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        i_ += 2;
        while (i_ + 1 < s_.size() && !(s_[i_] == '*' && s_[i_ + 1] == '/')) Advance();
        i_ = std::min(s_.size(), i_ + 2);
      } else {
        break;
      }
    }
  }

  void SkipString() { (void)ReadString(); }

  // Reads a string token starting at '"'; returns its raw content (escapes kept as written,
  // except \" and \\ which are unescaped: keys of our files are plain names).
  std::string ReadString() {
    std::string out;
    ++i_;  // opening quote
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\' && i_ + 1 < s_.size()) {
        ++i_;
        out += s_[i_];
        ++i_;
        continue;
      }
      if (s_[i_] == '\n') ++line_;
      out += s_[i_++];
    }
    if (i_ < s_.size()) ++i_;  // closing quote
    return out;
  }

  const std::string& s_;
  std::unordered_map<std::string, int>* out_;
  std::size_t i_ = 0;
  int line_ = 1;
};

}  // namespace

JsonLocations::JsonLocations(const std::string& text) { Scanner(text, &line_of_).Run(); }

int JsonLocations::Line(const std::string& path) const {
  std::string p = path;
  while (true) {
    const auto it = line_of_.find(p);
    if (it != line_of_.end()) return it->second;
    if (p.empty()) return 0;
    // Strip the last component: ".key" or "[k]".
    const std::size_t dot = p.find_last_of(".[");
    p = dot == std::string::npos ? std::string() : p.substr(0, dot);
  }
}

std::string JsonLocations::Where(const std::string& source, const std::string& path) const {
  const int line = Line(path);
  return line > 0 ? source + ":" + std::to_string(line) : source;
}

int JsonLocations::LineOfOffset(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < text.size() && i < offset; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

}  // namespace ikopt
