// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/json_document.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

namespace ikopt {
namespace {

using json = nlohmann::json;

// A place in the text: the line and the JSON path of a value.
struct Spot {
  int line = 0;
  std::string path;
};

// True unless nlohmann refuses `token` as a number beyond the double range: its own verdict, so
// that the scan below finds exactly the number the parser stopped at.
bool InDoubleRange(const std::string& token) {
  try {
    const json number = json::parse(token);
    (void)number;
  } catch (const json::out_of_range&) {
    return false;
  } catch (const json::exception&) {
  }
  return true;
}

void AppendUtf8(unsigned cp, std::string* out) {
  if (cp < 0x80) {
    *out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    *out += static_cast<char>(0xC0 | (cp >> 6));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    *out += static_cast<char>(0xE0 | (cp >> 12));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    *out += static_cast<char>(0xF0 | (cp >> 18));
    *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The second pass over a text nlohmann has parsed (or has stopped in): records the line of every
// value and its place below its container, and finds what nlohmann does not report with a
// position. A loop over an explicit stack of open containers (no recursion), which stops at the
// depth limit: work and memory are linear in the text. Keys are decoded as nlohmann decodes them
// (escapes, \u surrogate pairs), so that they compare as the parser's keys do.
// It accepts what nlohmann accepts with comments on; on other text it stops where the text goes
// wrong (nlohmann has reported that text's error already).
class LineScan {
 public:
  LineScan(const std::string& text, bool check_numbers, std::vector<int>* line,
           std::unordered_map<std::string, int>* child)
      : s_(text), check_numbers_(check_numbers), line_of_(line), child_(child) {}

  void Run() {
    if (s_.compare(0, 3, "\xEF\xBB\xBF") == 0) i_ = 3;  // a UTF-8 byte order mark
    std::vector<Open> open;
    int parent = -1;    // the container of the value about to start (-1: none, the root)
    std::string child;  // that value's entry in child_
    int key_line = 0;   // the line of its key
    bool want_value = true;
    while (SkipSpace(), i_ < s_.size()) {
      const char c = s_[i_];
      if (want_value) {
        if (!StartsValue(c)) return;
        const int v = Add(parent, std::move(child), key_line);
        if (c == '{' || c == '[') {
          if (open.size() >= static_cast<size_t>(JsonDocument::kMaxDepth)) {
            too_deep = Spot{line_, ""};
            return;
          }
          ++i_;
          open.push_back({v, c == '{', 0, path_.size()});
          SkipSpace();
          if (i_ < s_.size() && s_[i_] == (c == '{' ? '}' : ']')) {
            ++i_;
            open.pop_back();
            want_value = false;
          } else if (!Next(&open.back(), &parent, &child, &key_line)) {
            return;
          }
          continue;
        }
        if (c == '"') {
          (void)String(false);
        } else if (!Scalar()) {
          return;
        }
        want_value = false;
        continue;
      }
      // After a value: a comma or the end of the innermost open container.
      if (open.empty()) return;
      if (c == ',') {
        ++i_;
        if (!Next(&open.back(), &parent, &child, &key_line)) return;
        want_value = true;
      } else if (c == (open.back().object ? '}' : ']')) {
        ++i_;
        open.pop_back();
      } else {
        return;
      }
    }
  }

  std::optional<Spot> too_deep;      // the first container beyond the depth limit
  std::optional<Spot> duplicate;     // the first key seen twice in one object
  std::optional<Spot> out_of_range;  // the first number beyond the double range (check_numbers)

 private:
  struct Open {
    int value;
    bool object;
    int count;         // elements so far (arrays)
    size_t path_size;  // length of the container's path in path_
  };

  static bool StartsValue(char c) {
    return c == '{' || c == '[' || c == '"' || c == '-' || c == 't' || c == 'f' || c == 'n' ||
           std::isdigit(static_cast<unsigned char>(c));
  }

  // Records a value starting here, below `parent` as `child`.
  int Add(int parent, std::string child, int key_line) {
    const int v = static_cast<int>(line_of_->size());
    line_of_->push_back(line_);
    if (parent >= 0 && !child_->emplace(std::move(child), v).second && !duplicate) {
      duplicate = Spot{key_line, path_};
    }
    return v;
  }

  // Reads up to the next member's value (a key and ':') or element of `top`; sets the place of
  // that value, and its path in path_.
  bool Next(Open* top, int* parent, std::string* child, int* key_line) {
    SkipSpace();
    *parent = top->value;
    path_.resize(top->path_size);
    if (top->object) {
      if (i_ >= s_.size() || s_[i_] != '"') return false;
      *key_line = line_;
      const std::string key = String(true);
      SkipSpace();
      if (i_ >= s_.size() || s_[i_] != ':') return false;
      ++i_;
      if (!path_.empty()) path_ += '.';
      path_ += key;
      *child = std::to_string(top->value) + '.' + key;
    } else {
      const std::string k = std::to_string(top->count++);
      path_ += '[' + k + ']';
      *child = std::to_string(top->value) + '[' + k;
    }
    return true;
  }

  // A number or a literal (true, false, null); false to stop the scan.
  bool Scalar() {
    const size_t start = i_;
    constexpr std::string_view kEnds = ",:[]{}\"/";
    while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_])) &&
           kEnds.find(s_[i_]) == std::string_view::npos) {
      ++i_;
    }
    const char c = s_[start];
    if (check_numbers_ && (c == '-' || std::isdigit(static_cast<unsigned char>(c))) &&
        !InDoubleRange(s_.substr(start, i_ - start))) {
      out_of_range = Spot{line_, path_};
      return false;
    }
    return true;
  }

