// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "render/stick_figure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "render/svg.h"
#include "skeleton/kinematics.h"

namespace ikopt {
namespace {

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument(what); }

struct View {
  std::string name;
  Eigen::Vector3d right, up;
};

constexpr double kTitleHeight = 22.0;
constexpr double kPad = 12.0;

}  // namespace

std::vector<StickFigureBone> StickFigureBones(const Skeleton& sk, const Eigen::VectorXd& q) {
  if (q.size() != sk.num_dofs() || !q.allFinite()) Fail("q: wrong size or not finite");
  Kinematics kin(sk);
  kin.Update(q);
  std::vector<StickFigureBone> bones;
  auto add = [&](FrameId a, FrameId b) {
    if ((kin.FramePosition(a) - kin.FramePosition(b)).norm() > 1e-6) bones.push_back({a, b});
  };
  for (int j = 0; j < sk.num_joints(); ++j) {
    const JointInfo& ji = sk.joint(JointId{j});
    if (ji.type == JointType::kFloating) continue;
    add(ji.parent_frame, ji.child_frame);
  }
  for (int f = 0; f < sk.num_frames(); ++f) {
    const FrameInfo& fi = sk.frame(FrameId{f});
    if (!fi.is_link) add(fi.parent_link, FrameId{f});
  }
  return bones;
}

