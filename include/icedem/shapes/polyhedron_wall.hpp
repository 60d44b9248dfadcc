// SPDX-License-Identifier: MIT
// Narrow phase of a dilated convex polyhedron and one wall triangle: feature pairs in their Voronoi regions of
// the core and of the mesh around the triangle, one contact point each.
#pragma once

#include <cmath>

#include "icedem/contact/concepts.hpp"
#include "icedem/core/macros.hpp"
#include "icedem/core/types.hpp"
#include "icedem/math/vec3.hpp"
#include "icedem/shapes/polyhedron_contact.hpp"

namespace icedem::shapes {

/// What polyhedron_triangle_contacts found.
template <class T>
struct PolyhedronWallStatus {
  int emitted = 0;            ///< Contact points emitted (at most K).
  int dropped = 0;            ///< Touching feature pairs beyond K, the shallowest, not emitted.
  bool intersecting = false;  ///< The core and the triangle intersect: nothing is emitted.
  T max_overlap = T(0);       ///< Overlap r - d of the deepest emitted point, m (0 when none).
};

/// A mesh around one triangle as polyhedron_triangle_contacts asks of it (the engine answers from an element's
/// wall rows, engine/wall_pass.hpp). The triangle's features are numbered: vertices 0, 1, 2 (a, b, c), edges
/// 0, 1, 2 (a -> b, b -> c, c -> a), faces 0 (front, normal (b - a) x (c - a)) and 1 (back). A mesh answers:
/// - `edge(k, u)`: whether the unit direction u, leaving edge k (perpendicular to it) toward the core, lies in
///   the mesh edge's Voronoi region: outside every triangle that holds the edge (each one's edge cone), the edge
///   not flat (two coplanar triangles across it are one face: no edge), and this triangle the edge's owner (of
///   the triangles holding it, the one that emits it: a shared edge is found once);
/// - `vertex(k, u)`: whether u, leaving vertex k toward the core, lies strictly inside the mesh vertex's normal
///   cone (u . (w - v) < 0 for every mesh neighbour w: empty for a vertex of a flat fan or one on a straight
///   crease, whose faces and edges hold the contact), this triangle the vertex's owner;
/// - `face(side, p, foot, h)`: whether the contact of a core vertex p at plane distance h (m) over this
///   triangle's face `side`, its foot at `foot`, is this triangle's: not one that a coplanar neighbour holding
///   the foot reaches no farther (the strict order of distance, then row): a vertex over the shared edge of
///   two coplanar triangles is found once.
/// The shape's own triangle-only tests (the triangle as a flat core: its face prisms, its edges' half planes, its
/// vertices' cones) come first; the mesh's only narrow them.
template <class M, class T>
concept WallMesh = requires(const M& m, int k, const math::Vec3<T>& u, T h) {
  { m.edge(k, u) } -> std::convertible_to<bool>;
  { m.vertex(k, u) } -> std::convertible_to<bool>;
  { m.face(k, u, u, h) } -> std::convertible_to<bool>;
};

/// A mesh of the one triangle alone (a test's wall, or a triangle with no neighbours): every feature its own.
struct LoneTriangle {
  template <class V>
  ICEDEM_HD bool edge(int, const V&) const {
    return true;
  }
  template <class V>
  ICEDEM_HD bool vertex(int, const V&) const {
    return true;
  }
  template <class V, class T>
  ICEDEM_HD bool face(int, const V&, const V&, T) const {
    return true;
  }
};

/// Whether core a (placed by pa, dilated by r, m; reach, m: its table reach, farthest core vertex + r) surely does
/// not touch the wall triangle (tri_a, tri_b, tri_c) (world, m): their distance is above r by more than the
/// round-off of either side (polyhedron_apart_tol of the coordinate scale S = |x_a|_1 + reach + |tri_a|_1), so
/// that polyhedron_triangle_contacts would emit nothing, drop nothing and find them apart, and may be skipped (as
/// polyhedra_apart for two cores: every candidate distance there is that of a point of the core from one of the
/// triangle, so at least their distance less round-off). False says nothing. Two kinds of separating axis, each a
/// lower bound on the distance: the triangle's normal (its plane: a floe beside a hull's bottom or deck), then
/// each face normal of the core (a hull triangle whose plane cuts through the floe's footprint but which lies
/// beside it), O(V) and O(F (V + 3)).
template <class T>
ICEDEM_HD bool polyhedron_triangle_apart(const CoreView<T>& a, const Pose<T>& pa, T r, T reach,
                                         const math::Vec3<T>& tri_a, const math::Vec3<T>& tri_b,
                                         const math::Vec3<T>& tri_c) {
  using V = math::Vec3<T>;
  const V cr = math::cross(tri_b - tri_a, tri_c - tri_a);
  const T cr_norm = math::norm(cr);
  if (!(cr_norm > T(0))) return false;  // degenerate: the full routine says so
  auto l1 = [](const V& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); };
  const T need = r + polyhedron_apart_tol<T> * (l1(pa.x) + reach + l1(tri_a));
  // The triangle as a core of three world-frame vertices (the identity pose), for polyhedra_apart's axis gaps: its
  // plane from either side, then each core face's outward normal.
  const V tv[3] = {tri_a, tri_b, tri_c};
  CoreView<T> tri;
  tri.vertices = tv;
  tri.n_vertices = 3;
  const Pose<T> world{};
  const V n = cr / cr_norm;
  return detail::axis_gap(tri, world, a, pa, n) > need || detail::axis_gap(tri, world, a, pa, -n) > need ||
         detail::face_axis_apart(a, pa, tri, world, need);
}

