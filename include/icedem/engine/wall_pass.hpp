// SPDX-License-Identifier: MIT
// Element-wall contacts: the candidate scan at a rebuild and the contact pass of each step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "icedem/contact/concepts.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/views.hpp"
#include "icedem/engine/wall_grid.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/neighbor/history.hpp"
#include "icedem/shapes/concepts.hpp"
#include "icedem/shapes/polyhedron_contact.hpp"
#include "icedem/shapes/sphere.hpp"
#include "icedem/shapes/triangle.hpp"

namespace icedem::detail {

/// Element-wall contacts: one law evaluation per candidate row, written per row (the load on
/// the wall, and the torque on the element) for ElementPass to gather. A pass of its own, not
/// part of ElementPass: few elements touch a wall, and the triangle geometry and the contact law
/// would raise the registers of every element's gather (measured 128 per thread with them).
template <class Shape, class Law, class T>
struct WallPass {
  /// A shape that meets walls by its features (shapes::wall_features_of) keys its K slots per row.
  static constexpr bool featured = shapes::wall_features_of<Shape>();
  using Slot = std::conditional_t<featured, neighbor::KeyedHistory<typename Law::History>, typename Law::History>;
  ElementView<T> e;
  WallView<T, Slot> walls;
  MaterialTable<Law, T> materials;
  T time;
  T dt;
  Law law;
  const typename Shape::Geometry* geometry = nullptr;           // oriented shapes: their rows
  shapes::table_view_t<Shape> table{};                          // the shape's table (shapes::TabledShape)
  shapes::PairStatus<T>* status = nullptr;                      // per row, featured shapes (the run guard)
  static constexpr int slots = shapes::wall_slots_of<Shape>();  // history slots per row

  /// The contact of row entry q (closest point `point`, squared distance d2, on `feature`) is
  /// dropped when its point also lies on another touching triangle o that reaches the sphere
  /// with a smaller key (squared distance, then feature face < edge < vertex, then row index).
  /// The key is a strict total order, so of every group of triangles sharing the contact region
  /// the best survives: a sphere near a shared edge or vertex of a flat or convex mesh feels one
  /// contact, not one per triangle; in a concave corner each point lies on one triangle only and
  /// both act. "Lies on" allows 1e-6 r: far above round-off, far below any contact geometry.
  /// Returns the first row o that shadows q, or `end` when q keeps its contact.
  ICEDEM_HD PairIndex shadower(const math::Vec3<T>& x, T r2, PairIndex q, const math::Vec3<T>& point, T d2,
                               shapes::Feature feature, PairIndex begin, PairIndex end) const {
    const T on = r2 * T(1e-12);  // (1e-6 r)^2
    for (PairIndex o = begin; o < end; ++o) {
      if (o == q) continue;
      const Triangle<T> tri = walls.triangles[walls.triangle[o]];
      if (detail::distance2(point, tri) > on) continue;
      const shapes::ClosestPoint<T> cp = shapes::closest_point_on_triangle(x, tri.a, tri.b, tri.c);
      const T od2 = math::norm2(cp.point - x);
      if (od2 >= r2) continue;
      if (od2 < d2 || (od2 == d2 && (cp.feature < feature || (cp.feature == feature && o < q)))) return o;
    }
    return end;
  }
  ICEDEM_HD bool shadowed(const math::Vec3<T>& x, T r2, PairIndex q, const math::Vec3<T>& point, T d2,
                          shapes::Feature feature, PairIndex begin, PairIndex end) const {
    return shadower(x, r2, q, point, d2, feature, begin, end) != end;
  }

  /// True when a history holds nothing (all bytes zero, as History{} of the laws' plain structs).
  ICEDEM_HD static bool at_rest(const typename Law::History& h) {
    const unsigned char* b = reinterpret_cast<const unsigned char*>(&h);
    for (unsigned k = 0; k < sizeof(h); ++k)
      if (b[k] != 0) return false;
    return true;
  }

