// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "io/bvh.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_set>

namespace ikopt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kDegPerRad = 180.0 / kPi;

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

// A whitespace-separated token and the 1-based line it is on.
struct Token {
  std::string_view text;
  int line = 0;
};

// Splits text into tokens. Line breaks are \n, \r\n or a lone \r. Returns the number of lines.
int Tokenize(std::string_view text, std::vector<Token>* tokens) {
  int line = 1;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < n && text[i + 1] == '\n') ++i;
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
      ++i;
    } else {
      const size_t start = i;
      while (i < n && text[i] != ' ' && text[i] != '\t' && text[i] != '\n' && text[i] != '\r' &&
             text[i] != '\f' && text[i] != '\v') {
        ++i;
      }
      tokens->push_back({text.substr(start, i - start), line});
    }
  }
  return line;
}

enum class NumberStatus { kOk, kNotANumber, kNotFinite, kOutOfRange };

// Locale-independent parse of a whole token as a decimal floating-point number.
NumberStatus ParseNumber(std::string_view s, double* value) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty() || s[0] == '+') return NumberStatus::kNotANumber;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || ptr != s.data() + s.size()) return NumberStatus::kNotANumber;
  if (!std::isfinite(*value)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

std::string Quote(std::string_view s) {
  constexpr size_t kMax = 40;
  std::string q = "'";
  q += s.size() > kMax ? std::string(s.substr(0, kMax)) + "..." : std::string(s);
  q += "'";
  return q;
}

std::string NumberError(NumberStatus status, std::string_view token) {
  switch (status) {
    case NumberStatus::kNotANumber:
      return Quote(token) + " is not a number";
    case NumberStatus::kNotFinite:
      return "value " + Quote(token) + " is NaN or infinite";
    case NumberStatus::kOutOfRange:
      return "value " + Quote(token) + " is out of range";
    case NumberStatus::kOk:
      break;
  }
  return "";
}

std::optional<MotionChannel> ParseChannel(std::string_view s) {
  static constexpr MotionChannel kAll[] = {MotionChannel::kXposition, MotionChannel::kYposition,
                                           MotionChannel::kZposition, MotionChannel::kXrotation,
                                           MotionChannel::kYrotation, MotionChannel::kZrotation};
  for (MotionChannel c : kAll) {
    const std::string_view name = MotionChannelName(c);
    if (name.size() == s.size() && std::equal(s.begin(), s.end(), name.begin(), [](char a, char b) {
          return std::tolower(static_cast<unsigned char>(a)) ==
                 std::tolower(static_cast<unsigned char>(b));
        })) {
      return c;
    }
  }
  return std::nullopt;
}

// Iterative parser over the token stream.
class Parser {
 public:
  Parser(std::string_view text, std::string source, const BvhReadOptions& options)
      : source_(std::move(source)), options_(options) {
    num_lines_ = Tokenize(text, &tokens_);
  }

  Expected<Motion> Parse() {
    if (!(std::isfinite(options_.length_scale) && options_.length_scale > 0.0)) {
      return Error(0, "length_scale must be finite and > 0");
    }
    if (options_.max_depth < 1) return Error(0, "max_depth must be >= 1");
    clip_.length_scale = options_.length_scale;
    if (!ParseHierarchy()) return Expected<Motion>::Error(error_);
    if (!ParseMotion()) return Expected<Motion>::Error(error_);
    return std::move(clip_);
  }

 private:
  // An open block: a joint (index into clip_.joints) or an End Site of a joint.
  struct Block {
    int joint = -1;
    bool end_site = false;
    bool has_offset = false;
    bool has_channels = false;
    bool has_children = false;
    int line = 0;  // line of the keyword
  };

  Expected<Motion> Error(int line, const std::string& what) {
    return Expected<Motion>::Error(Message(line, what));
  }
  std::string Message(int line, const std::string& what) const {
    return source_ + ":" + std::to_string(line) + ": " + what;
  }
  bool Fail(int line, const std::string& what) {
    error_ = Message(line, what);
    return false;
  }
  bool AtEnd() const { return pos_ >= tokens_.size(); }
  int LastLine() const { return tokens_.empty() ? 1 : std::max(tokens_.back().line, num_lines_); }
  int CurrentLine() const { return AtEnd() ? LastLine() : tokens_[pos_].line; }
  std::string JointWhere(int j) const { return "joint '" + clip_.joints[j].name + "'"; }
  std::string BlockWhere(const Block& b) const {
    return b.end_site ? "End Site of " + JointWhere(b.joint) : JointWhere(b.joint);
  }

  // Reads `count` numbers for a keyword; `what` names it in messages.
  bool ReadNumbers(int count, const std::string& what, double* out) {
    for (int k = 0; k < count; ++k) {
      if (AtEnd()) {
        return Fail(LastLine(), "truncated file: " + what + " expects " + std::to_string(count) +
                                    " numbers, found " + std::to_string(k));
      }
      const Token& t = tokens_[pos_];
      const NumberStatus st = ParseNumber(t.text, &out[k]);
      if (st != NumberStatus::kOk) {
        return Fail(t.line, what + ": " + NumberError(st, t.text) + " (expects " +
                                std::to_string(count) + " numbers)");
      }
      ++pos_;
    }
    return true;
  }

  // Reads a non-negative integer token.
  bool ReadCount(const std::string& what, long long max, long long* out) {
    if (AtEnd()) return Fail(LastLine(), "truncated file: " + what + " expects a count");
    const Token& t = tokens_[pos_];
    const auto [ptr, ec] = std::from_chars(t.text.data(), t.text.data() + t.text.size(), *out);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && *out > max)) {
      return Fail(t.line, what + ": count " + Quote(t.text) + " is too large (max " +
                              std::to_string(max) + ")");
    }
    if (ec != std::errc() || ptr != t.text.data() + t.text.size() || *out < 0) {
      return Fail(t.line, what + ": " + Quote(t.text) + " is not a non-negative integer");
    }
    ++pos_;
    return true;
  }

  bool ExpectOpenBrace(const std::string& where) {
    if (AtEnd()) return Fail(LastLine(), "truncated file: expected '{' after " + where);
    const Token& t = tokens_[pos_];
    if (t.text != "{")
      return Fail(t.line, "expected '{' after " + where + ", found " + Quote(t.text));
    ++pos_;
    return true;
  }

  bool OpenJoint(const Token& keyword, int parent) {
    // The name is the rest of the keyword's line, up to an optional '{'.
    std::string name;
    bool brace = false;
    while (!AtEnd() && tokens_[pos_].line == keyword.line) {
      std::string_view t = tokens_[pos_].text;
      if (t == "{") {
        brace = true;
        ++pos_;
        break;
      }
      if (t.size() > 1 && t.back() == '{') {  // "Hips{"
        t.remove_suffix(1);
        brace = true;
      }
      if (!name.empty()) name += ' ';
      name += t;
      ++pos_;
      if (brace) break;
    }
    if (name.empty()) return Fail(keyword.line, std::string(keyword.text) + " without a name");
    if (!IsValidMotionJointName(name)) {
      return Fail(keyword.line,
                  "joint name " + Quote(name) + " contains a brace or a control character");
    }
    if (!names_.insert(name).second) {
      return Fail(keyword.line, "duplicate joint name " + Quote(name));
    }
    if (static_cast<int>(stack_.size()) >= options_.max_depth) {
      return Fail(keyword.line, "hierarchy nested deeper than " +
                                    std::to_string(options_.max_depth) + " levels at joint " +
                                    Quote(name));
    }
    MotionJoint j;
    j.name = name;
    j.parent = parent;
    j.first_channel = num_channels_;
    clip_.joints.push_back(std::move(j));
    Block b;
    b.joint = static_cast<int>(clip_.joints.size()) - 1;
    b.line = keyword.line;
    if (!brace && !ExpectOpenBrace(JointWhere(b.joint))) return false;
    stack_.push_back(b);
    return true;
  }

  bool ParseHierarchy() {
    if (AtEnd()) return Fail(1, "empty file: expected HIERARCHY");
    if (tokens_[pos_].text != "HIERARCHY") {
      return Fail(tokens_[pos_].line,
                  "expected HIERARCHY at the start, found " + Quote(tokens_[pos_].text));
    }
    ++pos_;
    while (!AtEnd()) {
      const Token t = tokens_[pos_++];
      if (t.text == "ROOT") {
        if (!stack_.empty()) {
          return Fail(t.line, "ROOT inside " + BlockWhere(stack_.back()) + " (missing '}'?)");
        }
        if (!OpenJoint(t, -1)) return false;
      } else if (t.text == "JOINT") {
        if (stack_.empty()) return Fail(t.line, "JOINT outside a ROOT");
        Block& top = stack_.back();
        if (top.end_site) return Fail(t.line, "JOINT inside an End Site");
        if (!top.has_offset) return Fail(t.line, JointWhere(top.joint) + ": JOINT before OFFSET");
        top.has_children = true;
        if (!OpenJoint(t, top.joint)) return false;
      } else if (t.text == "End") {
        if (AtEnd() || tokens_[pos_].text != "Site") {
          return Fail(t.line, "expected 'End Site'");
        }
        ++pos_;
        if (stack_.empty()) return Fail(t.line, "End Site outside a ROOT");
        Block& top = stack_.back();
        if (top.end_site) return Fail(t.line, "End Site inside an End Site");
        if (!top.has_offset) {
          return Fail(t.line, JointWhere(top.joint) + ": End Site before OFFSET");
        }
        if (clip_.joints[top.joint].end_m) {
          return Fail(t.line, JointWhere(top.joint) + ": second End Site");
        }
        top.has_children = true;
        if (static_cast<int>(stack_.size()) >= options_.max_depth) {
          return Fail(t.line, "hierarchy nested deeper than " + std::to_string(options_.max_depth) +
                                  " levels");
        }
        Block b;
        b.joint = top.joint;
        b.end_site = true;
        b.line = t.line;
        if (!ExpectOpenBrace("End Site")) return false;
        stack_.push_back(b);
      } else if (t.text == "OFFSET") {
        if (stack_.empty()) return Fail(t.line, "OFFSET outside a joint");
        Block& top = stack_.back();
        if (top.has_offset) return Fail(t.line, BlockWhere(top) + ": second OFFSET");
        if (top.has_children) {
          return Fail(t.line, BlockWhere(top) + ": OFFSET after a child joint");
        }
        double v[3];
        if (!ReadNumbers(3, "OFFSET of " + BlockWhere(top), v)) return false;
        const Eigen::Vector3d off(v[0], v[1], v[2]);
        MotionJoint& j = clip_.joints[top.joint];
        if (top.end_site) {
          j.end_m = off * clip_.length_scale;
        } else {
          j.offset_m = off * clip_.length_scale;
        }
        top.has_offset = true;
      } else if (t.text == "CHANNELS") {
        if (stack_.empty()) return Fail(t.line, "CHANNELS outside a joint");
        Block& top = stack_.back();
        if (top.end_site) return Fail(t.line, "CHANNELS in an End Site");
        if (top.has_channels) return Fail(t.line, BlockWhere(top) + ": second CHANNELS");
        if (top.has_children) {
          return Fail(t.line, BlockWhere(top) + ": CHANNELS after a child joint");
        }
        long long n = 0;
        if (!ReadCount("CHANNELS of " + BlockWhere(top), 6, &n)) return false;
        MotionJoint& j = clip_.joints[top.joint];
        for (long long k = 0; k < n; ++k) {
          if (AtEnd()) {
            return Fail(LastLine(), "truncated file: CHANNELS of " + BlockWhere(top) + " lists " +
                                        std::to_string(k) + " of " + std::to_string(n) +
                                        " channels");
          }
          const Token& c = tokens_[pos_++];
          const auto ch = ParseChannel(c.text);
          if (!ch) {
            return Fail(c.line, "CHANNELS of " + BlockWhere(top) + ": unknown channel " +
                                    Quote(c.text) + " (CHANNELS " + std::to_string(n) +
                                    " expects that many of Xposition, Yposition, Zposition, "
                                    "Xrotation, Yrotation, Zrotation)");
          }
          if (std::find(j.channels.begin(), j.channels.end(), *ch) != j.channels.end()) {
            return Fail(c.line,
                        "CHANNELS of " + BlockWhere(top) + ": duplicate channel " + Quote(c.text));
          }
          j.channels.push_back(*ch);
        }
        j.first_channel = num_channels_;
        num_channels_ += static_cast<int>(n);
        top.has_channels = true;
      } else if (t.text == "}") {
        if (stack_.empty()) return Fail(t.line, "unmatched '}'");
        const Block top = stack_.back();
        if (!top.has_offset) return Fail(t.line, BlockWhere(top) + " has no OFFSET");
        stack_.pop_back();
      } else if (t.text == "MOTION") {
        if (!stack_.empty()) {
          return Fail(t.line, "MOTION inside " + BlockWhere(stack_.back()) + " (missing '}')");
        }
        if (clip_.joints.empty()) return Fail(t.line, "MOTION before any ROOT");
        return true;
      } else if (t.text == "Frames:" && stack_.empty()) {
        return Fail(t.line, "missing MOTION before 'Frames:'");
      } else if (t.text == "HIERARCHY") {
        return Fail(t.line, "second HIERARCHY");
      } else {
        return Fail(t.line, "unknown keyword " + Quote(t.text) +
                                (stack_.empty() ? "" : " in " + BlockWhere(stack_.back())));
      }
    }
    if (!stack_.empty()) {
      return Fail(LastLine(), "truncated file: end of file inside " + BlockWhere(stack_.back()) +
                                  " opened on line " + std::to_string(stack_.back().line));
    }
    if (clip_.joints.empty()) return Fail(LastLine(), "no ROOT in HIERARCHY");
    return Fail(LastLine(), "missing MOTION section after the hierarchy");
  }

  bool ParseMotion() {
    // Frames: N
    if (AtEnd()) return Fail(LastLine(), "truncated file: expected 'Frames:' after MOTION");
    if (tokens_[pos_].text != "Frames:") {
      return Fail(tokens_[pos_].line, "expected 'Frames:', found " + Quote(tokens_[pos_].text));
    }
    ++pos_;
    long long frames = 0;
    if (!ReadCount("Frames:", 100'000'000, &frames)) return false;
    // Frame Time: t
    if (AtEnd()) return Fail(LastLine(), "truncated file: expected 'Frame Time:'");
    if (tokens_[pos_].text != "Frame" || pos_ + 1 >= tokens_.size() ||
        tokens_[pos_ + 1].text != "Time:") {
      return Fail(tokens_[pos_].line, "expected 'Frame Time:', found " + Quote(tokens_[pos_].text));
    }
    pos_ += 2;
    double dt = 0.0;
    if (!ReadNumbers(1, "Frame Time:", &dt)) return false;
    if (!(dt > 0.0)) return Fail(tokens_[pos_ - 1].line, "Frame Time: must be > 0");
    clip_.frame_time = dt;
    const int time_line = tokens_[pos_ - 1].line;
    if (!AtEnd() && tokens_[pos_].line == time_line) {
      return Fail(time_line, "unexpected " + Quote(tokens_[pos_].text) + " after Frame Time:");
    }

    // Frame lines: one frame per line, exactly num_channels values.
    const int nc = num_channels_;
    std::vector<int> channel_joint(nc);
    std::vector<MotionChannel> channel_kind(nc);
    for (int j = 0; j < clip_.num_joints(); ++j) {
      const MotionJoint& bj = clip_.joints[j];
      for (size_t k = 0; k < bj.channels.size(); ++k) {
        channel_joint[bj.first_channel + k] = j;
        channel_kind[bj.first_channel + k] = bj.channels[k];
      }
    }
    std::vector<double> values;
    long long read = 0;
    while (!AtEnd()) {
      const int line = tokens_[pos_].line;
      size_t end = pos_;
      while (end < tokens_.size() && tokens_[end].line == line) ++end;
      const size_t count = end - pos_;
      if (read >= frames) {
        return Fail(line, "more frames than 'Frames: " + std::to_string(frames) + "'");
      }
      if (static_cast<long long>(count) != nc) {
        return Fail(line, "frame " + std::to_string(read) + ": expected " + std::to_string(nc) +
                              " values, found " + std::to_string(count));
      }
      for (int c = 0; c < nc; ++c) {
        const Token& t = tokens_[pos_ + c];
        double v = 0.0;
        const NumberStatus st = ParseNumber(t.text, &v);
        if (st != NumberStatus::kOk) {
          return Fail(line, "frame " + std::to_string(read) + ", channel " + std::to_string(c) +
                                " (" + JointWhere(channel_joint[c]) + " " +
                                MotionChannelName(channel_kind[c]) +
                                "): " + NumberError(st, t.text));
        }
        values.push_back(IsPositionChannel(channel_kind[c]) ? v * clip_.length_scale
                                                            : v * kRadPerDeg);
      }
      pos_ = end;
      ++read;
    }
    if (read < frames && nc > 0) {
      return Fail(LastLine(), "truncated file: 'Frames: " + std::to_string(frames) + "' but only " +
                                  std::to_string(read) + " frame lines");
    }
    if (nc == 0) read = frames;  // frame lines of zero values are blank
    clip_.values.resize(read, nc);
    for (long long f = 0; f < read; ++f) {
      for (int c = 0; c < nc; ++c) clip_.values(f, c) = values[f * nc + c];
    }
    return true;
  }

  std::string source_;
  BvhReadOptions options_;
  std::vector<Token> tokens_;
  int num_lines_ = 0;
  size_t pos_ = 0;
  Motion clip_;
  std::vector<Block> stack_;
  std::unordered_set<std::string> names_;
  int num_channels_ = 0;
  std::string error_;
};

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void AppendNumber(double v, int digits, std::string* out) {
  char buf[64];
  const auto [ptr, ec] =
      std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, digits);
  if (ec != std::errc()) Fail("bvh writer: cannot format a number");  // not reachable
  out->append(buf, ptr);
}

}  // namespace

