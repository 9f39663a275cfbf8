// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SvgWriter: escaping, well-formed output (checked by a minimal XML tag parser), the shapes.
#include "render/svg.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "tests/support/test_support.h"

namespace ikopt {
namespace {

// Minimal XML well-formedness check: tags nest and close in order, attribute values are quoted,
// no raw '<' or '&' outside markup/entities. Returns the count of each element name.
std::map<std::string, int> ParseXml(const std::string& doc) {
  std::map<std::string, int> counts;
  std::vector<std::string> stack;
  size_t i = 0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(why + " at offset " + std::to_string(i));
  };
  while (i < doc.size()) {
    if (doc[i] == '<') {
      const size_t end = doc.find('>', i);
      if (end == std::string::npos) fail("unterminated tag");
      std::string tag = doc.substr(i + 1, end - i - 1);
      i = end + 1;
      if (!tag.empty() && tag[0] == '?') continue;  // declaration
      const bool closing = !tag.empty() && tag[0] == '/';
      const bool self = !tag.empty() && tag.back() == '/';
      if (closing) tag = tag.substr(1);
      if (self) tag.pop_back();
      const size_t sp = tag.find_first_of(" \n\t");
      const std::string name = tag.substr(0, sp);
      if (name.empty()) fail("empty tag name");
      // Attributes: name="value" pairs, values without '<' and with '&' only in entities.
      std::string rest = sp == std::string::npos ? "" : tag.substr(sp);
      size_t k = 0;
      while (k < rest.size()) {
        if (isspace(static_cast<unsigned char>(rest[k]))) {
          ++k;
          continue;
        }
        const size_t eq = rest.find('=', k);
        if (eq == std::string::npos || eq + 1 >= rest.size() || rest[eq + 1] != '"') {
          fail("unquoted attribute in <" + name + ">");
        }
        const size_t close = rest.find('"', eq + 2);
        if (close == std::string::npos) fail("unterminated attribute");
        const std::string value = rest.substr(eq + 2, close - eq - 2);
        if (value.find('<') != std::string::npos) fail("'<' in attribute");
        k = close + 1;
      }
      if (closing) {
        if (stack.empty() || stack.back() != name) fail("mismatched </" + name + ">");
        stack.pop_back();
      } else {
        ++counts[name];
        if (!self) stack.push_back(name);
      }
    } else {
      if (doc[i] == '&') {
        const size_t semi = doc.find(';', i);
        const std::string ent = doc.substr(i, semi - i + 1);
        if (ent != "&amp;" && ent != "&lt;" && ent != "&gt;" && ent != "&quot;" &&
            ent != "&apos;") {
          fail("bad entity " + ent);
        }
      }
      ++i;
    }
  }
  if (!stack.empty()) throw std::runtime_error("unclosed <" + stack.back() + ">");
  return counts;
}

TEST(SvgWriter, EscapesText) {
  EXPECT_EQ(SvgWriter::Escape("a < b & \"c\" > 'd'"),
            "a &lt; b &amp; &quot;c&quot; &gt; &apos;d&apos;");
  EXPECT_EQ(SvgWriter::Escape("plain"), "plain");
  SvgWriter svg(100, 50);
  svg.Text(10, 20, "</text><script>&");
  const std::string doc = svg.str();
  EXPECT_NE(doc.find("&lt;/text&gt;&lt;script&gt;&amp;"), std::string::npos);
  EXPECT_EQ(doc.find("<script>"), std::string::npos);
  EXPECT_NO_THROW(ParseXml(doc));
}

TEST(SvgWriter, WritesWellFormedDocumentWithEveryShape) {
  SvgWriter svg(320, 200);
  SvgStyle s;
  s.stroke = "#1f77b4";
  s.stroke_width = 2;
  s.dash = "4 2";
  s.opacity = 0.5;
  svg.Title("a \"plot\" & more");
  SvgStyle background;
  background.stroke = "none";
  background.fill = "white";
  svg.Rect(0, 0, 320, 200, background);
  svg.BeginGroup("translate(10,20)", "axes");
  svg.Line(0, 0, 100, 100, s);
  svg.Polyline({{0, 0}, {10, 20}, {30, 5}}, s);
  svg.Polygon({{0, 0}, {10, 0}, {5, 8}});
  svg.Circle(50, 50, 5);
  svg.Rect(10, 10, -5, -5);  // negative sizes normalised
  SvgTextStyle t;
  t.anchor = "middle";
  t.rotate_deg = -90;
  svg.Text(5, 5, "y axis 'label'", t);
  svg.BeginGroup();  // left open: str() closes it
  svg.Circle(1, 1, 1);
  const std::string doc = svg.str();
  std::map<std::string, int> counts;
  ASSERT_NO_THROW(counts = ParseXml(doc)) << doc;
  EXPECT_EQ(counts["svg"], 1);
  EXPECT_EQ(counts["g"], 2);
  EXPECT_EQ(counts["line"], 1);
  EXPECT_EQ(counts["polyline"], 1);
  EXPECT_EQ(counts["polygon"], 1);
  EXPECT_EQ(counts["circle"], 2);
  EXPECT_EQ(counts["rect"], 2);
  EXPECT_EQ(counts["text"], 1);
  EXPECT_EQ(counts["title"], 1);
  EXPECT_NE(doc.find("x=\"5\" y=\"5\" width=\"5\" height=\"5\""), std::string::npos);
  EXPECT_NE(doc.find("stroke-dasharray=\"4 2\""), std::string::npos);
  EXPECT_NE(doc.find("viewBox=\"0 0 320 200\""), std::string::npos);
}

TEST(SvgWriter, NonFiniteNumbersStayWellFormedAndSinglePointPolylineIsDropped) {
  SvgWriter svg(10, 10);
  svg.Line(std::nan(""), INFINITY, 1, 2);
  svg.Polyline({{1, 1}});
  const std::string doc = svg.str();
  EXPECT_EQ(doc.find("nan"), std::string::npos);
  EXPECT_EQ(doc.find("inf"), std::string::npos);
  EXPECT_EQ(ParseXml(doc).count("polyline"), 0u);
  EXPECT_EQ(SvgWriter::Num(0.125), "0.125");
  EXPECT_EQ(SvgWriter::Num(1234567.0), "1.23457e+06");
}

TEST(SvgWriter, RejectsBadSize) {
  EXPECT_THROW(SvgWriter(0, 10), std::invalid_argument);
  EXPECT_THROW(SvgWriter(10, std::nan("")), std::invalid_argument);
  EXPECT_THROW(SvgWriter(-1, 10), std::invalid_argument);
}

}  // namespace
}  // namespace ikopt
