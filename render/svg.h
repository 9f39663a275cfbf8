// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
//
// SvgWriter: a tiny writer of SVG 1.1 documents (lines, polylines, circles, rectangles, text,
// nested groups with a transform). Used for the benchmark plots and the stick-figure renders.
//
// Coordinates are SVG user units (pixels by default), x to the right, y DOWN (SVG's
// convention); callers that plot data map their axes themselves. Every text and attribute
// value is XML-escaped (& < > " '), so any string (names from a URDF, file names) is safe.
// Numbers are written with up to 6 significant digits; non-finite numbers are written as 0 so
// the output is always well-formed.
//
// Usage:
//   SvgWriter svg(640, 480);
//   SvgStyle red;
//   red.stroke = "#c00";
//   red.stroke_width = 2;
//   svg.Line(10, 10, 100, 100, red);
//   svg.Text(20, 30, "a < b & c");  // written as "a &lt; b &amp; c"
//   std::string doc = svg.str();   // callers write it (io/atomic_file.h)
//
// Thread-safety: an SvgWriter is used by one thread at a time; distinct writers are independent.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace ikopt {

/// Stroke and fill of a shape. Colours are any SVG colour string ("black", "#1f77b4",
/// "none"); an empty string omits the attribute.
struct SvgStyle {
  std::string stroke = "black";
  double stroke_width = 1.0;
  std::string fill = "none";
  double opacity = 1.0;   ///< 0..1, written only when < 1
  std::string dash;       ///< stroke-dasharray, e.g. "4 2"; empty = solid
  std::string css_class;  ///< optional class attribute
};

/// Text placement and look.
struct SvgTextStyle {
  double size = 12.0;  ///< font size, user units
  std::string fill = "black";
  std::string anchor = "start";  ///< text-anchor: start | middle | end
  std::string family = "sans-serif";
  std::string weight;       ///< font-weight, e.g. "bold"; empty = normal
  double rotate_deg = 0.0;  ///< rotation about (x, y), degrees, clockwise (SVG)
};

class SvgWriter {
 public:
  /// A document of the given size (user units). Throws std::invalid_argument naming "width" or
  /// "height" unless both are finite and > 0.
  SvgWriter(double width, double height);

  double width() const { return width_; }
  double height() const { return height_; }

  void Line(double x1, double y1, double x2, double y2, const SvgStyle& style = {});
  /// Open polyline through the points (x, y). Fewer than 2 points writes nothing.
  void Polyline(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style = {});
  /// Closed polygon through the points.
  void Polygon(const std::vector<Eigen::Vector2d>& points, const SvgStyle& style = {});
  void Circle(double cx, double cy, double r, const SvgStyle& style = {});
  /// Axis-aligned rectangle with top-left corner (x, y); negative sizes are normalised.
  void Rect(double x, double y, double w, double h, const SvgStyle& style = {});
  /// Text whose anchor point is (x, y) (baseline).
  void Text(double x, double y, const std::string& text, const SvgTextStyle& style = {});
  /// A <title> tooltip / description for the document (first call) or the current group.
  void Title(const std::string& text);
  /// Opens a group <g transform="..."> (e.g. "translate(10,20) scale(2)"; empty: none). Every
  /// BeginGroup must be closed by EndGroup; str() closes any left open.
  void BeginGroup(const std::string& transform = "", const std::string& css_class = "");
  void EndGroup();

  /// The complete document (XML declaration, <svg> root with width/height/viewBox).
  std::string str() const;

  /// XML escape of a text or attribute value (& < > " ').
  static std::string Escape(const std::string& text);
  /// A number as written in the document (≤ 6 significant digits, "0" if not finite).
  static std::string Num(double v);

 private:
  std::string StyleAttributes(const SvgStyle& style) const;
  std::string Points(const std::vector<Eigen::Vector2d>& points) const;
  double width_, height_;
  std::string body_;
  int open_groups_ = 0;
};

}  // namespace ikopt