/// Contact points of the dilated core a (body frame placed by pa, dilation radius r, m; mass m, kg) with the wall
/// triangle (tri_a, tri_b, tri_c) (world, m; radius 0) of the mesh `mesh` (WallMesh): the polyhedron-polyhedron
/// narrow phase (polyhedron_contacts) with the triangle as a flat core (3 vertices, faces front and back, 3
/// edges whose faces are the two), each mesh feature's region narrowed by its neighbours (WallMesh). Calls
/// emit(key, contact::ContactGeometry<T>, point) once per touching feature pair (distance d < r), at most K
/// times, in ascending key order (polyhedron_key: a is the core, b the triangle with the feature ids above):
/// - each core vertex in the Voronoi region of a triangle face (its prism, inclusive), then each triangle vertex
///   in that of a core face (and strictly in the mesh vertex's cone);
/// - each core edge with each triangle edge (closest points on both segments, the direction in the core edge's
///   cone and in the mesh edge's region: a flat mesh edge has none);
/// - each core vertex against each triangle edge (mesh edge region), each triangle vertex against each core edge
///   (core edge cone, mesh vertex cone);
/// - each core vertex with each triangle vertex (both cones).
/// Normal: unit vector from the core's closest point toward the triangle's; overlap r - d; radius R* = r (a
/// sphere on a plane); point: the triangle's closest point (as a sphere meets a wall, engine/wall_pass.hpp).
/// Over K touching pairs the K deepest are kept (ties to the smaller key), in key order, the rest counted.
/// A core that intersects the triangle (no triangle-only candidate certifies a separating plane, as in
/// polyhedron_contacts) emits nothing and reports intersecting. A degenerate triangle (zero area) has no contact.
template <int K, class T, class Mesh, class Emit>
ICEDEM_HD PolyhedronWallStatus<T> polyhedron_triangle_contacts(const CoreView<T>& a, const Pose<T>& pa, T r, T m,
                                                               const math::Vec3<T>& tri_a, const math::Vec3<T>& tri_b,
                                                               const math::Vec3<T>& tri_c, const Mesh& mesh,
                                                               Emit&& emit) {
  static_assert(K >= 1, "at least one contact point per row");
  using V = math::Vec3<T>;
  PolyhedronWallStatus<T> status;
  // The triangle as a flat core in the world frame: faces 0 (front) and 1 (back), edges a->b, b->c, c->a whose
  // loop runs forward in face 0 (edge_left) and backward in face 1 (edge_right).
  const V tv[3] = {tri_a, tri_b, tri_c};
  const V cr = math::cross(tri_b - tri_a, tri_c - tri_a);
  const T cr_norm = math::norm(cr);
  if (!(cr_norm > T(0))) return status;
  const V n0 = cr / cr_norm;
  const V tn[2] = {n0, -n0};
  const T td[2] = {math::dot(n0, tri_a), -math::dot(n0, tri_a)};
  const Index face_begin[3] = {0, 3, 6};
  const Index face_vertices[6] = {0, 1, 2, 0, 2, 1};
  const Index edge_a[3] = {0, 1, 2}, edge_b[3] = {1, 2, 0}, edge_left[3] = {0, 0, 0}, edge_right[3] = {1, 1, 1};
  CoreView<T> b;
  b.vertices = tv;
  b.n_vertices = 3;
  b.face_normals = tn;
  b.face_offsets = td;
  b.n_faces = 2;
  b.face_begin = face_begin;
  b.face_vertices = face_vertices;
  b.edge_a = edge_a;
  b.edge_b = edge_b;
  b.edge_left = edge_left;
  b.edge_right = edge_right;
  b.n_edges = 3;
  const Pose<T> pb{};
  const detail::PosedCore<T> ca{a, pa}, cb{b, pb};
  detail::DeepestK<T, K> keep;
  detail::PolyCandidate<T> best{0u, T(0), V{}, V{}, V{}};
  bool any = false;
  auto matters = [&](T dist) { return dist < r || !any || dist < best.distance; };
  // Every triangle-only candidate competes for the separation certificate; one the mesh keeps is a contact.
  auto take = [&](const detail::PolyCandidate<T>& c, bool mesh_keeps) {
    if (!any || c.distance < best.distance) best = c;
    any = true;
    if (mesh_keeps && c.distance < r) keep.push({c.key, r - c.distance, c.normal, c.on_b});
  };
  // Core vertex against triangle face, then triangle vertex against core face (a's feature outside).
  for (Index i = 0; i < a.n_vertices; ++i) {
    const V p = ca.vertex(i);
    for (Index f = 0; f < 2; ++f) {
      T h;
      V foot, n;
      if (!detail::vertex_face(p, p, cb, f, h, foot, n)) continue;
      take({polyhedron_key(FeaturePair::vertex_face, i, f), h, -n, p, foot}, h < r && mesh.face(int(f), p, foot, h));
    }
  }
  for (Index f = 0; f < a.n_faces; ++f) {
    for (Index k = 0; k < 3; ++k) {
      const V p = tv[k];
      T h;
      V foot, n;
      if (!detail::vertex_face(p, ca.to_body(p), ca, f, h, foot, n)) continue;
      if (!detail::in_vertex_cone(cb, k, -n)) continue;
      take({polyhedron_key(FeaturePair::face_vertex, f, k), h, n, foot, p}, h < r && mesh.vertex(int(k), -n));
    }
  }
  // Core edge against triangle edge.
  for (Index ea = 0; ea < a.n_edges; ++ea) {
    const V p1 = ca.vertex(a.edge_a[ea]), d1 = ca.vertex(a.edge_b[ea]) - p1;
    const T aa = math::dot(d1, d1);
    for (Index eb = 0; eb < 3; ++eb) {
      const V p2 = tv[eb], d2 = tv[edge_b[eb]] - p2;
      const V rr = p1 - p2;
      const T bb = math::dot(d1, d2), c = math::dot(d1, rr), e = math::dot(d2, d2), f = math::dot(d2, rr);
      const T denom = aa * e - bb * bb;
      if (!(denom > T(1e-20) * (aa * e))) continue;  // parallel: the vertex-edge pairs hold the contact
      const T s = (bb * f - c * e) / denom, t = (aa * f - bb * c) / denom;
      if (!(s >= T(0) && s <= T(1) && t >= T(0) && t <= T(1))) continue;
      const V on_a = p1 + s * d1, on_b = p2 + t * d2;
      const V w = on_b - on_a;
      const T dist = math::norm(w);
      if (!(dist > T(0)) || !matters(dist)) continue;
      const V n = w / dist;
      if (!detail::in_edge_cone(ca, ea, n) || !detail::in_edge_cone(cb, eb, -n)) continue;
      take({polyhedron_key(FeaturePair::edge_edge, ea, eb), dist, n, on_a, on_b}, dist < r && mesh.edge(int(eb), -n));
    }
  }
  // Core vertex against triangle edge, then triangle vertex against core edge.
  for (Index i = 0; i < a.n_vertices; ++i) {
    const V p = ca.vertex(i);
    for (Index e = 0; e < 3; ++e) {
      T dist;
      V foot;
      if (!detail::vertex_on_edge(p, cb, e, dist, foot) || !matters(dist)) continue;
      const V u = (p - foot) / dist;
      if (!detail::in_edge_cone(cb, e, u)) continue;
      take({polyhedron_key(FeaturePair::vertex_edge, i, e), dist, -u, p, foot}, dist < r && mesh.edge(int(e), u));
    }
  }
  for (Index e = 0; e < a.n_edges; ++e) {
    for (Index k = 0; k < 3; ++k) {
      const V p = tv[k];
      T dist;
      V foot;
      if (!detail::vertex_on_edge(p, ca, e, dist, foot) || !matters(dist)) continue;
      const V n = (p - foot) / dist;
      if (!detail::in_edge_cone(ca, e, n) || !detail::in_vertex_cone(cb, k, -n)) continue;
      take({polyhedron_key(FeaturePair::edge_vertex, e, k), dist, n, foot, p}, dist < r && mesh.vertex(int(k), -n));
    }
  }
  // Core vertex against triangle vertex.
  for (Index i = 0; i < a.n_vertices; ++i) {
    const V p = ca.vertex(i);
    for (Index k = 0; k < 3; ++k) {
      const V w = tv[k] - p;
      const T dist = math::norm(w);
      if (!(dist > T(0)) || !matters(dist)) continue;
      const V n = w / dist;
      if (!detail::in_vertex_cone(ca, i, n) || !detail::in_vertex_cone(cb, k, -n)) continue;
      take({polyhedron_key(FeaturePair::vertex_vertex, i, k), dist, n, p, tv[k]}, dist < r && mesh.vertex(int(k), -n));
    }
  }
  if (!any || !(detail::separates(ca, cb, best) || detail::separating_axis(ca, cb, best.normal))) {
    status.intersecting = true;
    return status;
  }
  status.emitted = keep.count;
  status.dropped = keep.dropped;
  for (int k = 0; k < keep.count; ++k) {
    const detail::PolyPoint<T>& p = keep.kept[k];
    emit(p.key, contact::ContactGeometry<T>{p.normal, p.overlap, r, m}, p.point);
    if (p.overlap > status.max_overlap) status.max_overlap = p.overlap;
  }
  return status;
}

}  // namespace icedem::shapes
