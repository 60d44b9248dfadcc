// SPDX-License-Identifier: MIT
// Convex polyhedron core: validated faces, edges and vertex fans; convex hull; point, segment and polygon cores
// (host only).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "icedem/core/types.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::geometry {

/// One edge of a convex core: vertices a < b and the two faces that share it.
struct CoreEdge {
  Index a = no_index;      ///< First vertex (the smaller index).
  Index b = no_index;      ///< Second vertex.
  Index left = no_index;   ///< Face whose loop runs a -> b (left of a -> b seen from outside); no_index for a segment.
  Index right = no_index;  ///< Face whose loop runs b -> a; no_index for a segment.
};

/// A convex core: a solid convex polyhedron (dimension 3), or a degenerate core: a flat convex polygon (2), a
/// segment (1) or a point (0). Build it with make_convex_core, convex_hull or make_degenerate_core, which validate
/// it; the functions that take a core (here and in dilated_mass.hpp) take a core so built as valid.
///
/// Dimension 3: faces are convex planar loops, counter-clockwise seen from outside, that close into a convex
/// 2-manifold; every edge lies in exactly two faces. Dimension 2: two faces, the polygon counter-clockwise about
/// face_normals[0] (the front) and the same loop reversed (the back, normal -face_normals[0]); every edge has
/// left = 0 and right = 1. Dimension 1: two vertices, one edge and no faces. Dimension 0: one vertex.
struct ConvexCore {
  int dimension = 3;                             ///< 3 solid, 2 polygon, 1 segment, 0 point (dimensionless).
  std::vector<math::Vec3<double>> vertices;      ///< Vertex positions, m.
  std::vector<std::vector<Index>> faces;         ///< Vertex loops, counter-clockwise seen from outside.
  std::vector<math::Vec3<double>> face_normals;  ///< Outward unit normal of each face (dimensionless).
  std::vector<double> face_offsets;              ///< Plane offset d of each face (n . x = d on the face), m.
  std::vector<CoreEdge> edges;                   ///< Every edge once.
  std::vector<std::vector<Index>> vertex_faces;  ///< Faces around each vertex, counter-clockwise seen from outside.
};

namespace detail {

using PolyVec = math::Vec3<double>;

[[noreturn]] inline void poly_fail(const std::string& what) { throw std::invalid_argument(what); }

inline std::string poly_num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

// Appended piece by piece: g++ 12 warns (-Wrestrict, a false positive) on "(" + std::to_string(a).
inline std::string poly_edge(Index a, Index b) {
  std::string s = "(";
  s += std::to_string(a);
  s += ", ";
  s += std::to_string(b);
  s += ")";
  return s;
}

inline bool poly_finite(const PolyVec& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

inline PolyVec poly_mean(const std::vector<PolyVec>& pts) {
  PolyVec m{};
  for (const auto& p : pts) m += p;
  return m / static_cast<double>(pts.size());
}

/// Largest distance of the points from their mean, m: the length scale of the tolerances.
inline double poly_size(const std::vector<PolyVec>& pts) {
  const PolyVec m = poly_mean(pts);
  double h = 0.0;
  for (const auto& p : pts) h = std::max(h, norm(p - m));
  return h;
}

/// Relative tolerance of planarity, convexity and coincidence: 1e-9 of the core's size.
inline constexpr double poly_rel_tol = 1e-9;

inline Eigen::Matrix3d poly_outer(const PolyVec& a, const PolyVec& b) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = a[i] * b[j];
  return m;
}
inline Eigen::Matrix3d poly_sym_outer(const PolyVec& a, const PolyVec& b) {
  return poly_outer(a, b) + poly_outer(b, a);
}

/// A unit vector perpendicular to the unit vector e.
inline PolyVec poly_perpendicular(const PolyVec& e) {
  const PolyVec axis = std::abs(e.x) <= std::abs(e.y) && std::abs(e.x) <= std::abs(e.z) ? PolyVec{1, 0, 0}
                       : std::abs(e.y) <= std::abs(e.z)                                 ? PolyVec{0, 1, 0}
                                                                                        : PolyVec{0, 0, 1};
  return normalized_or_zero(cross(e, axis));
}

/// Newell's area vector of a planar loop: 2 * area * unit normal (right-hand rule of the loop), m^2.
inline PolyVec poly_newell(const std::vector<PolyVec>& v, const std::vector<Index>& loop) {
  PolyVec n{};
  for (std::size_t k = 0; k < loop.size(); ++k) n += cross(v[loop[k]], v[loop[(k + 1) % loop.size()]]);
  return n;
}

/// Volume, first moment int x dV (m^4) and second moment int x x^T dV (m^5) of a body, about a reference point.
struct BodyMoments {
  double volume = 0.0;
  PolyVec first{};
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();