  // Skips whitespace and comments, counting lines.
  void SkipSpace() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      const char d = i_ + 1 < s_.size() ? s_[i_ + 1] : '\0';
      if (c == '\n') {
        ++line_;
        ++i_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
      } else if (c == '/' && d == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      } else if (c == '/' && d == '*') {
        i_ += 2;
        while (i_ < s_.size() && !(s_[i_] == '*' && i_ + 1 < s_.size() && s_[i_ + 1] == '/')) {
          line_ += s_[i_] == '\n';
          ++i_;
        }
        i_ = std::min(s_.size(), i_ + 2);
      } else {
        return;
      }
    }
  }

  // Four hex digits at i_ as a number (advancing), or -1.
  long Hex4() {
    if (i_ + 4 > s_.size()) return -1;
    long v = 0;
    for (int k = 0; k < 4; ++k) {
      const char h = s_[i_ + k];
      const int d = std::isdigit(static_cast<unsigned char>(h)) ? h - '0'
                    : (h >= 'a' && h <= 'f')                    ? h - 'a' + 10
                    : (h >= 'A' && h <= 'F')                    ? h - 'A' + 10
                                                                : -1;
      if (d < 0) return -1;
      v = v * 16 + d;
    }
    i_ += 4;
    return v;
  }

  // The string starting at the quote at i_, decoded when `decode` (keys), else only skipped.
  std::string String(bool decode) {
    std::string out;
    ++i_;  // the opening quote
    while (i_ < s_.size() && s_[i_] != '"') {
      const char c = s_[i_++];
      if (c == '\n') ++line_;
      if (c != '\\' || i_ >= s_.size()) {
        if (decode) out += c;
        continue;
      }
      const char e = s_[i_++];
      if (!decode) continue;
      switch (e) {
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          long cp = Hex4();
          if (cp < 0) break;
          if (cp >= 0xD800 && cp <= 0xDBFF && s_.compare(i_, 2, "\\u") == 0) {
            i_ += 2;
            const long low = Hex4();
            if (low >= 0xDC00 && low <= 0xDFFF)
              cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          AppendUtf8(static_cast<unsigned>(cp), &out);
          break;
        }
        default:
          out += e;  // \" \\ \/
      }
    }
    if (i_ < s_.size()) ++i_;  // the closing quote
    return out;
  }

  const std::string& s_;
  const bool check_numbers_;
  std::vector<int>* line_of_;
  std::unordered_map<std::string, int>* child_;
  size_t i_ = 0;
  int line_ = 1;
  std::string path_;  // of the value being read
};

// Builds the value as nlohmann's own parser does (a SAX handler of json::sax_parse), and ends
// the parse at the first container beyond the depth limit: a 10⁵-deep text is not read further.
// Keeps nlohmann's errors with their position (a number beyond the double range has none in the
// exception it would throw).
class Builder {
 public:
  explicit Builder(json* root) : root_(root) {}

  bool null() { return Put(nullptr); }
  bool boolean(bool v) { return Put(v); }
  bool number_integer(json::number_integer_t v) { return Put(v); }
  bool number_unsigned(json::number_unsigned_t v) { return Put(v); }
  bool number_float(json::number_float_t v, const json::string_t&) { return Put(v); }
  bool string(json::string_t& v) { return Put(std::move(v)); }
  bool binary(json::binary_t& v) { return Put(json::binary(std::move(v))); }
  bool start_object(std::size_t) { return Open(json::object()); }
  bool start_array(std::size_t) { return Open(json::array()); }
  bool key(json::string_t& k) {
    key_ = std::move(k);
    return true;
  }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }
  template <typename Exception>
  bool parse_error(std::size_t position, const std::string&, const Exception& e) {
    error_id = e.id;
    error_position = position;
    error_what = e.what();
    return false;
  }

  bool too_deep = false;
  int error_id = 0;  // nlohmann's exception id: 101... syntax, 406 a number out of range
  std::size_t error_position = 0;  // characters read, the offending one included
  std::string error_what;

 private:
  // Adds `v` where the parse is (the root, the next element, the member of the last key); a
  // key given twice keeps the last value, as nlohmann does (the scan reports it).
  json* Place(json v) {
    if (open_.empty()) {
      *root_ = std::move(v);
      return root_;
    }
    json& container = *open_.back();
    if (container.is_array()) {
      container.push_back(std::move(v));
      return &container.back();
    }
    json& member = container[key_];
    member = std::move(v);
    return &member;
  }
  bool Put(json v) {
    Place(std::move(v));
    return true;
  }
  bool Open(json v) {
    if (open_.size() >= static_cast<std::size_t>(JsonDocument::kMaxDepth)) {
      too_deep = true;
      return false;
    }
    open_.push_back(Place(std::move(v)));
    return true;
  }
  bool Close() {
    open_.pop_back();
    return true;
  }

  json* root_;
  std::vector<json*> open_;  // the open containers, outermost first
  std::string key_;
};

