// SPDX-License-Identifier: MIT
// A convex core packed into the flat arrays a kernel reads (shapes::CoreView's layout), and framed for a
// dilated-polyhedron table (shapes::DilatedPolyhedron), host only.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/core/types.hpp"
#include "icedem/geometry/convex_core.hpp"
#include "icedem/geometry/dilated_mass.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::geometry {

/// Exclusive limit on the vertices, edges and faces of a packed core (each counted separately): the 14-bit
/// feature ids of the contact keys (shapes::polyhedron_max_features, which the tests hold equal to this).
inline constexpr std::size_t core_table_max_features = std::size_t{1} << 14;

/// The arrays of one core in shapes::CoreView's layout; a CoreView points into them (or into their copies in a
/// backend's vectors). Same vertices, faces and edges as the ConvexCore, in the same order.
struct CoreTable {
  std::vector<math::Vec3<double>> vertices;      ///< Vertex positions, m.
  std::vector<math::Vec3<double>> face_normals;  ///< Outward unit normals (dimensionless).
  std::vector<double> face_offsets;              ///< Plane offsets d (n . x = d), m.
  std::vector<Index> face_begin;                 ///< n_faces + 1 offsets into face_vertices.
  std::vector<Index> face_vertices;              ///< The loops, counter-clockwise seen from outside, concatenated.
  std::vector<Index> edge_a;                     ///< First vertex of each edge.
  std::vector<Index> edge_b;                     ///< Second vertex of each edge.
  std::vector<Index> edge_left;                  ///< Face whose loop runs a -> b (no_index for a segment).
  std::vector<Index> edge_right;                 ///< Face whose loop runs b -> a (no_index for a segment).
};

/// Packs a core built by make_convex_core, convex_hull or make_degenerate_core. Throws std::invalid_argument
/// for a core with 2^14 or more vertices, edges or faces (the contact keys' id width).
[[nodiscard]] inline CoreTable pack_core(const ConvexCore& core) {
  const auto check = [](const char* what, std::size_t n) {
    if (n >= core_table_max_features) {
      throw std::invalid_argument("pack_core: " + std::to_string(n) + " " + what +
                                  "; allowed: fewer than 16384 (the 14-bit feature ids of the contact keys)");
    }
  };
  check("vertices", core.vertices.size());
  check("edges", core.edges.size());
  check("faces", core.faces.size());
  CoreTable t;
  t.vertices = core.vertices;
  t.face_normals = core.face_normals;
  t.face_offsets = core.face_offsets;
  t.face_begin.push_back(0);
  for (const auto& loop : core.faces) {
    t.face_vertices.insert(t.face_vertices.end(), loop.begin(), loop.end());
    t.face_begin.push_back(static_cast<Index>(t.face_vertices.size()));
  }
  for (const auto& e : core.edges) {
    t.edge_a.push_back(e.a);
    t.edge_b.push_back(e.b);
    t.edge_left.push_back(e.left);
    t.edge_right.push_back(e.right);
  }
  return t;
}

/// The buoyant hull of a solid core dilated by r (m): the polyhedron {x : n_f . x <= d_f + r} of its face planes
/// moved out by r, as a core. Its vertices are the points where three moved planes meet and no other plane is
/// passed (within 1e-9 of the core's size), their convex hull its faces: exact also where more than three faces
/// meet at a vertex of the core (the moved planes then part and the hull gains faces). Throws
/// std::invalid_argument for a degenerate core (it has no bounded hull of face planes) or a bad r.
[[nodiscard]] inline ConvexCore offset_hull(const ConvexCore& core, double r) {
  using V3 = math::Vec3<double>;
  if (core.dimension != 3)
    detail::poly_fail("offset_hull: a core of dimension " + std::to_string(core.dimension) +
                      "; allowed: a solid core (3), whose face planes bound a hull");
  if (!(r >= 0.0) || !std::isfinite(r))
    detail::poly_fail("offset_hull: r = " + detail::poly_num(r) + " m is outside the allowed range: finite and >= 0 m");
  const double h = detail::poly_size(core.vertices) + r;
  const double tol = detail::poly_rel_tol * h;
  const std::size_t nf = core.faces.size();
  std::vector<V3> points;
  for (std::size_t i = 0; i < nf; ++i)
    for (std::size_t j = i + 1; j < nf; ++j)
      for (std::size_t k = j + 1; k < nf; ++k) {
        const V3 &a = core.face_normals[i], &b = core.face_normals[j], &c = core.face_normals[k];
        const double det = dot(a, cross(b, c));
        if (std::abs(det) <= 1e-12) continue;  // two of the planes are parallel, or all three share a line
        // Cramer's rule for n_i . x = d_i + r, n_j . x = d_j + r, n_k . x = d_k + r.
        const V3 x = ((core.face_offsets[i] + r) * cross(b, c) + (core.face_offsets[j] + r) * cross(c, a) +
                      (core.face_offsets[k] + r) * cross(a, b)) /
                     det;
        bool inside = true;
        for (std::size_t f = 0; f < nf && inside; ++f)
          inside = dot(core.face_normals[f], x) <= core.face_offsets[f] + r + tol;
        bool known = false;
        for (const V3& p : points) known = known || norm(p - x) <= tol;
        if (inside && !known) points.push_back(x);
      }
  return convex_hull(points);
}

/// A solid core in the body frame of its dilated body, packed for a shape table
/// (shapes::DilatedPolyhedron::Table::add), with what the shape needs per element and the pose that places it.
struct FramedCore {
  CoreTable core;                     ///< The core in the body frame (dilated centroid at 0, principal axes).
  double radius = 0.0;                ///< Dilation radius r, m.
  double volume = 0.0;                ///< Volume of the dilated body, m^3.
  math::Vec3<double> unit_moments{};  ///< Principal moments of inertia per unit density, ascending, m^5.
  double bounding_radius = 0.0;       ///< Largest vertex distance from the centroid + r, m.
  CoreTable hull;                     ///< The buoyant hull (offset_hull) in the body frame.
  double hull_volume = 0.0;           ///< Its volume, m^3.
  math::Vec3<double> position{};      ///< The dilated centroid in the input frame, m.
  math::Quat<double> orientation{};   ///< Body -> input frame: x_input = position + rotate(orientation, x_body).
};

/// Frames a solid core given in any frame (m; the world frame of a floe cut from a field) for a dilated-polyhedron
/// table: its body frame and mass properties per unit density by to_body_frame (dilated_mass.hpp: exact for the
/// dilated body), its buoyant hull. An element added at `position` with orientation `orientation` reproduces the
/// input vertices. Throws std::invalid_argument as to_body_frame and offset_hull, and as pack_core.
[[nodiscard]] inline FramedCore frame_core(const ConvexCore& core, double r) {
  const BodyFramePolyhedron body = to_body_frame(core, r, 1.0);
  FramedCore f;
  f.core = pack_core(body.core);
  f.radius = r;
  f.volume = body.mass.volume;
  f.unit_moments = body.mass.principal_moments;
  f.bounding_radius = body.bounding_radius;
  const ConvexCore hull = offset_hull(body.core, r);
  f.hull = pack_core(hull);
  f.hull_volume = steiner_measures(hull).volume;
  f.position = body.position;
  f.orientation = body.orientation;
  return f;
}

}  // namespace icedem::geometry