  /// Adds a part whose moments v, f, s are about the point a (coordinates x = a + q).
  void add(const PolyVec& a, double v, const PolyVec& f, const Eigen::Matrix3d& s) {
    volume += v;
    first += v * a + f;
    second += v * poly_outer(a, a) + poly_sym_outer(a, f) + s;
  }
};

/// Solid polyhedron by tetrahedra fans from the reference point (vertices are given relative to it): the
/// tetrahedron (0, p, q, w) has volume V = p . (q x w) / 6, first moment V (p + q + w) / 4 and second moment
/// V / 20 (p p^T + q q^T + w w^T + s s^T), s = p + q + w (the simplex moment formula; Eberly, "Polyhedral Mass
/// Properties (Revisited)", 2002; Mirtich, J. Graphics Tools 1(2), 1996).
inline void add_solid(BodyMoments& m, const std::vector<PolyVec>& v, const std::vector<std::vector<Index>>& faces) {
  for (const auto& f : faces) {
    for (std::size_t k = 1; k + 1 < f.size(); ++k) {
      const PolyVec p = v[f[0]], q = v[f[k]], w = v[f[k + 1]];
      const double vol = dot(p, cross(q, w)) / 6.0;
      const PolyVec s = p + q + w;
      m.add(PolyVec{}, vol, (vol / 4.0) * s,
            (vol / 20.0) * (poly_outer(p, p) + poly_outer(q, q) + poly_outer(w, w) + poly_outer(s, s)));
    }
  }
}

/// Strictly convex 2D hull (Andrew's monotone chain) of points given by their coordinates along u and w;
/// returns indices into pts, counter-clockwise about u x w, without collinear points (cross > eps, m^2).
inline std::vector<Index> poly_hull_2d(const std::vector<std::pair<double, double>>& pts, double eps) {
  std::vector<Index> order(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) order[i] = static_cast<Index>(i);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return pts[a] < pts[b]; });
  auto turn = [&](Index o, Index a, Index b) {
    return (pts[a].first - pts[o].first) * (pts[b].second - pts[o].second) -
           (pts[a].second - pts[o].second) * (pts[b].first - pts[o].first);
  };
  std::vector<Index> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], order[i]) <= eps) --k;
    h[k++] = order[i];
  }
  for (std::size_t i = order.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(h[k - 2], h[k - 1], order[i]) <= eps) --k;
    h[k++] = order[i];
  }
  h.resize(k > 0 ? k - 1 : 0);
  return h;
}

}  // namespace detail

