// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// The private JSON layer of io/ (io/json_document.h, io/json_fields.h): lines by JSON path, the
// one wording of errors, and the parse-time checks (nesting depth, duplicate keys, numbers beyond
// the double range, syntax). Then every JSON reader built on it (goal file, pose/seed file,
// animate goal file, BVH limits file) rejects the same bad texts with the same words.
#include "io/json_document.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "io/animation_file.h"
#include "io/bvh.h"
#include "io/bvh_limits.h"
#include "io/goal_file.h"
#include "io/json_fields.h"
#include "io/urdf_loader.h"

namespace ikopt {
namespace {

// The error of parsing `text` as "f.json" ("" if it parsed).
std::string ParseError(const std::string& text) {
  const Expected<JsonDocument> doc = JsonDocument::Parse(text, "f.json");
  return doc.ok() ? "" : doc.error();
}

std::string Nested(int depth, char open, char close) {
  return std::string(depth, open) + std::string(depth, close);
}

// `depth` objects nested as {"k": {"k": ... {} ...}}.
std::string NestedObjects(int depth) {
  std::string s;
  for (int i = 1; i < depth; ++i) s += "{\"k\": ";
  return s + "{}" + std::string(depth - 1, '}');
}

TEST(JsonDocument, KnowsTheLineOfEveryValueByPath) {
  const std::string text =
      "// a comment line\n"                      // 1
      "{\n"                                      // 2
      "  \"goals\": [\n"                         // 3
      "    {\"type\": \"position\"},\n"          // 4
      "    /* a comment\n"                       // 5
      "       over lines */ {\"target\": [1,\n"  // 6
      "      2, 3]}\n"                           // 7
      "  ],\n"                                   // 8
      "  \"solver\": {\"name\": \"lm\"}\n"       // 9
      "}\n";
  const Expected<JsonDocument> doc = JsonDocument::Parse(text, "f.json");
  ASSERT_TRUE(doc.ok()) << doc.error();
  EXPECT_EQ(doc->root()["goals"][1]["target"][2].get<int>(), 3);
  EXPECT_EQ(doc->source(), "f.json");
  EXPECT_EQ(doc->Line(""), 2);
  EXPECT_EQ(doc->Line("goals"), 3);
  EXPECT_EQ(doc->Line("goals[0]"), 4);
  EXPECT_EQ(doc->Line("goals[0].type"), 4);
  EXPECT_EQ(doc->Line("goals[1]"), 6);
  EXPECT_EQ(doc->Line("goals[1].target"), 6);
  EXPECT_EQ(doc->Line("goals[1].target[0]"), 6);
  EXPECT_EQ(doc->Line("goals[1].target[2]"), 7);
  EXPECT_EQ(doc->Line("solver.name"), 9);
  // Not in the text: the line of the nearest ancestor that is.
  EXPECT_EQ(doc->Line("goals[1].frame"), 6);
  EXPECT_EQ(doc->Line("goals[7].target"), 3);
  EXPECT_EQ(doc->Line("seed"), 2);
  EXPECT_EQ(doc->Where("solver.name"), "f.json:9");
}

TEST(JsonDocument, FindsKeysWithEscapesDotsAndBrackets) {
  const std::string text =
      "{\"a.b\": 1,\n"
      " \"a\": {\"b\": 2,\n"
      "        \"c[0]\": 3},\n"
      " \"\\u00e9t\\u00E9\": 4,\n"
      " \"q\\\"uote\": 5}";
  const Expected<JsonDocument> doc = JsonDocument::Parse(text, "f.json");
  ASSERT_TRUE(doc.ok()) << doc.error();
  EXPECT_EQ(doc->Line("a.b"), 1);  // the longest key present wins
  EXPECT_EQ(doc->Line("a"), 2);
  EXPECT_EQ(doc->Line("a.c[0]"), 3);
  EXPECT_EQ(doc->Line("\xC3\xA9t\xC3\xA9"), 4);  // as nlohmann decodes it: "été"
  EXPECT_EQ(doc->Line("q\"uote"), 5);
}

TEST(JsonDocument, WordsEveryErrorOneWay) {
  const Expected<JsonDocument> doc =
      JsonDocument::Parse("{\n\"goals\": [\n{\"target\": [1, 2]}]}", "reach.json");
  ASSERT_TRUE(doc.ok()) << doc.error();
  EXPECT_EQ(doc->Message("goals[0].target", "expected 3 numbers"),
            "reach.json:3: goals[0].target: expected 3 numbers");
  EXPECT_EQ(doc->Message("", "expected an object"), "reach.json:1: expected an object");
  EXPECT_EQ(JsonMessage("reach.json", 0, "goals", "missing"), "reach.json: goals: missing");
  EXPECT_EQ(JsonMessage("reach.json", 0, "", "cannot open file"), "reach.json: cannot open file");
  EXPECT_EQ(JsonMessage("reach.json", 7, "", "x"), "reach.json:7: x");
}

TEST(JsonDocument, NestingIsLimitedToMaxDepthLevels) {
  ASSERT_EQ(JsonDocument::kMaxDepth, 100);
  EXPECT_EQ(ParseError(Nested(100, '[', ']')), "");
  EXPECT_EQ(ParseError(NestedObjects(100)), "");
  EXPECT_EQ(ParseError(Nested(101, '[', ']')), "f.json:1: nesting deeper than 100 levels");
  EXPECT_EQ(ParseError(NestedObjects(101)), "f.json:1: nesting deeper than 100 levels");
  // The line of the first container beyond the limit.
  std::string lines;
  for (int i = 0; i < 101; ++i) lines += "[\n";
  EXPECT_EQ(ParseError(lines), "f.json:101: nesting deeper than 100 levels");
  // 10⁵ levels: the same error, found at level 101 (no recursion, no quadratic scan).
  EXPECT_EQ(ParseError(Nested(100000, '[', ']')), "f.json:1: nesting deeper than 100 levels");
  EXPECT_EQ(ParseError("{\"a\": \n" + NestedObjects(100000) + "}"),
            "f.json:2: nesting deeper than 100 levels");
  // Unbalanced: a syntax error only if the parser reaches the end before the limit.
  EXPECT_EQ(ParseError(std::string(100000, '[')), "f.json:1: nesting deeper than 100 levels");
}

TEST(JsonDocument, DuplicateKeysAreErrorsAtTheSecondKey) {
  EXPECT_EQ(ParseError("{\"a\": 1,\n \"a\": 1}"), "f.json:2: a: duplicate key");
  EXPECT_EQ(ParseError("{\"x\": {\"b\": [1,\n 2],\n \"b\": {}}}"), "f.json:3: x.b: duplicate key");
  EXPECT_EQ(ParseError("[{}, {\"k\": 1, \"k\": 2}]"), "f.json:1: [1].k: duplicate key");
  // The same key after decoding: nlohmann would keep only the last.
  EXPECT_EQ(ParseError("{\"A\": 1, \"\\u0041\": 2}"), "f.json:1: A: duplicate key");
  // The same key in different objects is fine.
  EXPECT_EQ(ParseError("{\"a\": {\"k\": 1}, \"b\": {\"k\": 1}, \"c\": [{\"k\": 1}, {\"k\": 2}]}"),
            "");
}

TEST(JsonDocument, NumbersBeyondTheDoubleRangeAreErrorsAtTheirLine) {
  EXPECT_EQ(ParseError("{\"a\": 1e999}"), "f.json:1: a: number out of range");
  EXPECT_EQ(ParseError("{\"x\": [[1, 2],\n [3,\n -1e400]]}"),
            "f.json:3: x[1][1]: number out of range");
  EXPECT_EQ(ParseError("1e999"), "f.json:1: number out of range");
  EXPECT_EQ(ParseError("[1,\n" + std::string(400, '9') + "]"),
            "f.json:2: [1]: number out of range");
  // The first of several; the same digits earlier in a string or a key do not count.
  EXPECT_EQ(ParseError("{\"1e999\": \"1e999\",\n \"b\": 1e999, \"c\": 2e999}"),
            "f.json:2: b: number out of range");
  // Finite: the largest double, and a number that underflows to 0 (as nlohmann reads it).
  EXPECT_EQ(ParseError("[1.7976931348623157e308, -1e-400]"), "");
}

TEST(JsonDocument, SyntaxErrorsNameLineAndColumn) {
  const std::string e = ParseError("{\n  \"a\": 1,,\n}");
  EXPECT_TRUE(std::regex_match(e, std::regex("f\\.json:2: invalid JSON at column 10: .*','.*")))
      << e;
  EXPECT_EQ(ParseError("").rfind("f.json:1: invalid JSON at column 1: ", 0), 0u);
  EXPECT_EQ(ParseError("[1]\n x").rfind("f.json:2: invalid JSON at column 2: ", 0), 0u);
  EXPECT_EQ(ParseError("[1, /* never closed").rfind("f.json:1: invalid JSON at column ", 0), 0u);
  // Comments are allowed, a trailing comma is not.
  EXPECT_EQ(ParseError("// c\n[1, /* c */ 2] // c"), "");
  EXPECT_EQ(ParseError("[1, 2,\n]").rfind("f.json:2: invalid JSON at column 1: ", 0), 0u);
}

TEST(JsonDocument, GarbageIsAnErrorNamingTheSource) {
  std::mt19937_64 rng(11);
  const std::string alphabet = "{}[]\":,/*\\ \n\t-+.0123456789eEtrufalsn\x01\xff\xc3";
  for (int i = 0; i < 300; ++i) {
    std::string g(1 + rng() % 200, ' ');
    for (char& c : g) c = alphabet[rng() % alphabet.size()];
    const Expected<JsonDocument> doc = JsonDocument::Parse(g, "g.json");
    if (!doc.ok()) {
      EXPECT_EQ(doc.error().rfind("g.json", 0), 0u) << doc.error();
    }
  }
}

TEST(JsonDocument, ReadJsonWordsTheReadersErrors) {
  const auto read = [](const std::string& text, const std::function<int(const JsonDocument&)>& f) {
    const Expected<int> r = ReadJson<int>(text, "r.json", f);
    return r.ok() ? std::to_string(*r) : r.error();
  };
  const auto count = [](const JsonDocument& doc) {
    return static_cast<int>(
        json_fields::Vec3(json_fields::Required(doc.root(), "", "p"), "p").size());
  };
  EXPECT_EQ(read("{\"p\": [1, 2, 3]}", count), "3");
  EXPECT_EQ(read("{\n\"p\": [1, 2]}", count), "r.json:2: p: expected 3 numbers");
  EXPECT_EQ(read("{}", count), "r.json:1: p: missing");
  EXPECT_EQ(read("{\"p\": 1,\n\"p\": 2}", count), "r.json:2: p: duplicate key");
  EXPECT_EQ(read("{}", [](const JsonDocument&) -> int { throw std::invalid_argument("bad"); }),
            "r.json: bad");
  const Expected<std::string> missing = ReadJsonText("/nonexistent/r.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), "/nonexistent/r.json: cannot open file");
}

TEST(JsonFields, CheckValuesWithOneWording) {
  using namespace json_fields;  // NOLINT: the functions under test
  const auto error = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const JsonFieldError& e) {
      return e.path + ": " + e.what;
    }
    return std::string();
  };
  const Json j = Json::parse(R"({"n": -1, "s": "x", "a": [1, "2", 3], "big": 18446744073709551615,
                                 "t": true, "names": ["a", 2]})");
  EXPECT_EQ(Sub("", "a"), "a");
  EXPECT_EQ(Sub("a", "b"), "a.b");
  EXPECT_EQ(Index("a", 2), "a[2]");
  EXPECT_EQ(error([&] { NonNegative(j["n"], "n"); }), "n: must be >= 0, got -1");
  EXPECT_EQ(error([&] { Positive(j["n"], "n"); }), "n: must be > 0, got -1");
  EXPECT_EQ(error([&] { Number(j["s"], "s"); }), "s: expected a number");
  EXPECT_EQ(error([&] { Vec3(j["a"], "a"); }), "a: expected 3 numbers");
  EXPECT_EQ(error([&] { Integer(j["big"], "big", 0, 10); }), "big: must be in [0, 10]");
  EXPECT_EQ(error([&] { Integer(j["n"], "n", 0, 10); }), "n: must be in [0, 10]");
  EXPECT_EQ(error([&] { Integer(j["t"], "t", 0, 10); }), "t: expected an integer");
  EXPECT_EQ(error([&] { String(j["t"], "t"); }), "t: expected a string");
  EXPECT_EQ(error([&] { Bool(j["s"], "s"); }), "s: expected true or false");
  EXPECT_EQ(error([&] { Names(j["names"], "names"); }), "names[1]: expected a string");
  EXPECT_EQ(error([&] { Required(j, "", "nope"); }), "nope: missing");
  EXPECT_EQ(error([&] {
              CheckKeys(j, "", {"n", "s", "a"}, {"big", "t"});
            }),
            "names: unknown key (expected one of: n, s, a, big, t)");
  EXPECT_EQ(error([&] { CheckKeys(j["a"], "a", {"x"}); }), "a: expected an object");
  EXPECT_EQ(Integer(j["n"], "n", -5, 5), -1);
  EXPECT_EQ(NumberOrNull(Json(nullptr), "x", 7.0), 7.0);
}