// "[json.exception.parse_error.101] parse error at line 2, column 7: syntax error while ..."
// without the id and the position (the caller words those).
std::string Description(const std::string& what) {
  const size_t id = what.find("] ");
  const std::string rest = id == std::string::npos ? what : what.substr(id + 2);
  const size_t colon = rest.find(": ");
  return colon == std::string::npos ? rest : rest.substr(colon + 2);
}

std::string SyntaxError(const std::string& text, const std::string& source, const Builder& b) {
  // The characters read, the offending one included (the text's size + 1 at its end): the
  // 0-based offset of that character.
  const size_t at = std::min<size_t>(b.error_position > 0 ? b.error_position - 1 : 0, text.size());
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return JsonMessage(source, line, "",
                     "invalid JSON at column " + std::to_string(at - line_start + 1) + ": " +
                         Description(b.error_what));
}

}  // namespace

std::string JsonMessage(const std::string& source, int line, const std::string& path,
                        const std::string& what) {
  std::string out = source;
  if (line > 0) out += ":" + std::to_string(line);
  out += ": ";
  if (!path.empty()) out += path + ": ";
  return out + what;
}

Expected<JsonDocument> JsonDocument::Parse(const std::string& text, const std::string& source) {
  using E = Expected<JsonDocument>;
  JsonDocument doc;
  doc.source_ = source;
  Builder builder(&doc.root_);
  const bool parsed = json::sax_parse(text, &builder, json::input_format_t::json, /*strict=*/true,
                                      /*ignore_comments=*/true);
  const bool too_deep = builder.too_deep;
  const bool out_of_range = builder.error_id == 406;  // "number overflow parsing '1e999'"
  if (!parsed && !too_deep && !out_of_range) return E::Error(SyntaxError(text, source, builder));
  LineScan scan(text, out_of_range, &doc.line_, &doc.child_);
  scan.Run();
  if (too_deep) {
    return E::Error(JsonMessage(source, scan.too_deep ? scan.too_deep->line : 0, "",
                                "nesting deeper than " + std::to_string(kMaxDepth) + " levels"));
  }
  if (out_of_range) {
    const Spot at = scan.out_of_range.value_or(Spot{});
    return E::Error(JsonMessage(source, at.line, at.path, "number out of range"));
  }
  if (scan.duplicate) {
    return E::Error(
        JsonMessage(source, scan.duplicate->line, scan.duplicate->path, "duplicate key"));
  }
  return doc;
}

int JsonDocument::Line(const std::string& path) const {
  if (line_.empty()) return 0;
  int value = 0;
  size_t i = 0;
  while (i < path.size()) {
    int next = -1;
    size_t end = i;
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos) break;
      const auto it = child_.find(std::to_string(value) + path.substr(i, close - i));
      if (it != child_.end()) {
        next = it->second;
        end = close + 1;
      }
    } else {
      if (i > 0 && path[i] != '.') break;
      const size_t start = i > 0 ? i + 1 : 0;  // a member of the root has no '.' before it
      // The key runs to the next '.' or '[', or beyond when a key holds one: the longest key
      // present wins.
      const std::string prefix = std::to_string(value) + '.';
      for (size_t stop = path.size(); stop > start;) {
        const auto it = child_.find(prefix + path.substr(start, stop - start));
        if (it != child_.end()) {
          next = it->second;
          end = stop;
          break;
        }
        stop = path.find_last_of(".[", stop - 1);
        if (stop == std::string::npos) break;
      }
    }
    if (next < 0) break;  // not in the text (a missing key): its nearest ancestor
    value = next;
    i = end;
  }
  return line_[value];
}

std::string JsonDocument::Where(const std::string& path) const {
  const int line = Line(path);
  return line > 0 ? source_ + ":" + std::to_string(line) : source_;
}

std::string JsonDocument::Message(const std::string& path, const std::string& what) const {
  return JsonMessage(source_, Line(path), path, what);
}

Expected<std::string> ReadJsonText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<std::string>::Error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Expected<std::string>::Error(path + ": read error");
  return ss.str();
}

}  // namespace ikopt