/// Validates and completes a solid convex core from its vertices (m) and face loops (counter-clockwise seen from
/// outside). Throws std::invalid_argument, naming the problem and what is allowed, before any other work, for:
/// fewer than 4 vertices or faces, non-finite or coincident vertices (within 1e-9 of the core's size h), a face
/// of fewer than 3 vertices, a bad or repeated index, an unused vertex, an open or non-manifold surface (every
/// edge in exactly two faces, once in each direction), a face of zero area, a non-planar face (within 1e-9 h), a
/// non-convex face corner, coplanar vertices (zero volume), inward faces (negative volume), a vertex in front of a
/// face plane (non-convex, beyond 1e-9 h), coplanar neighbouring faces (dihedral angle pi: merge them), a surface
/// that is not a sphere (V - E + F != 2).
[[nodiscard]] inline ConvexCore make_convex_core(std::vector<math::Vec3<double>> vertices,
                                                 std::vector<std::vector<Index>> faces) {
  using detail::poly_fail;
  using detail::poly_num;
  using V3 = math::Vec3<double>;
  const std::string who = "make_convex_core: ";
  const std::size_t nv = vertices.size();
  if (nv < 4) {
    poly_fail(who + std::to_string(nv) +
              " vertices; a solid core needs at least 4 non-coplanar vertices (make_degenerate_core takes a point, "
              "a segment or a flat polygon)");
  }
  if (faces.size() < 4) {
    poly_fail(who + std::to_string(faces.size()) + " faces; a closed polyhedron has at least 4");
  }
  for (std::size_t i = 0; i < nv; ++i) {
    if (!detail::poly_finite(vertices[i])) poly_fail(who + "vertex " + std::to_string(i) + " is not finite");
  }
  const double h = detail::poly_size(vertices);
  const double tol = detail::poly_rel_tol * h;
  for (std::size_t i = 0; i < nv; ++i) {
    for (std::size_t j = i + 1; j < nv; ++j) {
      if (norm(vertices[i] - vertices[j]) <= tol) {
        poly_fail(who + "vertices " + std::to_string(i) + " and " + std::to_string(j) +
                  " coincide; allowed: vertices more than 1e-9 of the core's size apart");
      }
    }
  }
  // Topology: face loops, directed edges, closedness.
  std::vector<int> uses(nv, 0);
  std::map<std::pair<Index, Index>, Index> owner;  // directed edge -> the face whose loop runs along it
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& loop = faces[f];
    const std::string fname = "face " + std::to_string(f);
    if (loop.size() < 3) {
      poly_fail(who + fname + " has " + std::to_string(loop.size()) + " vertices; a face needs at least 3");
    }
    for (std::size_t k = 0; k < loop.size(); ++k) {
      if (loop[k] >= nv) {
        poly_fail(who + fname + " names vertex " + std::to_string(loop[k]) + "; allowed: 0 to " +
                  std::to_string(nv - 1));
      }
      for (std::size_t j = 0; j < k; ++j) {
        if (loop[j] == loop[k]) poly_fail(who + fname + " visits vertex " + std::to_string(loop[k]) + " twice");
      }
    }
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const Index a = loop[k], b = loop[(k + 1) % loop.size()];
      ++uses[a];
      const auto [it, fresh] = owner.emplace(std::make_pair(a, b), static_cast<Index>(f));
      if (!fresh) {
        poly_fail(who + "edge " + detail::poly_edge(a, b) + " runs the same way in faces " +
                  std::to_string(it->second) + " and " + std::to_string(f) +
                  "; allowed: each edge once in each direction (faces oriented alike, counter-clockwise seen "
                  "from outside)");
      }
    }
  }
  for (std::size_t i = 0; i < nv; ++i) {
    if (uses[i] == 0)
      poly_fail(who + "vertex " + std::to_string(i) + " is in no face; allowed: every vertex in a face");
  }
  for (const auto& [ab, f] : owner) {
    if (owner.find({ab.second, ab.first}) == owner.end()) {
      poly_fail(who + "the surface is open: edge " + detail::poly_edge(ab.first, ab.second) + " of face " +
                std::to_string(f) + " is in no other face; allowed: every edge in exactly two faces");
    }
  }
  const std::size_t ne = owner.size() / 2;
  if (nv + faces.size() != ne + 2) {
    poly_fail(who + "V - E + F = " + std::to_string(static_cast<long>(nv + faces.size()) - static_cast<long>(ne)) +
              "; a convex polyhedron's surface has V - E + F = 2");
  }
  // Vertex fans: walk across each face's incoming edge (prev -> v) to the face on its other side, which turns
  // counter-clockwise about v seen from outside.
  std::vector<std::vector<Index>> vertex_faces(nv);
  {
    std::vector<Index> first_face(nv, no_index);
    for (std::size_t f = 0; f < faces.size(); ++f) {
      for (const Index v : faces[f]) {
        if (first_face[v] == no_index) first_face[v] = static_cast<Index>(f);
      }
    }
    for (std::size_t v = 0; v < nv; ++v) {
      Index f = first_face[v];
      do {
        vertex_faces[v].push_back(f);
        const auto& loop = faces[f];
        const auto at =
            static_cast<std::size_t>(std::find(loop.begin(), loop.end(), static_cast<Index>(v)) - loop.begin());
        const Index prev = loop[(at + loop.size() - 1) % loop.size()];
        f = owner.at({static_cast<Index>(v), prev});
      } while (f != first_face[v] && vertex_faces[v].size() <= static_cast<std::size_t>(uses[v]));
      if (vertex_faces[v].size() != static_cast<std::size_t>(uses[v])) {
        poly_fail(who + "vertex " + std::to_string(v) +
                  " is not a manifold vertex (its faces form more than one fan); allowed: one fan of faces");
      }
    }
  }
  // Geometry: planar, convex faces with outward normals.
  std::vector<V3> normals(faces.size());
  std::vector<double> offsets(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& loop = faces[f];
    const std::string fname = "face " + std::to_string(f);
    const V3 an = detail::poly_newell(vertices, loop);
    if (norm(an) <= tol * h) poly_fail(who + fname + " has zero area; allowed: > (1e-9 h)^2");
    const V3 n = an / norm(an);
    V3 c{};
    for (const Index v : loop) c += vertices[v];
    c = c / static_cast<double>(loop.size());
    const double d = dot(n, c);
    for (const Index v : loop) {
      const double off = dot(n, vertices[v]) - d;
      if (std::abs(off) > tol) {
        poly_fail(who + fname + " is not planar: vertex " + std::to_string(v) + " is " + poly_num(off) +
                  " m off its plane; allowed: within 1e-9 of the core's size (" + poly_num(tol) + " m)");
      }
    }
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const V3 e1 = vertices[loop[k]] - vertices[loop[(k + loop.size() - 1) % loop.size()]];
      const V3 e2 = vertices[loop[(k + 1) % loop.size()]] - vertices[loop[k]];
      if (!(dot(cross(e1, e2), n) > detail::poly_rel_tol * norm(e1) * norm(e2))) {
        poly_fail(who + fname + " is not convex at vertex " + std::to_string(loop[k]) +
                  " (a straight or reflex corner); allowed: strictly convex face loops");
      }
    }
    normals[f] = n;
    offsets[f] = d;
  }
  {
    detail::BodyMoments m;
    std::vector<V3> rel(vertices);
    const V3 o = detail::poly_mean(vertices);
    for (auto& p : rel) p -= o;
    detail::add_solid(m, rel, faces);
    if (std::abs(m.volume) <= 1e-12 * h * h * h) {
      poly_fail(who + "the vertices are coplanar (volume " + poly_num(m.volume) +
                " m^3); a solid core needs at least 4 non-coplanar vertices (make_degenerate_core takes a flat "
                "polygon)");
    }
    if (m.volume < 0.0) {
      poly_fail(who + "the faces are inward (signed volume " + poly_num(m.volume) +
                " m^3); allowed: > 0, every face counter-clockwise seen from outside");
    }
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t v = 0; v < nv; ++v) {
      const double off = dot(normals[f], vertices[v]) - offsets[f];
      if (off > tol) {
        poly_fail(who + "the core is not convex: vertex " + std::to_string(v) + " lies " + poly_num(off) +
                  " m in front of face " + std::to_string(f) +
                  "; allowed: every vertex on or behind every face "
                  "plane within 1e-9 of the core's size (" +
                  poly_num(tol) + " m)");
      }
    }
  }
  ConvexCore core;
  core.dimension = 3;
  for (const auto& [ab, f] : owner) {
    if (ab.first > ab.second) continue;
    const Index right = owner.at({ab.second, ab.first});
    if (norm(cross(normals[f], normals[right])) <= detail::poly_rel_tol && dot(normals[f], normals[right]) > 0.0) {
      poly_fail(who + "faces " + std::to_string(f) + " and " + std::to_string(right) + " are coplanar across edge " +
                detail::poly_edge(ab.first, ab.second) + "; allowed: dihedral angles < pi (merge them into one face)");
    }
    core.edges.push_back({ab.first, ab.second, f, right});
  }
  core.vertices = std::move(vertices);
  core.faces = std::move(faces);
  core.face_normals = std::move(normals);
  core.face_offsets = std::move(offsets);
  core.vertex_faces = std::move(vertex_faces);
  return core;
}