  /// An oriented shape: each of its wall spheres (shapes::wall_spheres_of) meets the rows as a
  /// sphere does (the hand-over and the shadowing below), its history in slot s of each row;
  /// a row's outputs sum its spheres' contacts in the shape's order, the arm from the centroid.
  ICEDEM_HD void oriented(Index i) const {
    const PairIndex begin = walls.offset[i], end = walls.offset[i + 1];
    if (begin == end) return;
    const math::Vec3<T> x = e.x[i], v = e.v[i], w = e.w[i];
    const T m = e.mass[i];
    for (PairIndex q = begin; q < end; ++q) {
      walls.wall_force[q] = {};
      walls.wall_moment[q] = {};
      walls.element_torque[q] = {};
    }
    const shapes::Body<T, typename Shape::Geometry> body{x, e.q[i], geometry[i], m};
    shapes::wall_contact_spheres_of<Shape>(table, body, [&](unsigned s, const math::Vec3<T>& c, T rs) {
      const T r2 = rs * rs;
      auto slot = [&](PairIndex q) -> typename Law::History& { return walls.history[std::size_t(q) * slots + s]; };
      for (PairIndex q = begin; q < end; ++q) {
        if (at_rest(slot(q))) continue;
        const Triangle<T> tri = walls.triangles[walls.triangle[q]];
        const shapes::ClosestPoint<T> cp = shapes::closest_point_on_triangle(c, tri.a, tri.b, tri.c);
        const T d2 = math::norm2(cp.point - c);
        if (d2 >= r2) continue;
        const PairIndex by = shadower(c, r2, q, cp.point, d2, cp.feature, begin, end);
        if (by != end && at_rest(slot(by))) {
          slot(by) = slot(q);
          slot(q) = {};
        }
      }
      for (PairIndex q = begin; q < end; ++q) {
        const unsigned tri_id = walls.triangle[q];
        const Triangle<T> tri = walls.triangles[tri_id];
        const shapes::ClosestPoint<T> cp = shapes::closest_point_on_triangle(c, tri.a, tri.b, tri.c);
        const T d2 = math::norm2(cp.point - c);
        if (d2 >= r2 || shadowed(c, r2, q, cp.point, d2, cp.feature, begin, end)) {
          slot(q) = {};
          continue;
        }
        const unsigned wall = walls.wall_of[tri_id];
        const WallMotion<T> motion = walls.motion[wall];
        const auto pc = shapes::Sphere<T>::wall_contact(c, rs, m, cp.point);
        const math::Vec3<T> arm = pc.point - x;
        const contact::RelativeMotion<T> rel{motion.velocity_at(pc.point, time) - (v + math::cross(w, arm)),
                                             motion.angular_velocity_at(time) - w};
        const auto& pm = materials(e.material[i], walls.wall_material[wall]);
        const contact::ContactForce<T> cf = law(pm, pc.geometry, rel, slot(q), dt);
        walls.wall_force[q] -= cf.force;
        walls.wall_moment[q] += math::cross(pc.point - motion.pivot_at(time), -cf.force) - cf.moment;
        walls.element_torque[q] += math::cross(arm, cf.force) + cf.moment;
      }
    });
  }

  ICEDEM_HD void operator()(Index i) const {
    if constexpr (featured)
      faceted(i);
    else if constexpr (Shape::oriented)
      oriented(i);
    else
      sphere(i);
  }

  /// The mesh around row q's triangle as shapes::polyhedron_triangle_contacts asks of it
  /// (shapes::WallMesh), answered from the element's other rows [begin, end): every triangle
  /// that holds a feature within the core's reach is a row (the scan takes all triangles within
  /// the bounding radius + skin). Two triangles share a vertex where their vertices coincide
  /// within 1e-6 of the element's bounding radius (as `shadower`'s "lies on"); `tol` is the
  /// shapes' region tolerance.
  struct RowMesh {
    const WallPass* pass;
    PairIndex q, begin, end;
    Triangle<T> tri;
    T on2;  // (1e-6 bounding radius)^2, m^2

