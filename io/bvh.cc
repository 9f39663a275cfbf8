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

std::optional<BvhChannel> ParseChannel(std::string_view s) {
  static constexpr BvhChannel kAll[] = {BvhChannel::kXposition, BvhChannel::kYposition,
                                        BvhChannel::kZposition, BvhChannel::kXrotation,
                                        BvhChannel::kYrotation, BvhChannel::kZrotation};
  for (BvhChannel c : kAll) {
    const std::string_view name = BvhChannelName(c);
    if (name.size() == s.size() && std::equal(s.begin(), s.end(), name.begin(), [](char a, char b) {
          return std::tolower(static_cast<unsigned char>(a)) ==
                 std::tolower(static_cast<unsigned char>(b));
        })) {
      return c;
    }
  }
  return std::nullopt;
}

bool ValidName(const std::string& name) {
  if (name.empty() || name.front() == ' ' || name.back() == ' ') return false;
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (c < 0x20 || c == 0x7f || c == '{' || c == '}') return false;
    if (c == ' ' && name[i + 1] == ' ') return false;  // would not read back as written
  }
  return true;
}

// Iterative parser over the token stream.
class Parser {
 public:
  Parser(std::string_view text, std::string source, const BvhReadOptions& options)
      : source_(std::move(source)), options_(options) {
    num_lines_ = Tokenize(text, &tokens_);
  }