// ---- every reader on the layer -------------------------------------------------------------

// A two-joint BVH (j0, j1), for the limits reader.
constexpr const char* kTwoJointBvh =
    "HIERARCHY\nROOT j0\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n"
    "  JOINT j1\n  {\n    OFFSET 0 1 0\n    CHANNELS 1 Zrotation\n"
    "    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n}\n"
    "MOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 0\n";

struct JsonReader {
  std::string name;
  std::string key;  // a top-level key whose value the reader would read
  // Parses text as `source`; the error, or "" if it parsed.
  std::function<std::string(const std::string& text, const std::string& source)> parse;
  // Reads the file at `path`; the error, or "" if it read.
  std::function<std::string(const std::string& path)> read;
};

template <typename T>
std::string ErrorOf(const Expected<T>& r) {
  return r.ok() ? "" : r.error();
}

std::vector<JsonReader> Readers() {
  static const auto panda = std::make_shared<const Skeleton>(LoadDefaultModel());
  static const auto clip = ReadBvhString(kTwoJointBvh, "two.bvh");
  EXPECT_TRUE(clip.ok()) << clip.error();
  const Eigen::VectorXd mid = panda->MidConfiguration();
  return {
      {"goal file", "seed",
       [](const std::string& t, const std::string& s) {
         return ErrorOf(ParseGoalFile(t, s, panda));
       },
       [](const std::string& p) { return ErrorOf(ReadGoalFile(p, panda)); }},
      {"pose/seed file", "joints",
       [mid](const std::string& t, const std::string& s) {
         return ErrorOf(ParseJointValues(t, s, *panda, mid));
       },
       [mid](const std::string& p) { return ErrorOf(ReadJointValuesFile(p, *panda, mid)); }},
      {"animate goal file", "contacts",
       [](const std::string& t, const std::string& s) { return ErrorOf(ParseAnimationSpec(t, s)); },
       [](const std::string& p) { return ErrorOf(ReadAnimationSpecFile(p)); }},
      {"limits file", "j1",
       [](const std::string& t, const std::string& s) {
         return ErrorOf(ParseBvhLimits(t, s, clip.value()));
       },
       [](const std::string& p) { return ErrorOf(ReadBvhLimitsFile(p, clip.value())); }},
  };
}