    ICEDEM_HD static math::Vec3<T> corner(const Triangle<T>& t, int k) { return k == 0 ? t.a : (k == 1 ? t.b : t.c); }
    ICEDEM_HD Triangle<T> row(PairIndex o) const { return pass->walls.triangles[pass->walls.triangle[o]]; }
    /// The corner of t at p (0, 1, 2), or -1.
    ICEDEM_HD int corner_at(const Triangle<T>& t, const math::Vec3<T>& p) const {
      for (int k = 0; k < 3; ++k)
        if (math::norm2(corner(t, k) - p) <= on2) return k;
      return -1;
    }
    /// Edge k (corner k to corner k + 1): outside every triangle holding it, not flat, and this
    /// row the lowest that holds it.
    ICEDEM_HD bool edge(int k, const math::Vec3<T>& u) const {
      constexpr T tol = shapes::polyhedron_region_tol<T>;
      const math::Vec3<T> va = corner(tri, k), vb = corner(tri, (k + 1) % 3);
      const math::Vec3<T> d = vb - va;
      const math::Vec3<T> n = math::cross(tri.b - tri.a, tri.c - tri.a);
      for (PairIndex o = begin; o < end; ++o) {
        if (o == q) continue;
        const Triangle<T> t = row(o);
        const int ia = corner_at(t, va), ib = corner_at(t, vb);
        if (ia < 0 || ib < 0 || ia == ib) continue;
        const math::Vec3<T> w = corner(t, 3 - ia - ib) - va;  // its third corner
        // Flat: the third corner in this triangle's plane (within tol of its distance): one face.
        if (std::abs(math::dot(n, w)) <= tol * math::norm(n) * math::norm(w)) return false;
        if (o < q) return false;
        const math::Vec3<T> t_in = w - d * (math::dot(w, d) / math::dot(d, d));  // into the neighbour
        if (math::dot(u, t_in) > tol * math::norm(t_in)) return false;
      }
      return true;
    }
    /// Vertex k: strictly inside its normal cone over every triangle holding it, this row the
    /// lowest that holds it.
    ICEDEM_HD bool vertex(int k, const math::Vec3<T>& u) const {
      constexpr T tol = shapes::polyhedron_region_tol<T>;
      const math::Vec3<T> v = corner(tri, k);
      for (PairIndex o = begin; o < end; ++o) {
        const Triangle<T> t = o == q ? tri : row(o);
        const int j = o == q ? k : corner_at(t, v);
        if (j < 0) continue;
        if (o < q) return false;
        for (int s = 1; s < 3; ++s) {
          const math::Vec3<T> w = corner(t, (j + s) % 3) - v;
          if (!(math::dot(u, w) < -tol * math::norm(w))) return false;
        }
      }
      return true;
    }
    /// A core vertex p over face `side` at plane distance h (m), foot `foot`: kept unless a
    /// coplanar row whose face prism holds p reaches it no farther (distance, then row).
    ICEDEM_HD bool face(int, const math::Vec3<T>& p, const math::Vec3<T>&, T h) const {
      constexpr T tol = shapes::polyhedron_region_tol<T>;
      const math::Vec3<T> cq = math::cross(tri.b - tri.a, tri.c - tri.a);
      const math::Vec3<T> n = cq / math::norm(cq);  // a degenerate triangle has no contacts to ask about
      for (PairIndex o = begin; o < end; ++o) {
        if (o == q) continue;
        const Triangle<T> t = row(o);
        const math::Vec3<T> cn = math::cross(t.b - t.a, t.c - t.a);
        const T cl = math::norm(cn);
        if (!(cl > T(0))) continue;
        const math::Vec3<T> no = cn / cl;
        if (!(std::abs(math::dot(n, no)) >= T(1) - tol)) continue;
        const T ho = std::abs(math::dot(no, p - t.a));
        if (!(ho < h || (ho == h && o < q))) continue;
        if (std::abs(ho - h) > tol * (h + math::norm(p - t.a))) continue;  // parallel, not coplanar
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {
          const math::Vec3<T> w0 = corner(t, k), dd = corner(t, (k + 1) % 3) - w0;
          inside = math::dot(p - w0, math::cross(no, dd)) >= -tol * math::dot(dd, dd);
        }
        if (inside) return false;
      }
      return true;
    }
  };

