// SPDX-License-Identifier: MIT
// Element-wall contacts: the candidate scan at a rebuild and the contact pass of each step.
#pragma once

#include <cstddef>

#include "icedem/contact/concepts.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/views.hpp"
#include "icedem/engine/wall_grid.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/shapes/concepts.hpp"
#include "icedem/shapes/sphere.hpp"
#include "icedem/shapes/triangle.hpp"

namespace icedem::detail {

/// Element-wall contacts: one law evaluation per candidate row, written per row (the load on
/// the wall, and the torque on the element) for ElementPass to gather. A pass of its own, not
/// part of ElementPass: few elements touch a wall, and the triangle geometry and the contact law
/// would raise the registers of every element's gather (measured 128 per thread with them).
template <class Shape, class Law, class T>
struct WallPass {
  ElementView<T> e;
  WallView<T, typename Law::History> walls;
  MaterialTable<Law, T> materials;
  T time;
  T dt;
  Law law;
  const typename Shape::Geometry* geometry = nullptr;             // oriented shapes: their rows
  shapes::table_view_t<Shape> table{};                            // the shape's table (shapes::TabledShape)
  static constexpr int slots = shapes::wall_spheres_of<Shape>();  // history slots per row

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
    if constexpr (Shape::oriented)
      oriented(i);
    else
      sphere(i);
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
      const shapes::ClosestPoint<T> cp = shapes::closest_point_on_triangle(x, tri.a, tri.b, tri.c);
      const T d2 = math::norm2(cp.point - x);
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
