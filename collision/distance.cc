// Copyright ikopt authors. SPDX-License-Identifier: Apache-2.0
#include "collision/distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace ikopt {
namespace {

using Eigen::Vector3d;

// Any unit vector perpendicular to u (u need not be unit, must be non-zero).
Vector3d AnyPerpendicular(const Vector3d& u) {
  const Vector3d a = std::abs(u.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return u.cross(a).normalized();
}

DistanceResult Swapped(const DistanceResult& r) {
  DistanceResult s;
  s.distance = r.distance;
  s.p_WA = r.p_WB;
  s.p_WB = r.p_WA;
  s.n_W = -r.n_W;
  return s;
}

// Two inflated cores whose closest core points are c_A, c_B; `fallback` is the normal to use
// when the cores touch (c_A == c_B).
DistanceResult FromCorePoints(const Vector3d& c_A, double r_A, const Vector3d& c_B, double r_B,
                              const Vector3d& fallback) {
  DistanceResult out;
  const Vector3d delta = c_B - c_A;
  const double L = delta.norm();
  out.n_W = L > 1e-14 ? Vector3d(delta / L) : fallback;
  out.distance = (L > 1e-14 ? L : 0.0) - r_A - r_B;
  out.p_WA = c_A + r_A * out.n_W;
  out.p_WB = c_B - r_B * out.n_W;
  return out;
}

// Closest points of segments P0P1 and Q0Q1 (Ericson, Real-Time Collision Detection, 5.1.9).
void ClosestSegmentSegment(const Vector3d& p0, const Vector3d& p1, const Vector3d& q0,
                           const Vector3d& q1, Vector3d* c1, Vector3d* c2) {
  const Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-300;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  *c1 = p0 + s * d1;
  *c2 = q0 + t * d2;
}

// The core of a sphere or capsule as a world segment (a sphere: both ends at the centre).
void CoreSegment(const Shape& s, const Eigen::Isometry3d& X, Vector3d* e0, Vector3d* e1) {
  const Vector3d h = X.linear().col(2) * s.half_length();
  *e0 = X.translation() - h;
  *e1 = X.translation() + h;
}

bool IsSwept(const Shape& s) {
  return s.type() == ShapeType::kSphere || s.type() == ShapeType::kCapsule;
}

DistanceResult SweptSwept(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                          const Eigen::Isometry3d& X_WB) {
  Vector3d a0, a1, b0, b1, cA, cB;
  CoreSegment(a, X_WA, &a0, &a1);
  CoreSegment(b, X_WB, &b0, &b1);
  ClosestSegmentSegment(a0, a1, b0, b1, &cA, &cB);
  // Touching cores: a direction perpendicular to both axes (any, if parallel).
  Vector3d fallback = X_WA.linear().col(2).cross(X_WB.linear().col(2));
  if (fallback.norm() < 1e-9) {
    fallback = AnyPerpendicular(a.type() == ShapeType::kCapsule ? X_WA.linear().col(2)
                                                                : X_WB.linear().col(2));
  } else {
    fallback.normalize();
  }
  return FromCorePoints(cA, a.inflation(), cB, b.inflation(), fallback);
}

// Sphere (A) against sphere (B): SweptSwept for two point cores, with the fallback normal (for
// concentric spheres only) computed only when it is needed.
DistanceResult SphereSphere(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                            const Eigen::Isometry3d& X_WB) {
  const Vector3d& c_A = X_WA.translation();
  const Vector3d& c_B = X_WB.translation();
  Vector3d fallback = Vector3d::UnitX();
  if (!((c_B - c_A).norm() > 1e-14)) {
    fallback = X_WA.linear().col(2).cross(X_WB.linear().col(2));
    if (fallback.norm() < 1e-9) {
      fallback = AnyPerpendicular(X_WB.linear().col(2));
    } else {
      fallback.normalize();
    }
  }
  return FromCorePoints(c_A, a.radius(), c_B, b.radius(), fallback);
}

// Sphere (A) against box (B).
DistanceResult SphereBox(const Shape& sphere, const Eigen::Isometry3d& X_WA, const Shape& box,
                         const Eigen::Isometry3d& X_WB) {
  const Vector3d h = box.half_extents();
  const Vector3d c = X_WB.inverse() * X_WA.translation();  // sphere centre in the box frame
  const Vector3d q = c.cwiseMax(-h).cwiseMin(h);
  const double r = sphere.radius();
  DistanceResult out;
  Vector3d n_B, p_box_B;
  double d;
  if ((c - q).squaredNorm() > 0.0) {
    const Vector3d dv = c - q;
    const double L = dv.norm();
    n_B = dv / L;  // from the box towards the sphere
    p_box_B = q;
    d = L - r;
  } else {
    int axis = 0;
    double depth = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const double di = h[i] - std::abs(c[i]);
      if (di < depth) {
        depth = di;
        axis = i;
      }
    }
    const double sign = c[axis] >= 0.0 ? 1.0 : -1.0;
    n_B = sign * Vector3d::Unit(axis);
    p_box_B = c;
    p_box_B[axis] = sign * h[axis];
    d = -depth - r;
  }
  const Vector3d n_W = X_WB.linear() * n_B;  // box → sphere, i.e. from B towards A
  out.distance = d;
  out.n_W = -n_W;
  out.p_WB = X_WB * p_box_B;
  out.p_WA = X_WA.translation() - r * n_W;
  return out;
}

// Bounded shape A against the half space B.
DistanceResult ShapeHalfSpace(const Shape& a, const Eigen::Isometry3d& X_WA,
                              const Eigen::Isometry3d& X_WB) {
  const Vector3d n = X_WB.linear().col(2);  // outward normal of the half space
  const Vector3d s = X_WA * a.Support(X_WA.linear().transpose() * (-n));
  DistanceResult out;
  out.distance = n.dot(s - X_WB.translation());
  out.p_WA = s;
  out.p_WB = s - out.distance * n;
  out.n_W = -n;  // from A towards the half space
  return out;
}

// ---- GJK on the cores -------------------------------------------------------------------------

struct Vertex {
  Vector3d w = Vector3d::Zero();  // a − b
  Vector3d a = Vector3d::Zero();  // support point of A's core, world
  Vector3d b = Vector3d::Zero();  // support point of B's core, world
};

// The Minkowski difference of the two cores, queried by support points. It remembers the last
// support vertex of each convex hull (a local object per query: no state outlives the call), so
// the hill climbing of the next, nearby direction starts where the previous one ended.
class MinkowskiCores {
 public:
  MinkowskiCores(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                 const Eigen::Isometry3d& X_WB)
      : a_(a), b_(b), X_WA_(X_WA), X_WB_(X_WB) {}
  Vertex Support(const Vector3d& d_W) {
    Vertex v;
    v.a = X_WA_ * a_.CoreSupport(X_WA_.linear().transpose() * d_W, &hint_a_);
    v.b = X_WB_ * b_.CoreSupport(X_WB_.linear().transpose() * (-d_W), &hint_b_);
    v.w = v.a - v.b;
    return v;
  }
  Vertex Centre() const {
    Vertex v;
    v.a = X_WA_.translation();
    v.b = X_WB_.translation();
    v.w = v.a - v.b;
    return v;
  }