  /// The points of row q (Shape::wall_contacts against its triangle and the mesh of the rows).
  template <class Emit>
  ICEDEM_HD shapes::PairStatus<T> row_contacts(const shapes::Body<T, typename Shape::Geometry>& body, T r2, PairIndex q,
                                               PairIndex begin, PairIndex end, Emit&& emit) const {
    const Triangle<T> tri = walls.triangles[walls.triangle[q]];
    const RowMesh mesh{this, q, begin, end, tri, r2 * T(1e-12)};
    return shapes::wall_contacts_of<Shape>(table, body, tri.a, tri.b, tri.c, mesh, emit);
  }

  /// A shape that meets walls by its features: the keyed points of each row
  /// (Shape::wall_contacts), each with the history its key held at the last step, summed in
  /// emission order into the row's outputs, the arm from the centroid. A core vertex sliding
  /// from a triangle onto its neighbour (across a flat edge: one face of the mesh) keeps its
  /// spring: a vertex-face key new to its row takes the history that another row held for the
  /// same core vertex's face point (the hand-over of the sphere path). Rows before it have been
  /// rewritten by then: each leaves its lost vertex-face slots in its free slots, marked by bit
  /// 31 (no key has it), until all rows are done. One narrow phase per row and step.
  ICEDEM_HD void faceted(Index i) const {
    constexpr int K = slots;
    constexpr unsigned lost = 0x80000000u;
    const PairIndex begin = walls.offset[i], end = walls.offset[i + 1];
    if (begin == end) return;
    const math::Vec3<T> x = e.x[i], v = e.v[i], w = e.w[i];
    const T m = e.mass[i];
    const shapes::Body<T, typename Shape::Geometry> body{x, e.q[i], geometry[i], m};
    const T rr = shapes::bounding_radius_of<Shape>(table, geometry[i]);
    const T r2 = rr * rr;  // the vertex-matching scale (1e-6 of the bounding radius)
    auto slot = [&](PairIndex q, int k) -> Slot& { return walls.history[std::size_t(q) * K + k]; };
    auto vertex_face_of = [](unsigned key) {
      return shapes::polyhedron_key_kind(key) == shapes::FeaturePair::vertex_face;
    };
    // The history another row held for core vertex `vertex`'s face point: a later row's (not
    // yet rewritten) slot of such a key, or an earlier row's lost one; false when none.
    auto handed = [&](PairIndex q, Index vertex, typename Law::History& h) {
      for (PairIndex o = begin; o < end; ++o) {
        if (o == q) continue;
        for (int k = 0; k < K; ++k) {
          const unsigned key = slot(o, k).key;
          if (key == 0u || ((key & lost) != 0u) != (o < q)) continue;
          const unsigned id = (key & ~lost) - 1u;
          if (vertex_face_of(id) && shapes::polyhedron_key_id_a(id) == vertex) {
            h = slot(o, k).history;
            return true;
          }
        }
      }
      return false;
    };
    for (PairIndex q = begin; q < end; ++q) {
      const unsigned tri_id = walls.triangle[q];
      const unsigned wall = walls.wall_of[tri_id];
      const WallMotion<T> motion = walls.motion[wall];
      const auto& pm = materials(e.material[i], walls.wall_material[wall]);
      Slot old[K], next[K];
      for (int k = 0; k < K; ++k) old[k] = slot(q, k);
      int n = 0;
      math::Vec3<T> force{}, moment{}, torque{};
      status[q] = row_contacts(
          body, r2, q, begin, end, [&](unsigned key, const contact::ContactGeometry<T>& g, const math::Vec3<T>& point) {
            if (n == K || !(g.overlap > T(0))) return;
            typename Law::History h{};
            bool found = false;
            for (int k = 0; k < K && !found; ++k)
              if (old[k].key == key + 1u) {
                h = old[k].history;
                found = true;
              }
            if (!found && vertex_face_of(key)) handed(q, shapes::polyhedron_key_id_a(key), h);
            const math::Vec3<T> arm = point - x;
            const contact::RelativeMotion<T> rel{motion.velocity_at(point, time) - (v + math::cross(w, arm)),
                                                 motion.angular_velocity_at(time) - w};
            const contact::ContactForce<T> cf = law(pm, g, rel, h, dt);
            next[n++] = Slot{h, key + 1u};
            force -= cf.force;
            moment += math::cross(point - motion.pivot_at(time), -cf.force) - cf.moment;
            torque += math::cross(arm, cf.force) + cf.moment;
          });
      // The vertex-face slots this row lost wait, marked, in its free slots for a later row.
      int f = n;
      for (int k = 0; k < K && f < K; ++k) {
        const unsigned key = old[k].key;
        if (key == 0u || !vertex_face_of(key - 1u)) continue;
        bool kept = false;
        for (int j = 0; j < n; ++j) kept = kept || next[j].key == key;
        if (!kept) next[f++] = Slot{old[k].history, key | lost};
      }
      for (int k = 0; k < K; ++k) slot(q, k) = next[k];
      walls.wall_force[q] = force;
      walls.wall_moment[q] = moment;
      walls.element_torque[q] = torque;
    }
    for (PairIndex q = begin; q < end; ++q)
      for (int k = 0; k < K; ++k)
        if ((slot(q, k).key & lost) != 0u) slot(q, k) = Slot{};
  }