Expected<Motion> ReadBvhString(const std::string& text, const std::string& source_name,
                               const BvhReadOptions& options) {
  Parser parser(text, source_name, options);
  return parser.Parse();
}

Expected<Motion> ReadBvhFile(const std::string& path, const BvhReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<Motion>::Error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Expected<Motion>::Error(path + ": read error");
  return ReadBvhString(ss.str(), BaseName(path), options);
}

std::string WriteBvhString(const Motion& clip, const BvhWriteOptions& options) {
  if (options.significant_digits < 1 || options.significant_digits > 17) {
    Fail("significant_digits must be in 1..17");
  }
  ValidateMotion(clip);
  const int digits = options.significant_digits;
  const double inv_scale = 1.0 / clip.length_scale;
  std::string out = "HIERARCHY\n";
  auto indent = [&out](size_t depth) { out.append(depth, '\t'); };
  auto write_vec = [&](const Eigen::Vector3d& v) {
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      AppendNumber(v[k] * inv_scale, digits, &out);
    }
    out += '\n';
  };
  std::vector<int> open;
  auto close = [&]() {
    const MotionJoint& j = clip.joints[open.back()];
    const size_t depth = open.size();
    if (j.end_m) {
      indent(depth);
      out += "End Site\n";
      indent(depth);
      out += "{\n";
      indent(depth + 1);
      out += "OFFSET";
      write_vec(*j.end_m);
      indent(depth);
      out += "}\n";
    }
    indent(depth - 1);
    out += "}\n";
    open.pop_back();
  };
  for (int i = 0; i < clip.num_joints(); ++i) {
    const MotionJoint& j = clip.joints[i];
    while (!open.empty() && open.back() != j.parent) close();
    const size_t depth = open.size();
    indent(depth);
    out += j.parent < 0 ? "ROOT " : "JOINT ";
    out += j.name;
    out += '\n';
    indent(depth);
    out += "{\n";
    indent(depth + 1);
    out += "OFFSET";
    write_vec(j.offset_m);
    indent(depth + 1);
    out += "CHANNELS " + std::to_string(j.channels.size());
    for (MotionChannel c : j.channels) {
      out += ' ';
      out += MotionChannelName(c);
    }
    out += '\n';
    open.push_back(i);
  }
  while (!open.empty()) close();

  out += "MOTION\nFrames: " + std::to_string(clip.num_frames()) + "\nFrame Time: ";
  AppendNumber(clip.frame_time, digits, &out);
  out += '\n';
  std::vector<bool> is_position(clip.values.cols());
  for (const MotionJoint& j : clip.joints) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      is_position[j.first_channel + k] = IsPositionChannel(j.channels[k]);
    }
  }
  for (int f = 0; f < clip.num_frames(); ++f) {
    for (int c = 0; c < clip.values.cols(); ++c) {
      if (c > 0) out += ' ';
      const double v = clip.values(f, c);
      AppendNumber(is_position[c] ? v * inv_scale : v * kDegPerRad, digits, &out);
    }
    out += '\n';
  }
  return out;
}

Expected<bool> WriteBvhFile(const Motion& clip, const std::string& path,
                            const BvhWriteOptions& options) {
  const std::string text = WriteBvhString(clip, options);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Expected<bool>::Error(path + ": cannot open file for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) return Expected<bool>::Error(path + ": write error");
  return true;
}

}  // namespace ikopt