 private:
  const Shape& a_;
  const Shape& b_;
  const Eigen::Isometry3d& X_WA_;
  const Eigen::Isometry3d& X_WB_;
  int hint_a_ = -1;  // last support vertex of a hull (−1: none yet)
  int hint_b_ = -1;
};

// Closest point to the origin of triangle abc, as barycentric weights (Ericson 5.1.5).
Eigen::Vector3d TriangleWeights(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = -a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Vector3d bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Vector3d cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) {
    // Degenerate (collinear) triangle: best of its edges.
    return {1, 0, 0};
  }
  const double v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

struct Simplex {
  std::array<Vertex, 4> v;
  std::array<double, 4> lambda{};
  int n = 0;
  Vector3d Point() const {
    Vector3d p = Vector3d::Zero();
    for (int i = 0; i < n; ++i) p += lambda[i] * v[i].w;
    return p;
  }
  // Keeps the vertices with positive weight.
  void Compact() {
    int k = 0;
    for (int i = 0; i < n; ++i) {
      if (lambda[i] > 0.0) {
        v[k] = v[i];
        lambda[k] = lambda[i];
        ++k;
      }
    }
    if (k == 0) {  // cannot happen with valid weights; keep the first vertex
      k = 1;
      lambda[0] = 1.0;
    }
    n = k;
  }
};

// Replaces the simplex by the smallest sub-simplex holding the point closest to the origin.
// Returns true if the origin is inside the tetrahedron (n == 4), i.e. the cores overlap.
bool ReduceSimplex(Simplex* s) {
  switch (s->n) {
    case 1: s->lambda[0] = 1.0; return false;
    case 2: {
      const Vector3d a = s->v[0].w, ab = s->v[1].w - a;
      const double L2 = ab.squaredNorm();
      const double t = L2 > 0.0 ? std::clamp(-a.dot(ab) / L2, 0.0, 1.0) : 0.0;
      s->lambda[0] = 1.0 - t;
      s->lambda[1] = t;
      s->Compact();
      return false;
    }
    case 3: {
      const Vector3d l = TriangleWeights(s->v[0].w, s->v[1].w, s->v[2].w);
      for (int i = 0; i < 3; ++i) s->lambda[i] = l[i];
      s->Compact();
      return false;
    }
    case 4: {
      // Faces (opposite vertex i); the origin is inside if it is on the inner side of all.
      static const int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
      bool inside = true;
      double best = std::numeric_limits<double>::infinity();
      Simplex best_s;
      for (int f = 0; f < 4; ++f) {
        const Vector3d& p0 = s->v[kFaces[f][0]].w;
        const Vector3d& p1 = s->v[kFaces[f][1]].w;
        const Vector3d& p2 = s->v[kFaces[f][2]].w;
        const Vector3d& opp = s->v[f].w;
        const Vector3d nrm = (p1 - p0).cross(p2 - p0);
        const double side_origin = nrm.dot(-p0);
        const double side_opp = nrm.dot(opp - p0);
        // Origin strictly on the other side of the face than the opposite vertex: outside.
        if (side_origin * side_opp < 0.0 || side_opp == 0.0) {
          inside = false;
          Simplex t;
          t.n = 3;
          t.v[0] = s->v[kFaces[f][0]];
          t.v[1] = s->v[kFaces[f][1]];
          t.v[2] = s->v[kFaces[f][2]];
          const Vector3d l = TriangleWeights(p0, p1, p2);
          for (int i = 0; i < 3; ++i) t.lambda[i] = l[i];
          const double d2 = t.Point().squaredNorm();
          if (d2 < best) {
            best = d2;
            best_s = t;
          }
        }
      }
      if (inside) {
        for (int i = 0; i < 4; ++i) s->lambda[i] = 0.25;
        return true;
      }
      best_s.Compact();
      *s = best_s;
      return false;
    }
  }
  return false;
}

// The face of tetrahedron s (n == 4) closest to the origin, as the reduced simplex.
void ClosestFace(Simplex* s) {
  static const int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  double best = std::numeric_limits<double>::infinity();
  Simplex best_s;
  for (const auto& f : kFaces) {
    Simplex t;
    t.n = 3;
    for (int i = 0; i < 3; ++i) t.v[i] = s->v[f[i]];
    const Vector3d l = TriangleWeights(t.v[0].w, t.v[1].w, t.v[2].w);
    for (int i = 0; i < 3; ++i) t.lambda[i] = l[i];
    const double d2 = t.Point().squaredNorm();
    if (d2 < best) {
      best = d2;
      best_s = t;
    }
  }
  best_s.Compact();
  *s = best_s;
}

struct GjkOutcome {
  bool overlap = false;
  bool beyond = false;  // stopped early: the core distance is proven ≥ the cutoff
  Simplex simplex;
  Vector3d v = Vector3d::Zero();  // closest point of A − B to the origin (cores)
};

constexpr double kGjkTolerance = 1e-11;  // m, gap between the upper and lower distance bound
constexpr int kMaxIterations = 128;

// core_cutoff (m, may be +∞): stop as soon as the lower bound (v·w)/|v| of the core distance
// reaches it (out.beyond).
GjkOutcome RunGjk(MinkowskiCores& M, double core_cutoff) {
  GjkOutcome out;
  Simplex& s = out.simplex;
  s.v[0] = M.Centre();
  // The centre difference is inside A − B only if both centres are inside their cores, which
  // holds for every shape here; start from a support point to stay on the boundary.
  s.v[0] = M.Support(s.v[0].w.squaredNorm() > 0.0 ? Vector3d(-s.v[0].w) : Vector3d::UnitX());
  s.n = 1;
  s.lambda[0] = 1.0;
  Vector3d v = s.v[0].w;
  for (int it = 0; it < kMaxIterations; ++it) {
    const double vv = v.squaredNorm();
    if (vv <= 1e-24) {
      out.overlap = true;
      break;
    }
    const Vertex w = M.Support(-v);
    const double vw = v.dot(w.w);
    // Every point x of A − B has vᵀx ≥ vᵀw, so |x| ≥ (v·w)/|v|.
    if (vw > 0.0 && vw >= core_cutoff * std::sqrt(vv)) {
      out.beyond = true;
      break;
    }
    if (vv - vw <= kGjkTolerance * std::sqrt(vv)) break;  // |v| − (v·w)/|v| ≤ tol
    bool duplicate = false;
    for (int i = 0; i < s.n; ++i) duplicate |= (s.v[i].w - w.w).squaredNorm() <= 1e-28;
    if (duplicate) break;
    const Simplex previous = s;
    s.v[s.n++] = w;
    if (ReduceSimplex(&s)) {
      if (!(vw > 0.0)) {
        out.overlap = true;
        break;
      }
      // Every point x of the previous simplex has vᵀx ≥ |v|², so a tetrahedron with vᵀw > 0
      // cannot hold the origin: "inside" came from rounding on a nearly flat tetrahedron (seen
      // on two separated cylinders). Its closest point to the origin is on a face: take the
      // best face and go on.
      s.n = 4;
      s.v = previous.v;
      s.v[3] = w;
      ClosestFace(&s);
    }
    const Vector3d v_new = s.Point();
    if (v_new.squaredNorm() >= vv) {
      // No progress (rounding): keep the previous estimate and its simplex.
      s = previous;
      break;
    }
    v = v_new;
  }
  out.v = v;
  return out;
}

// ---- EPA ------------------------------------------------------------------------------------

struct Face {
  std::array<int, 3> i;
  Vector3d n;        // outward unit normal
  double dist = 0;   // n · p0, distance of the plane from the origin
  bool alive = true;
};

bool MakeFace(const std::vector<Vertex>& V, int a, int b, int c, Face* f) {
  const Vector3d n = (V[b].w - V[a].w).cross(V[c].w - V[a].w);
  const double L = n.norm();
  if (!(L > 1e-300)) return false;
  f->i = {a, b, c};
  f->n = n / L;
  f->dist = f->n.dot(V[a].w);
  f->alive = true;
  return true;
}

// Grows the simplex to a tetrahedron enclosing the origin; false if A − B is flat.
bool BlowUp(MinkowskiCores& M, std::vector<Vertex>* V) {
  static const Vector3d kAxes[6] = {Vector3d::UnitX(),  -Vector3d::UnitX(), Vector3d::UnitY(),
                                    -Vector3d::UnitY(), Vector3d::UnitZ(),  -Vector3d::UnitZ()};
  constexpr double kMin = 1e-12;
  if (V->size() == 1) {
    for (const auto& d : kAxes) {
      const Vertex w = M.Support(d);
      if ((w.w - (*V)[0].w).norm() > kMin) {
        V->push_back(w);
        break;
      }
    }
    if (V->size() < 2) return false;
  }
  if (V->size() == 2) {
    const Vector3d u = ((*V)[1].w - (*V)[0].w).normalized();
    const Vector3d p = AnyPerpendicular(u);
    bool added = false;
    for (int k = 0; k < 6 && !added; ++k) {
      const Eigen::AngleAxisd rot(k * M_PI / 3.0, u);
      const Vertex w = M.Support(rot * p);
      const Vector3d rel = w.w - (*V)[0].w;
      if ((rel - rel.dot(u) * u).norm() > kMin) {
        V->push_back(w);
        added = true;
      }
    }
    if (!added) return false;
  }
  if (V->size() == 3) {
    const Vector3d n = ((*V)[1].w - (*V)[0].w).cross((*V)[2].w - (*V)[0].w).normalized();
    bool added = false;
    for (double sgn : {1.0, -1.0}) {
      const Vertex w = M.Support(sgn * n);
      if (std::abs(n.dot(w.w - (*V)[0].w)) > kMin) {
        V->push_back(w);
        added = true;
        break;
      }
    }
    if (!added) return false;
  }
  return V->size() == 4;
}

// EPA on the cores: depth ≥ 0 and outward normal of A − B (which is the A→B normal).
bool RunEpa(MinkowskiCores& M, const Simplex& start, double* depth, Vector3d* n, Vector3d* a,
            Vector3d* b) {
  std::vector<Vertex> V(start.v.begin(), start.v.begin() + start.n);
  if (!BlowUp(M, &V)) return false;
  std::vector<Face> faces;
  const Vector3d centre = 0.25 * (V[0].w + V[1].w + V[2].w + V[3].w);
  static const int kTet[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  for (const auto& t : kTet) {
    Face f;
    if (!MakeFace(V, t[0], t[1], t[2], &f)) return false;
    if (f.n.dot(centre - V[t[0]].w) > 0.0) {  // make it point outwards
      if (!MakeFace(V, t[0], t[2], t[1], &f)) return false;
    }
    faces.push_back(f);
  }
  constexpr double kEpaTolerance = 1e-11;
  int best = -1;
  for (int it = 0; it < kMaxIterations; ++it) {
    best = -1;
    for (int k = 0; k < static_cast<int>(faces.size()); ++k) {
      if (faces[k].alive && (best < 0 || faces[k].dist < faces[best].dist)) best = k;
    }
    if (best < 0) return false;
    const Face f = faces[best];
    const Vertex w = M.Support(f.n);
    if (w.w.dot(f.n) - f.dist <= kEpaTolerance) break;
    const int wi = static_cast<int>(V.size());
    V.push_back(w);
    // Remove the faces w sees; the edges used once among them form the horizon.
    std::vector<std::array<int, 2>> edges;
    for (auto& g : faces) {
      if (!g.alive) continue;
      if (g.n.dot(w.w - V[g.i[0]].w) > 1e-14) {
        g.alive = false;
        for (int e = 0; e < 3; ++e) {
          const std::array<int, 2> edge{g.i[e], g.i[(e + 1) % 3]};
          auto rev = std::find(edges.begin(), edges.end(), std::array<int, 2>{edge[1], edge[0]});
          if (rev != edges.end()) {
            edges.erase(rev);
          } else {
            edges.push_back(edge);
          }
        }
      }
    }
    for (const auto& e : edges) {
      Face g;
      if (MakeFace(V, e[0], e[1], wi, &g)) faces.push_back(g);
    }
    if (faces.size() > 4096) break;
  }
  if (best < 0) return false;
  // Coplanar triangles (e.g. a face of a box–box Minkowski difference split in two) share the
  // plane distance; the projection of the origin lies in one of them: take the face whose
  // unclamped barycentric coordinates of that projection are the least negative.
  const Vector3d proj = faces[best].dist * faces[best].n;
  int chosen = best;
  double chosen_min = -std::numeric_limits<double>::infinity();
  Vector3d chosen_l(1, 0, 0);
  for (int k = 0; k < static_cast<int>(faces.size()); ++k) {
    const Face& g = faces[k];
    if (!(g.alive || k == best)) continue;
    if (std::abs(g.dist - faces[best].dist) > 1e-9 || g.n.dot(faces[best].n) < 1.0 - 1e-9) continue;
    const Vector3d& p0 = V[g.i[0]].w;
    const Vector3d& p1 = V[g.i[1]].w;
    const Vector3d& p2 = V[g.i[2]].w;
    const Vector3d nn = (p1 - p0).cross(p2 - p0);
    const double area2 = nn.squaredNorm();
    if (!(area2 > 0.0)) continue;
    Vector3d l;
    l[0] = (p1 - proj).cross(p2 - proj).dot(nn) / area2;
    l[1] = (p2 - proj).cross(p0 - proj).dot(nn) / area2;
    l[2] = 1.0 - l[0] - l[1];
    if (l.minCoeff() > chosen_min) {
      chosen_min = l.minCoeff();
      chosen = k;
      chosen_l = l;
    }
  }
  const Face& f = faces[chosen];
  Vector3d l = chosen_l;
  if (chosen_min < -1e-9) {  // no face holds it (numerical): clamp onto the best face
    const Face& fb = faces[best];
    l = TriangleWeights(V[fb.i[0]].w - proj, V[fb.i[1]].w - proj, V[fb.i[2]].w - proj);
    *a = l[0] * V[fb.i[0]].a + l[1] * V[fb.i[1]].a + l[2] * V[fb.i[2]].a;
    *b = l[0] * V[fb.i[0]].b + l[1] * V[fb.i[1]].b + l[2] * V[fb.i[2]].b;
  } else {
    l = l.cwiseMax(0.0);
    l /= l.sum();
    *a = l[0] * V[f.i[0]].a + l[1] * V[f.i[1]].a + l[2] * V[f.i[2]].a;
    *b = l[0] * V[f.i[0]].b + l[1] * V[f.i[1]].b + l[2] * V[f.i[2]].b;
  }
  *depth = std::max(0.0, faces[best].dist);
  *n = faces[best].n;
  return true;
}

// GJK/EPA with an optional early stop (cutoff, m; +∞: none). Returns false only if the distance
// is proven ≥ cutoff (then *out is untouched).
bool GjkDistance(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                 const Eigen::Isometry3d& X_WB, double cutoff, DistanceResult* result) {
  MinkowskiCores M(a, X_WA, b, X_WB);
  const double rA = a.inflation(), rB = b.inflation();
  const GjkOutcome g = RunGjk(M, cutoff + rA + rB);
  if (g.beyond) return false;
  if (!g.overlap) {
    Vector3d cA = Vector3d::Zero(), cB = Vector3d::Zero();
    for (int i = 0; i < g.simplex.n; ++i) {
      cA += g.simplex.lambda[i] * g.simplex.v[i].a;
      cB += g.simplex.lambda[i] * g.simplex.v[i].b;
    }
    // v = cA − cB; the normal A → B is −v / |v|.
    const double L = g.v.norm();
    DistanceResult& out = *result;
    out.n_W = -g.v / L;
    out.distance = L - rA - rB;
    out.p_WA = cA + rA * out.n_W;
    out.p_WB = cB - rB * out.n_W;
    return true;
  }
  double depth = 0.0;
  Vector3d n, pa, pb;
  if (!RunEpa(M, g.simplex, &depth, &n, &pa, &pb)) {
    // Flat Minkowski difference (e.g. two coplanar discs): touching, any normal.
    n = Vector3d::UnitZ();
    depth = 0.0;
    pa = pb = X_WA * a.CoreSupport(Vector3d::Zero());
  }
  DistanceResult& out = *result;
  out.n_W = n;
  out.distance = -depth - rA - rB;
  out.p_WA = pa + rA * n;
  out.p_WB = pb - rB * n;
  return true;
}

}  // namespace

DistanceResult SignedDistanceGjk(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                                 const Eigen::Isometry3d& X_WB) {
  if (!a.is_bounded() || !b.is_bounded()) {
    throw std::invalid_argument("SignedDistanceGjk: half spaces have no support function");
  }
  DistanceResult out;
  GjkDistance(a, X_WA, b, X_WB, std::numeric_limits<double>::infinity(), &out);
  return out;
}

bool SignedDistanceBelow(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                         const Eigen::Isometry3d& X_WB, double cutoff, DistanceResult* out) {
  const ShapeType ta = a.type(), tb = b.type();
  if (ta == ShapeType::kHalfSpace && tb == ShapeType::kHalfSpace) {
    throw std::invalid_argument("SignedDistance: two half spaces");
  }
  if (tb == ShapeType::kHalfSpace) {
    *out = ShapeHalfSpace(a, X_WA, X_WB);
  } else if (ta == ShapeType::kHalfSpace) {
    *out = Swapped(ShapeHalfSpace(b, X_WB, X_WA));
  } else if (ta == ShapeType::kSphere && tb == ShapeType::kSphere) {
    *out = SphereSphere(a, X_WA, b, X_WB);
  } else if (IsSwept(a) && IsSwept(b)) {
    *out = SweptSwept(a, X_WA, b, X_WB);
  } else if (ta == ShapeType::kSphere && tb == ShapeType::kBox) {
    *out = SphereBox(a, X_WA, b, X_WB);
  } else if (tb == ShapeType::kSphere && ta == ShapeType::kBox) {
    *out = Swapped(SphereBox(b, X_WB, a, X_WA));
  } else {
    return GjkDistance(a, X_WA, b, X_WB, cutoff, out);
  }
  return true;
}

DistanceResult SignedDistance(const Shape& a, const Eigen::Isometry3d& X_WA, const Shape& b,
                              const Eigen::Isometry3d& X_WB) {
  DistanceResult out;
  SignedDistanceBelow(a, X_WA, b, X_WB, std::numeric_limits<double>::infinity(), &out);
  return out;
}

}  // namespace ikopt