  /// Squared distance from x to the bounding box of triangle t, m^2 (0 inside it).
  ICEDEM_HD static T box_distance2(const math::Vec3<T>& x, const Triangle<T>& t) {
    T d2 = T(0);
    for (int k = 0; k < 3; ++k) {
      const T lo = std::min(std::min(t.a[k], t.b[k]), t.c[k]), hi = std::max(std::max(t.a[k], t.b[k]), t.c[k]);
      const T out = x[k] < lo ? lo - x[k] : (x[k] > hi ? x[k] - hi : T(0));
      d2 += out * out;
    }
    return d2;
  }
  /// A sphere: its centre against the rows.
  ICEDEM_HD void sphere(Index i) const {
    const PairIndex begin = walls.offset[i], end = walls.offset[i + 1];
    if (begin == end) return;
    const math::Vec3<T> x = e.x[i], v = e.v[i], w = e.w[i];
    const T r = e.radius[i], m = e.mass[i];
    const T r2 = r * r;
    // A contact passing onto a neighbouring triangle (its old row now shadowed by the new one)
    // keeps its tangential history: hand it over before the new row's law is evaluated.
    for (PairIndex q = begin; q < end; ++q) {
      if (at_rest(walls.history[q])) continue;
      const Triangle<T> tri = walls.triangles[walls.triangle[q]];
      const shapes::ClosestPoint<T> cp = shapes::closest_point_on_triangle(x, tri.a, tri.b, tri.c);
      const T d2 = math::norm2(cp.point - x);
      if (d2 >= r2) continue;
      const PairIndex by = shadower(x, r2, q, cp.point, d2, cp.feature, begin, end);
      if (by != end && at_rest(walls.history[by])) {
        walls.history[by] = walls.history[q];
        walls.history[q] = {};
      }
    }
    for (PairIndex q = begin; q < end; ++q) {
      const unsigned tri_id = walls.triangle[q];
      const Triangle<T> tri = walls.triangles[tri_id];
      // The triangle lies in its bounding box: a sphere r or more from the box is r or more from
      // the triangle (the test below would find d2 >= r2), found without the closest point.
      // Most rows of a granular bed in a box are such (bench/NOTES.md). The margin, 1e-6 of r^2,
      // covers the closest point's round-off in double at coordinates up to about 1e6 r, so that
      // no row the closest point would find touching is dropped: the same outputs bit for bit.
      shapes::ClosestPoint<T> cp{};
      T d2 = r2;
      if (box_distance2(x, tri) < r2 * T(1.000001)) {
        cp = shapes::closest_point_on_triangle(x, tri.a, tri.b, tri.c);
        d2 = math::norm2(cp.point - x);
      }
      if (d2 >= r2 || shadowed(x, r2, q, cp.point, d2, cp.feature, begin, end)) {
        walls.history[q] = {};
        walls.wall_force[q] = {};
        walls.wall_moment[q] = {};
        walls.element_torque[q] = {};
        continue;
      }
      const unsigned wall = walls.wall_of[tri_id];
      const WallMotion<T> motion = walls.motion[wall];
      const auto pc = Shape::wall_contact(x, r, m, cp.point);
      const math::Vec3<T> arm = pc.point - x;
      const contact::RelativeMotion<T> rel{motion.velocity_at(pc.point, time) - (v + math::cross(w, arm)),
                                           motion.angular_velocity_at(time) - w};
      const auto& pm = materials(e.material[i], walls.wall_material[wall]);
      const contact::ContactForce<T> cf = law(pm, pc.geometry, rel, walls.history[q], dt);
      walls.wall_force[q] = -cf.force;
      walls.wall_moment[q] = math::cross(pc.point - motion.pivot_at(time), -cf.force) - cf.moment;
      walls.element_torque[q] = math::cross(arm, cf.force) + cf.moment;
    }
  }
};
/// Wall contact candidates of one element: triangles within r + skin, in index order.
template <class T>
struct WallScan {
  const math::Vec3<T>* x;
  const T* radius;
  const unsigned char* flags;  // dormant and retired elements touch no wall
  const Triangle<T>* triangles;
  const unsigned* wall_begin;   // triangle range of each wall
  const math::Vec3<T>* box_lo;  // wall bounding boxes at this rebuild
  const math::Vec3<T>* box_hi;
  const WallMotion<T>* motion;  // to carry a point into a wall's own frame, where its grid is
  const WallGridInfo<T>* grid;
  const unsigned* cell_begin;
  const unsigned* cell_triangles;
  unsigned n_walls;
  T skin;
  T time;  // of this rebuild, s