  Expected<BvhClip> Parse() {
    if (!(std::isfinite(options_.length_scale) && options_.length_scale > 0.0)) {
      return Error(0, "length_scale must be finite and > 0");
    }
    if (options_.max_depth < 1) return Error(0, "max_depth must be >= 1");
    clip_.length_scale = options_.length_scale;
    if (!ParseHierarchy()) return Expected<BvhClip>::Error(error_);
    if (!ParseMotion()) return Expected<BvhClip>::Error(error_);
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

  Expected<BvhClip> Error(int line, const std::string& what) {
    return Expected<BvhClip>::Error(Message(line, what));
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
    if (!ValidName(name)) {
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
    BvhJoint j;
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
        if (clip_.joints[top.joint].end_file) {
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
        BvhJoint& j = clip_.joints[top.joint];
        if (top.end_site) {
          j.end_file = off;
          j.end_m = off * clip_.length_scale;
        } else {
          j.offset_file = off;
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
        BvhJoint& j = clip_.joints[top.joint];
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
    std::vector<BvhChannel> channel_kind(nc);
    for (int j = 0; j < clip_.num_joints(); ++j) {
      const BvhJoint& bj = clip_.joints[j];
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
                                BvhChannelName(channel_kind[c]) + "): " + NumberError(st, t.text));
        }
        values.push_back(IsBvhPositionChannel(channel_kind[c]) ? v * clip_.length_scale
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
    clip_.motion.resize(read, nc);
    for (long long f = 0; f < read; ++f) {
      for (int c = 0; c < nc; ++c) clip_.motion(f, c) = values[f * nc + c];
    }
    return true;
  }

  std::string source_;
  BvhReadOptions options_;
  std::vector<Token> tokens_;
  int num_lines_ = 0;
  size_t pos_ = 0;
  BvhClip clip_;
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

const char* BvhChannelName(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition:
      return "Xposition";
    case BvhChannel::kYposition:
      return "Yposition";
    case BvhChannel::kZposition:
      return "Zposition";
    case BvhChannel::kXrotation:
      return "Xrotation";
    case BvhChannel::kYrotation:
      return "Yrotation";
    case BvhChannel::kZrotation:
      return "Zrotation";
  }
  return "unknown";
}

bool IsBvhPositionChannel(BvhChannel channel) {
  return channel == BvhChannel::kXposition || channel == BvhChannel::kYposition ||
         channel == BvhChannel::kZposition;
}

int BvhChannelAxis(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition:
    case BvhChannel::kXrotation:
      return 0;
    case BvhChannel::kYposition:
    case BvhChannel::kYrotation:
      return 1;
    case BvhChannel::kZposition:
    case BvhChannel::kZrotation:
      return 2;
  }
  return 0;
}

int BvhClip::num_channels() const {
  int n = 0;
  for (const BvhJoint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

std::optional<int> BvhClip::FindJoint(const std::string& name) const {
  for (int j = 0; j < num_joints(); ++j) {
    if (joints[j].name == name) return j;
  }
  return std::nullopt;
}

Expected<BvhClip> ReadBvhString(const std::string& text, const std::string& source_name,
                                const BvhReadOptions& options) {
  Parser parser(text, source_name, options);
  return parser.Parse();
}

Expected<BvhClip> ReadBvhFile(const std::string& path, const BvhReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Expected<BvhClip>::Error(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Expected<BvhClip>::Error(path + ": read error");
  return ReadBvhString(ss.str(), BaseName(path), options);
}

void ValidateBvhClip(const BvhClip& clip) {
  if (!(std::isfinite(clip.length_scale) && clip.length_scale > 0.0)) {
    Fail("bvh clip: length_scale must be finite and > 0");
  }
  if (!(std::isfinite(clip.frame_time) && clip.frame_time > 0.0)) {
    Fail("bvh clip: frame_time must be finite and > 0");
  }
  if (clip.joints.empty()) Fail("bvh clip: joints is empty");
  std::unordered_set<std::string> names;
  std::vector<int> open;  // ancestors of the current joint (pre-order check)
  int channels = 0;
  for (int i = 0; i < clip.num_joints(); ++i) {
    const BvhJoint& j = clip.joints[i];
    const std::string where = "bvh clip: joints[" + std::to_string(i) + "]";
    if (!ValidName(j.name)) Fail(where + ".name " + Quote(j.name) + " is not a valid BVH name");
    if (!names.insert(j.name).second) Fail(where + ".name: duplicate '" + j.name + "'");
    if (j.parent < -1 || j.parent >= i) {
      Fail(where + ".parent " + std::to_string(j.parent) + " does not precede the joint");
    }
    while (!open.empty() && open.back() != j.parent) open.pop_back();
    if (j.parent >= 0 && open.empty()) {
      Fail(where + ".parent: joints are not in depth-first pre-order");
    }
    open.push_back(i);
    if (!j.offset_m.allFinite()) Fail(where + ".offset_m is not finite");
    if (j.end_m && !j.end_m->allFinite()) Fail(where + ".end_m is not finite");
    if (j.channels.size() > 6) Fail(where + ".channels: more than six");
    for (size_t a = 0; a < j.channels.size(); ++a) {
      for (size_t b = a + 1; b < j.channels.size(); ++b) {
        if (j.channels[a] == j.channels[b]) {
          Fail(where + ".channels: duplicate " + BvhChannelName(j.channels[a]));
        }
      }
    }
    if (j.first_channel != channels) {
      Fail(where + ".first_channel is " + std::to_string(j.first_channel) + ", expected " +
           std::to_string(channels));
    }
    channels += static_cast<int>(j.channels.size());
  }
  if (clip.motion.cols() != channels) {
    Fail("bvh clip: motion has " + std::to_string(clip.motion.cols()) + " columns, expected " +
         std::to_string(channels) + " channels");
  }
  if (!clip.motion.allFinite()) Fail("bvh clip: motion has NaN or infinite values");
}

std::string WriteBvhString(const BvhClip& clip, const BvhWriteOptions& options) {
  if (options.significant_digits < 1 || options.significant_digits > 17) {
    Fail("significant_digits must be in 1..17");
  }
  ValidateBvhClip(clip);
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
    const BvhJoint& j = clip.joints[open.back()];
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
    const BvhJoint& j = clip.joints[i];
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
    for (BvhChannel c : j.channels) {
      out += ' ';
      out += BvhChannelName(c);
    }
    out += '\n';
    open.push_back(i);
  }
  while (!open.empty()) close();

  out += "MOTION\nFrames: " + std::to_string(clip.num_frames()) + "\nFrame Time: ";
  AppendNumber(clip.frame_time, digits, &out);
  out += '\n';
  std::vector<bool> is_position(clip.motion.cols());
  for (const BvhJoint& j : clip.joints) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      is_position[j.first_channel + k] = IsBvhPositionChannel(j.channels[k]);
    }
  }
  for (int f = 0; f < clip.num_frames(); ++f) {
    for (int c = 0; c < clip.motion.cols(); ++c) {
      if (c > 0) out += ' ';
      const double v = clip.motion(f, c);
      AppendNumber(is_position[c] ? v * inv_scale : v * kDegPerRad, digits, &out);
    }
    out += '\n';
  }
  return out;
}

Expected<bool> WriteBvhFile(const BvhClip& clip, const std::string& path,
                            const BvhWriteOptions& options) {
  const std::string text = WriteBvhString(clip, options);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Expected<bool>::Error(path + ": cannot open file for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) return Expected<bool>::Error(path + ": write error");
  return true;
}

BvhSkeleton MakeBvhSkeleton(const BvhClip& clip, const BvhSkeletonOptions& options) {
  return MakeBvhSkeleton(clip, options, {});
}

BvhSkeleton MakeBvhSkeleton(const BvhClip& clip, const BvhSkeletonOptions& options,
                            const std::vector<Inertial>& link_inertials) {
  ValidateBvhClip(clip);
  if (!link_inertials.empty() && static_cast<int>(link_inertials.size()) != clip.num_joints()) {
    Fail("link_inertials: " + std::to_string(link_inertials.size()) + " entries for " +
         std::to_string(clip.num_joints()) + " joints");
  }
  if (options.world_link.empty()) Fail("world_link: empty name");
  if (clip.FindJoint(options.world_link)) {
    Fail("world_link: '" + options.world_link + "' is also a BVH joint name");
  }
  SkeletonBuilder builder("bvh");
  builder.AddLink(options.world_link);
  for (int i = 0; i < clip.num_joints(); ++i) {
    builder.AddLink(clip.joints[i].name, link_inertials.empty() ? Inertial{} : link_inertials[i]);
  }
  for (const BvhJoint& j : clip.joints) {
    JointSpec js;
    js.name = j.name;
    js.parent_link = j.parent < 0 ? options.world_link : clip.joints[j.parent].name;
    js.child_link = j.name;
    js.X_PJ = Eigen::Isometry3d::Identity();
    js.X_PJ.translation() = j.offset_m;
    // Positions act along the parent's axes wherever they are listed: put them first.
    std::vector<BvhChannel> order = j.channels;
    std::stable_partition(order.begin(), order.end(), IsBvhPositionChannel);
    int positions = 0;
    for (BvhChannel c : order) {
      Channel ch;
      ch.translation = IsBvhPositionChannel(c);
      positions += ch.translation;
      ch.axis = Eigen::Vector3d::Unit(BvhChannelAxis(c));
      ch.suffix = BvhChannelName(c);
      js.channels.push_back(ch);
    }
    const int n = static_cast<int>(order.size());
    if (n == 0) {
      js.type = JointType::kFixed;
    } else if (n == 3 && positions == 0) {
      js.type = JointType::kBall;
    } else if (n == 6 && positions == 3) {
      js.type = JointType::kFloating;
    } else {
      js.type = JointType::kChannels;
    }
    builder.AddJoint(js);
    if (j.end_m) {
      Eigen::Isometry3d X_LE = Eigen::Isometry3d::Identity();
      X_LE.translation() = *j.end_m;
      builder.AddFrame(j.name + options.end_suffix, j.name, X_LE);
    }
  }
  BvhSkeleton out;
  auto sk = std::make_shared<Skeleton>(builder.Build());
  const int nc = clip.num_channels();
  out.dof_of_channel.assign(nc, -1);
  out.channel_of_dof.assign(sk->num_dofs(), -1);
  for (const BvhJoint& j : clip.joints) {
    for (size_t k = 0; k < j.channels.size(); ++k) {
      const int c = j.first_channel + static_cast<int>(k);
      const int dof = sk->GetDof(j.name + "_" + BvhChannelName(j.channels[k]));
      out.dof_of_channel[c] = dof;
      out.channel_of_dof[dof] = c;
    }
  }
  if (nc != sk->num_dofs()) Fail("bvh skeleton: channel and DOF counts differ");  // invariant
  out.skeleton = std::move(sk);
  return out;
}

Eigen::VectorXd BvhSkeleton::FrameConfiguration(const BvhClip& clip, int frame) const {
  if (clip.motion.cols() != static_cast<Eigen::Index>(dof_of_channel.size())) {
    Fail("clip: " + std::to_string(clip.motion.cols()) + " channels, skeleton expects " +
         std::to_string(dof_of_channel.size()));
  }
  if (frame < 0 || frame >= clip.num_frames()) {
    Fail("frame: " + std::to_string(frame) + " out of range [0, " +
         std::to_string(clip.num_frames()) + ")");
  }
  Eigen::VectorXd q(dof_of_channel.size());
  for (size_t c = 0; c < dof_of_channel.size(); ++c) q[dof_of_channel[c]] = clip.motion(frame, c);
  return q;
}

void BvhSkeleton::SetFrameConfiguration(const Eigen::VectorXd& q, int frame, BvhClip* clip) const {
  if (clip == nullptr) Fail("clip: null");
  if (clip->motion.cols() != static_cast<Eigen::Index>(dof_of_channel.size())) {
    Fail("clip: " + std::to_string(clip->motion.cols()) + " channels, skeleton expects " +
         std::to_string(dof_of_channel.size()));
  }
  if (q.size() != static_cast<Eigen::Index>(channel_of_dof.size())) {
    Fail("q: size " + std::to_string(q.size()) + ", expected " +
         std::to_string(channel_of_dof.size()));
  }
  if (frame < 0 || frame >= clip->num_frames()) {
    Fail("frame: " + std::to_string(frame) + " out of range [0, " +
         std::to_string(clip->num_frames()) + ")");
  }
  for (size_t c = 0; c < dof_of_channel.size(); ++c) clip->motion(frame, c) = q[dof_of_channel[c]];
}

}  // namespace ikopt