/// Convex hull of points (m) as a solid core: every plane through three points with all points on or behind it
/// (within 1e-9 of the points' size) is a face, its points ordered by a strictly convex 2D hull, so points inside
/// the hull, inside a face or on an edge are dropped. O(n^4) worst case: for cores of tens of vertices.
/// Throws std::invalid_argument for fewer than 4 non-coplanar points or a non-finite point.
[[nodiscard]] inline ConvexCore convex_hull(const std::vector<math::Vec3<double>>& points) {
  using V3 = math::Vec3<double>;
  const std::string who = "convex_hull: ";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!detail::poly_finite(points[i])) detail::poly_fail(who + "point " + std::to_string(i) + " is not finite");
  }
  const double h = points.empty() ? 0.0 : detail::poly_size(points);
  const double tol = detail::poly_rel_tol * h;
  std::vector<V3> p;
  for (const auto& q : points) {
    if (std::none_of(p.begin(), p.end(), [&](const V3& s) { return norm(s - q) <= tol; })) p.push_back(q);
  }
  if (p.size() < 4) {
    detail::poly_fail(who + std::to_string(p.size()) +
                      " distinct points; a solid core needs at least 4 non-coplanar points");
  }
  const std::size_t n = p.size();
  std::map<std::vector<Index>, V3> planes;  // points on the plane -> its outward normal
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      for (std::size_t k = j + 1; k < n; ++k) {
        const V3 c = cross(p[j] - p[i], p[k] - p[i]);
        if (norm(c) <= tol * h) continue;
        const V3 nrm = c / norm(c);
        bool pos = false, neg = false;
        std::vector<Index> on;
        for (std::size_t q = 0; q < n && !(pos && neg); ++q) {
          const double s = dot(nrm, p[q] - p[i]);
          if (s > tol) {
            pos = true;
          } else if (s < -tol) {
            neg = true;
          } else {
            on.push_back(static_cast<Index>(q));
          }
        }
        if (pos && neg) continue;
        if (!pos && !neg) {
          detail::poly_fail(who + "the points are coplanar; a solid core needs at least 4 non-coplanar points");
        }
        planes.emplace(on, pos ? -nrm : nrm);
      }
    }
  }
  std::vector<std::vector<Index>> faces;
  std::vector<Index> remap(n, no_index);
  std::vector<V3> verts;
  for (const auto& [on, nrm] : planes) {
    const V3 u = detail::poly_perpendicular(nrm);
    const V3 w = cross(nrm, u);
    std::vector<std::pair<double, double>> uv;
    for (const Index q : on) uv.emplace_back(dot(p[q], u), dot(p[q], w));
    std::vector<Index> face;
    for (const Index k : detail::poly_hull_2d(uv, tol * h)) {
      const Index q = on[k];
      if (remap[q] == no_index) {
        remap[q] = static_cast<Index>(verts.size());
        verts.push_back(p[q]);
      }
      face.push_back(remap[q]);
    }
    faces.push_back(std::move(face));
  }
  return make_convex_core(std::move(verts), std::move(faces));
}