  /// Emits the triangles within reach of element i, wall by wall and in ascending order within
  /// a wall: the same rows whether a wall's grid or its whole triangle range is scanned.
  template <class Emit>
  ICEDEM_HD void operator()(Index i, Emit&& emit) const {
    if (flags[i] & (dormant | retired)) return;
    const math::Vec3<T> p = x[i];
    const T reach = radius[i] + skin;
    for (unsigned wl = 0; wl < n_walls; ++wl) {
      const math::Vec3<T> lo = box_lo[wl], hi = box_hi[wl];
      if (p.x < lo.x - reach || p.y < lo.y - reach || p.z < lo.z - reach || p.x > hi.x + reach || p.y > hi.y + reach ||
          p.z > hi.z + reach)
        continue;
      auto test = [&](unsigned k) {
        if (distance2(p, triangles[k]) < reach * reach) emit(k);
      };
      const WallGridInfo<T> g = grid[wl];
      if (g.dims[0] > 0) {
        const WallMotion<T> m = motion[wl];
        // The point in the wall's frame at t = 0: the inverse of WallMotion::place.
        const math::Vec3<T> q =
            m.pivot + math::rotate(p - m.pivot_at(time), -(m.angular_velocity * m.travel_time(time)));
        if (visit_grid_triangles(g, cell_begin, cell_triangles, q, reach, test)) continue;
      }
      for (unsigned k = wall_begin[wl]; k < wall_begin[wl + 1]; ++k) test(k);
    }
  }
};

template <class T>
struct CountWallCandidates {
  WallScan<T> scan;
  PairIndex* count;
  ICEDEM_HD void operator()(Index i) const {
    PairIndex n = 0;
    scan(i, [&](unsigned) { ++n; });
    count[i] = n;
  }
};

template <class T>
struct FillWallCandidates {
  WallScan<T> scan;
  const PairIndex* offset;
  unsigned* triangle;
  ICEDEM_HD void operator()(Index i) const {
    PairIndex q = offset[i];
    scan(i, [&](unsigned k) { triangle[q++] = k; });
  }
};
}  // namespace icedem::detail