TEST(JsonReaders, HundredThousandDeepFileIsRejectedAtItsLine) {
  for (const JsonReader& r : Readers()) {
    SCOPED_TRACE(r.name);
    const std::string deep = "{\n\"" + r.key + "\":\n" + Nested(100000, '[', ']') + "}";
    EXPECT_EQ(r.parse(deep, "deep.json"), "deep.json:3: nesting deeper than 100 levels");
    const std::string deep_objects = "{\"" + r.key + "\": " + NestedObjects(100000) + "}";
    EXPECT_EQ(r.parse(deep_objects, "deep.json"), "deep.json:1: nesting deeper than 100 levels");
  }
}

TEST(JsonReaders, DuplicateKeyIsRejectedAtItsLine) {
  for (const JsonReader& r : Readers()) {
    SCOPED_TRACE(r.name);
    const std::string dup = "{\"" + r.key + "\": {\n  \"a\": 1,\n  \"a\": 2}}";
    EXPECT_EQ(r.parse(dup, "dup.json"), "dup.json:3: " + r.key + ".a: duplicate key");
    const std::string top = "{\"" + r.key + "\": {},\n\"" + r.key + "\": {}}";
    EXPECT_EQ(r.parse(top, "dup.json"), "dup.json:2: " + r.key + ": duplicate key");
  }
}

TEST(JsonReaders, OutOfRangeNumberIsRejectedAtItsLine) {
  for (const JsonReader& r : Readers()) {
    SCOPED_TRACE(r.name);
    const std::string big = "{\"" + r.key + "\": {\n  \"a\": [0,\n  -1e400]}}";
    EXPECT_EQ(r.parse(big, "big.json"), "big.json:3: " + r.key + ".a[1]: number out of range");
    EXPECT_EQ(r.parse("{\"" + r.key + "\": 1e999}", "big.json"),
              "big.json:1: " + r.key + ": number out of range");
  }
}

TEST(JsonReaders, SyntaxErrorAndMissingFileAreWordedTheSameWay) {
  for (const JsonReader& r : Readers()) {
    SCOPED_TRACE(r.name);
    const std::string e = r.parse("{\"" + r.key + "\": {\n  \"a\": 1,,\n}}", "bad.json");
    EXPECT_TRUE(std::regex_match(e, std::regex("bad\\.json:2: invalid JSON at column 10: .*")))
        << e;
    EXPECT_EQ(r.read("/nonexistent/x.json"), "/nonexistent/x.json: cannot open file");
  }
}

}  // namespace
}  // namespace ikopt
