// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "render/svg.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ikopt {

SvgWriter::SvgWriter(double width, double height) : width_(width), height_(height) {
  if (!std::isfinite(width) || !(width > 0.0)) {
    throw std::invalid_argument("svg.width: must be finite and > 0");
  }
  if (!std::isfinite(height) || !(height > 0.0)) {
    throw std::invalid_argument("svg.height: must be finite and > 0");
  }
}

std::string SvgWriter::Escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab/newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string SvgWriter::Num(double v) {
  if (!std::isfinite(v)) return "0";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string SvgWriter::StyleAttributes(const SvgStyle& s) const {
  std::string a;
  if (!s.stroke.empty()) a += " stroke=\"" + Escape(s.stroke) + "\"";
  if (!s.stroke.empty() && s.stroke != "none") {
    a += " stroke-width=\"" + Num(s.stroke_width) + "\"";
  }
  if (!s.fill.empty()) a += " fill=\"" + Escape(s.fill) + "\"";
  if (s.opacity < 1.0) a += " opacity=\"" + Num(std::max(0.0, s.opacity)) + "\"";
  if (!s.dash.empty()) a += " stroke-dasharray=\"" + Escape(s.dash) + "\"";
  if (!s.css_class.empty()) a += " class=\"" + Escape(s.css_class) + "\"";
  return a;
}

std::string SvgWriter::Points(const std::vector<Eigen::Vector2d>& points) const {
  std::string p;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i) p += ' ';
    p += Num(points[i].x()) + "," + Num(points[i].y());
  }
  return p;
}

void SvgWriter::Line(double x1, double y1, double x2, double y2, const SvgStyle& style) {
  body_ += "<line x1=\"" + Num(x1) + "\" y1=\"" + Num(y1) + "\" x2=\"" + Num(x2) + "\" y2=\"" +
           Num(y2) + "\"" + StyleAttributes(style) + "/>\n";
}

void SvgWriter::Polyline(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style) {
  if (points.size() < 2) return;
  body_ += "<polyline points=\"" + Points(points) + "\"" + StyleAttributes(style) + "/>\n";
}

void SvgWriter::Polygon(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style) {
  if (points.size() < 2) return;
  body_ += "<polygon points=\"" + Points(points) + "\"" + StyleAttributes(style) + "/>\n";
}

void SvgWriter::Circle(double cx, double cy, double r, const SvgStyle& style) {
  body_ += "<circle cx=\"" + Num(cx) + "\" cy=\"" + Num(cy) + "\" r=\"" + Num(std::abs(r)) + "\"" +
           StyleAttributes(style) + "/>\n";
}

void SvgWriter::Rect(double x, double y, double w, double h, const SvgStyle& style) {
  if (w < 0) {
    x += w;
    w = -w;
  }
  if (h < 0) {
    y += h;
    h = -h;
  }
  body_ += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" width=\"" + Num(w) + "\" height=\"" +
           Num(h) + "\"" + StyleAttributes(style) + "/>\n";
}

void SvgWriter::Text(double x, double y, const std::string& text, const SvgTextStyle& s) {
  std::string a = "<text x=\"" + Num(x) + "\" y=\"" + Num(y) + "\" font-size=\"" + Num(s.size) +
                  "\" font-family=\"" + Escape(s.family) + "\"";
  if (!s.fill.empty()) a += " fill=\"" + Escape(s.fill) + "\"";
  if (!s.anchor.empty() && s.anchor != "start") a += " text-anchor=\"" + Escape(s.anchor) + "\"";
  if (!s.weight.empty()) a += " font-weight=\"" + Escape(s.weight) + "\"";
  if (s.rotate_deg != 0.0) {
    a += " transform=\"rotate(" + Num(s.rotate_deg) + " " + Num(x) + " " + Num(y) + ")\"";
  }
  body_ += a + ">" + Escape(text) + "</text>\n";
}

void SvgWriter::Title(const std::string& text) { body_ += "<title>" + Escape(text) + "</title>\n"; }

void SvgWriter::BeginGroup(const std::string& transform, const std::string& css_class) {
  std::string a = "<g";
  if (!transform.empty()) a += " transform=\"" + Escape(transform) + "\"";
  if (!css_class.empty()) a += " class=\"" + Escape(css_class) + "\"";
  body_ += a + ">\n";
  ++open_groups_;
}

void SvgWriter::EndGroup() {
  if (open_groups_ == 0) return;
  body_ += "</g>\n";
  --open_groups_;
}

std::string SvgWriter::str() const {
  std::string doc = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  doc += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + Num(width_) +
         "\" height=\"" + Num(height_) + "\" viewBox=\"0 0 " + Num(width_) + " " + Num(height_) +
         "\">\n";
  doc += body_;
  for (int i = 0; i < open_groups_; ++i) doc += "</g>\n";
  doc += "</svg>\n";
  return doc;
}

}  // namespace ikopt