std::string RenderStickFigures(const Skeleton& sk, const std::vector<StickFigureColumn>& columns,
                               const StickFigureOptions& options) {
  if (columns.empty()) Fail("columns: nothing to draw");
  if (!(options.panel_width > 0.0 && options.panel_height > 0.0)) {
    Fail("panel_width/panel_height: must be > 0");
  }
  if (!(options.up_W.allFinite() && options.up_W.norm() > 1e-12)) Fail("up_W: zero or not finite");
  const Eigen::Vector3d up = options.up_W.normalized();
  Eigen::Vector3d fwd = options.forward_W - options.forward_W.dot(up) * up;
  if (!(fwd.allFinite() && fwd.norm() > 1e-9)) Fail("forward_W: zero or parallel to up_W");
  fwd.normalize();
  std::vector<View> views;
  if (options.front_view) views.push_back({"front", up.cross(fwd), up});
  if (options.side_view) views.push_back({"side", fwd, up});
  if (views.empty()) Fail("front_view/side_view: no view selected");

  // World points of every column: bones per pose, markers, polygons.
  struct Segment3 {
    Eigen::Vector3d a, b;
  };
  std::vector<std::vector<std::vector<Segment3>>> segs(columns.size());
  Kinematics kin(sk);
  for (size_t c = 0; c < columns.size(); ++c) {
    for (size_t k = 0; k < columns[c].poses.size(); ++k) {
      const Eigen::VectorXd& q = columns[c].poses[k].q;
      if (q.size() != sk.num_dofs() || !q.allFinite()) {
        Fail("columns[" + std::to_string(c) + "].poses[" + std::to_string(k) +
             "].q: wrong size or not finite");
      }
      kin.Update(q);
      std::vector<Segment3> s;
      for (const StickFigureBone& b : StickFigureBones(sk, q)) {
        s.push_back({kin.FramePosition(b.from), kin.FramePosition(b.to)});
      }
      segs[c].push_back(std::move(s));
    }
  }
  // Extents: per column and view the horizontal range; globally the vertical range.
  const double inf = std::numeric_limits<double>::infinity();
  double v_lo = inf, v_hi = -inf, max_w = 0.0;
  std::vector<std::vector<std::pair<double, double>>> h_range(
      columns.size(), std::vector<std::pair<double, double>>(views.size(), {inf, -inf}));
  for (size_t c = 0; c < columns.size(); ++c) {
    std::vector<Eigen::Vector3d> pts;
    for (const auto& pose : segs[c]) {
      for (const Segment3& s : pose) {
        pts.push_back(s.a);
        pts.push_back(s.b);
      }
    }
    for (const auto& poly : columns[c].polygons) {
      for (const Eigen::Vector3d& p : poly) {
        if (p.allFinite()) pts.push_back(p);
      }
    }
    for (const auto& [a, b] : columns[c].guides) {
      if (a.allFinite() && b.allFinite()) {
        pts.push_back(a);
        pts.push_back(b);
      }
    }
    for (const StickFigureSegments& f : columns[c].figures) {
      for (const auto& [a, b] : f.segments) {
        if (a.allFinite() && b.allFinite()) {
          pts.push_back(a);
          pts.push_back(b);
        }
      }
    }
    for (size_t v = 0; v < views.size(); ++v) {
      for (const Eigen::Vector3d& p : pts) {
        const double x = views[v].right.dot(p), y = up.dot(p);
        h_range[c][v].first = std::min(h_range[c][v].first, x);
        h_range[c][v].second = std::max(h_range[c][v].second, x);
        v_lo = std::min(v_lo, y);
        v_hi = std::max(v_hi, y);
      }
      if (h_range[c][v].first <= h_range[c][v].second) {
        max_w = std::max(max_w, h_range[c][v].second - h_range[c][v].first);
      }
    }
  }
  if (!(v_lo <= v_hi)) {
    v_lo = 0.0;
    v_hi = 1.0;
  }
  const double pw = options.panel_width, ph = options.panel_height;
  const double draw_w = pw - 2 * kPad, draw_h = ph - 2 * kPad - kTitleHeight;
  const double span_v = std::max(v_hi - v_lo, 1e-3);
  const double scale = std::min(draw_h / span_v, max_w > 0.0 ? draw_w / max_w : inf);

  const double top = options.title.empty() ? 0.0 : 28.0;
  const double legend_h = options.legend.empty() ? 0.0 : 26.0;
  // Wide enough for the title and the legend (about 0.6 em per character).
  double legend_w = 2 * kPad;
  for (const auto& entry : options.legend) legend_w += 30 + 7.0 * entry.second.size();
  const double width = std::max({pw * columns.size(), 2 * kPad + 9.0 * options.title.size(),
                                 options.legend.empty() ? 0.0 : legend_w});
  const double height = top + ph * views.size() + legend_h;
  SvgWriter svg(width, height);
  if (!options.title.empty()) {
    svg.Title(options.title);
    SvgTextStyle ts;
    ts.size = 15;
    ts.weight = "bold";
    svg.Text(kPad, 19, options.title, ts);
  }
  SvgStyle frame_style;
  frame_style.stroke = "#cccccc";
  frame_style.fill = "white";
  SvgStyle ground_style;
  ground_style.stroke = "#888888";
  ground_style.stroke_width = 1.0;
  ground_style.dash = "4 3";
  for (size_t v = 0; v < views.size(); ++v) {
    for (size_t c = 0; c < columns.size(); ++c) {
      const double x0 = pw * c, y0 = top + ph * v;
      svg.Rect(x0 + 2, y0 + 2, pw - 4, ph - 4, frame_style);
      SvgTextStyle ts;
      ts.size = 12;
      svg.Text(x0 + kPad, y0 + 16, columns[c].title, ts);
      SvgTextStyle vs;
      vs.size = 10;
      vs.fill = "#666666";
      vs.anchor = "end";
      svg.Text(x0 + pw - kPad, y0 + 16, views[v].name, vs);
      const auto [h_lo, h_hi] = h_range[c][v];
      const double h_mid = h_lo <= h_hi ? 0.5 * (h_lo + h_hi) : 0.0;
      const double bottom = y0 + ph - kPad;
      auto X = [&](const Eigen::Vector3d& p) {
        return x0 + pw / 2 + scale * (views[v].right.dot(p) - h_mid);
      };
      auto Y = [&](const Eigen::Vector3d& p) { return bottom - scale * (up.dot(p) - v_lo); };
      svg.Line(x0 + kPad, bottom, x0 + pw - kPad, bottom, ground_style);
      for (const auto& poly : columns[c].polygons) {
        std::vector<Eigen::Vector2d> pts;
        for (const Eigen::Vector3d& p : poly) pts.emplace_back(X(p), Y(p));
        SvgStyle ps;
        ps.stroke = "#2ca02c";
        ps.fill = "#2ca02c";
        ps.opacity = 0.35;
        ps.css_class = "support";
        svg.Polygon(pts, ps);
      }
      for (const auto& [a, b] : columns[c].guides) {
        SvgStyle gs;
        gs.stroke = "#d62728";
        gs.stroke_width = 1.2;
        gs.dash = "5 3";
        gs.css_class = "guide";
        svg.Line(X(a), Y(a), X(b), Y(b), gs);
      }
      for (const StickFigureSegments& f : columns[c].figures) {
        SvgStyle bs;
        bs.stroke = f.color;
        bs.stroke_width = f.stroke_width;
        bs.opacity = f.opacity;
        bs.dash = f.dash;
        bs.css_class = "bone " + f.css_class;
        for (const auto& [a, b] : f.segments) {
          if (a.allFinite() && b.allFinite()) svg.Line(X(a), Y(a), X(b), Y(b), bs);
        }
      }
      for (size_t k = 0; k < columns[c].poses.size(); ++k) {
        const StickFigurePose& pose = columns[c].poses[k];
        SvgStyle bs;
        bs.stroke = pose.color;
        bs.stroke_width = pose.stroke_width;
        bs.opacity = pose.opacity;
        bs.dash = pose.dash;
        bs.css_class = "bone " + pose.css_class;
        for (const Segment3& s : segs[c][k]) svg.Line(X(s.a), Y(s.a), X(s.b), Y(s.b), bs);
      }
      for (const StickFigureMarker& m : columns[c].markers) {
        SvgStyle ms;
        ms.stroke = m.color;
        ms.stroke_width = 1.5;
        ms.fill = m.filled ? m.color : "none";
        ms.css_class = "marker";
        // Targets outside the panel are drawn on its border, labelled with an arrow.
        const double x = X(m.p_W), y = Y(m.p_W);
        const double cx = std::min(x0 + pw - kPad, std::max(x0 + kPad, x));
        const double cy = std::min(bottom, std::max(y0 + kTitleHeight, y));
        const bool clipped = cx != x || cy != y;
        svg.Circle(cx, cy, m.filled ? 2.5 : 4.0, ms);
        if (!m.label.empty()) {
          SvgTextStyle ls;
          ls.size = 9;
          ls.fill = m.color;
          ls.anchor = cx > x0 + pw / 2 ? "end" : "start";
          const double dx = ls.anchor == "end" ? -6 : 6;
          svg.Text(cx + dx, cy - 5, clipped ? m.label + " (off panel)" : m.label, ls);
        }
      }
    }
  }
  if (!options.legend.empty()) {
    double x = kPad;
    const double y = top + ph * views.size() + 17;
    for (const auto& [color, text] : options.legend) {
      SvgStyle ls;
      ls.stroke = color;
      ls.stroke_width = 3;
      svg.Line(x, y - 4, x + 18, y - 4, ls);
      SvgTextStyle ts;
      ts.size = 11;
      svg.Text(x + 24, y, text, ts);
      x += 30 + 7.0 * text.size();
    }
  }
  return svg.str();
}

}  // namespace ikopt
