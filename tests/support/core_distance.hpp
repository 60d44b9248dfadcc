// SPDX-License-Identifier: MIT
// Brute-force distance between a posed convex core and a triangle mesh, for tests' first-touch references.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "icedem/engine/walls.hpp"
#include "icedem/geometry/mesh.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/shapes/polyhedron_contact.hpp"
#include "icedem/shapes/triangle.hpp"

namespace icedem::test {

/// Distance between segments p1-q1 and p2-q2, m (Ericson 2005, Real-Time Collision Detection, sec. 5.1.9).
inline double segment_distance(const math::Vec3<double>& p1, const math::Vec3<double>& q1, const math::Vec3<double>& p2,
                               const math::Vec3<double>& q2) {
  const math::Vec3<double> d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = math::dot(d1, d1), e = math::dot(d2, d2), f = math::dot(d2, r);
  double s = 0, t = 0;
  if (a <= 1e-300 && e <= 1e-300) return math::norm(r);
  if (a <= 1e-300) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = math::dot(d1, r);
    if (e <= 1e-300) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = math::dot(d1, d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return math::norm((p1 + d1 * s) - (p2 + d2 * t));
}

/// Distance between the convex core c placed at (x, q) and the triangles of `mesh` moved by `shift`, m, by brute
/// force over the feature pairs that hold the distance of two disjoint convex polytopes: each core vertex against
/// each triangle, each triangle vertex against each core face (its fan of triangles), each core edge against each
/// triangle edge. Independent of the Voronoi-region narrow phase (shapes/polyhedron_wall.hpp) it checks.
inline double core_mesh_distance(const shapes::CoreView<double>& c, const math::Vec3<double>& x,
                                 const math::Quat<double>& q, const geometry::TriangleMesh& mesh,
                                 const math::Vec3<double>& shift = {}) {
  std::vector<math::Vec3<double>> v(c.n_vertices);
  for (Index k = 0; k < c.n_vertices; ++k) v[k] = x + math::rotate(q, c.vertices[k]);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : mesh.triangles) {
    const std::array<math::Vec3<double>, 3> w{mesh.vertices[t[0]] + shift, mesh.vertices[t[1]] + shift,
                                              mesh.vertices[t[2]] + shift};
    for (const auto& p : v)
      best = std::min(best, math::norm(shapes::closest_point_on_triangle(p, w[0], w[1], w[2]).point - p));
    for (Index f = 0; f < c.n_faces; ++f) {
      const Index b = c.face_begin[f], e = c.face_begin[f + 1];
      for (Index k = b + 1; k + 1 < e; ++k)
        for (const auto& p : w)
          best =
              std::min(best, math::norm(shapes::closest_point_on_triangle(
                                            p, v[c.face_vertices[b]], v[c.face_vertices[k]], v[c.face_vertices[k + 1]])
                                            .point -
                                        p));
    }
    for (Index k = 0; k < c.n_edges; ++k)
      for (int j = 0; j < 3; ++j)
        best = std::min(best, segment_distance(v[c.edge_a[k]], v[c.edge_b[k]], w[j], w[(j + 1) % 3]));
  }
  return best;
}

/// A wall's placed triangles (Simulation::wall_triangles) as a mesh of 3 vertices each.
inline geometry::TriangleMesh mesh_of(const std::vector<Triangle<double>>& tris) {
  geometry::TriangleMesh m;
  for (const auto& t : tris) {
    const Index k = static_cast<Index>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {t.a, t.b, t.c});
    m.triangles.push_back({k, k + 1, k + 2});
  }
  return m;
}

}  // namespace icedem::test