/// A degenerate core from its points (m): one point, two distinct points (a segment), or three or more points
/// of a planar, strictly convex polygon in loop order (either sense; the front normal follows the loop by the
/// right-hand rule). Throws std::invalid_argument naming the problem for no point, a non-finite point, coincident
/// points, a non-planar loop (beyond 1e-9 of its size), or a loop that is not strictly convex.
[[nodiscard]] inline ConvexCore make_degenerate_core(std::vector<math::Vec3<double>> points) {
  using V3 = math::Vec3<double>;
  const std::string who = "make_degenerate_core: ";
  if (points.empty()) detail::poly_fail(who + "no points; allowed: 1 (point), 2 (segment) or >= 3 (polygon)");
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!detail::poly_finite(points[i])) detail::poly_fail(who + "point " + std::to_string(i) + " is not finite");
  }
  ConvexCore core;
  const std::size_t n = points.size();
  const double h = detail::poly_size(points);
  const double tol = detail::poly_rel_tol * h;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (n > 1 && norm(points[i] - points[j]) <= tol) {
        detail::poly_fail(who + "points " + std::to_string(i) + " and " + std::to_string(j) +
                          " coincide; allowed: points more than 1e-9 of the core's size apart");
      }
    }
  }
  core.dimension = n >= 3 ? 2 : static_cast<int>(n) - 1;
  if (n == 2) core.edges.push_back({0, 1, no_index, no_index});
  if (n >= 3) {
    std::vector<Index> loop(n);
    for (std::size_t i = 0; i < n; ++i) loop[i] = static_cast<Index>(i);
    const V3 an = detail::poly_newell(points, loop);
    if (norm(an) <= tol * h) detail::poly_fail(who + "the polygon has zero area; allowed: > (1e-9 h)^2");
    const V3 nrm = an / norm(an);
    const double d = dot(nrm, detail::poly_mean(points));
    for (std::size_t i = 0; i < n; ++i) {
      const double off = dot(nrm, points[i]) - d;
      if (std::abs(off) > tol) {
        detail::poly_fail(who + "the polygon is not planar: point " + std::to_string(i) + " is " +
                          detail::poly_num(off) + " m off its plane; allowed: within 1e-9 of its size (" +
                          detail::poly_num(tol) + " m)");
      }
    }
    // Strictly convex and simple: every other point strictly left of every edge.
    for (std::size_t i = 0; i < n; ++i) {
      const V3 a = points[i], e = points[(i + 1) % n] - a;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i || j == (i + 1) % n) continue;
        if (!(dot(cross(e, points[j] - a), nrm) > detail::poly_rel_tol * norm(e) * norm(points[j] - a))) {
          detail::poly_fail(who + "the polygon is not strictly convex: point " + std::to_string(j) +
                            " is not inside edge " +
                            detail::poly_edge(static_cast<Index>(i), static_cast<Index>((i + 1) % n)) +
                            "; allowed: a strictly convex loop (no straight or reflex corner)");
        }
      }
      core.edges.push_back({static_cast<Index>(std::min(i, (i + 1) % n)), static_cast<Index>(std::max(i, (i + 1) % n)),
                            static_cast<Index>(i + 1 < n ? 0 : 1), static_cast<Index>(i + 1 < n ? 1 : 0)});
    }
    std::vector<Index> back(loop.rbegin(), loop.rend());
    core.faces = {loop, back};
    core.face_normals = {nrm, -nrm};
    core.face_offsets = {d, -d};
    core.vertex_faces.assign(n, std::vector<Index>{0, 1});
  }
  core.vertices = std::move(points);
  return core;
}

}  // namespace icedem::geometry
