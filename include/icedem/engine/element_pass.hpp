// SPDX-License-Identifier: MIT
// The gather of every force on an element, the water on it, and the second half-step.
#pragma once

#include <cmath>
#include <cstdint>

#include "icedem/core/types.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/passes.hpp"
#include "icedem/engine/settings.hpp"
#include "icedem/engine/views.hpp"
#include "icedem/integrators/concepts.hpp"
#include "icedem/shapes/concepts.hpp"
#include "icedem/water/water.hpp"

namespace icedem::detail {

/// Gathers every force on an element in a fixed order (external force and gravity, pairs by i,
/// pairs by j, bonds by i, bonds by j, wall rows, water, absorbing bands, viscous boundary), applies local
/// damping and finishes the step.
template <class Shape, class Integrator, class T>
struct ElementPass {
  static constexpr int cuda_min_blocks = pass_blocks;
  ElementView<T> e;
  Gather<T> contacts;
  Gather<T> bonds;
  bool has_bonds;
  const std::uint32_t* bond_break_step;  // step of each bond's break (all ones: intact)
  WallGather<T> walls;
  const WaterCell<T>* water_cell;  // per element; null when no element has one
  Water<T> water;
  ViscousBoundary<T> boundary;
  math::Vec3<T> gravity;
  T local_damping;
  T dt;
  const typename Shape::Geometry* geometry = nullptr;  // oriented shapes: their rows (their water)
  shapes::table_view_t<Shape> table{};                 // the shape's table (shapes::TabledShape)

  /// Element i as the lower end of its pairs (force and torque as stored) and as the upper
  /// end (the opposite force, torque (xi - x_lower) x F - torque_lower: see PairOut).
  ICEDEM_HD void gather(Index i, const math::Vec3<T>& xi, const Gather<T>& list, math::Vec3<T>& f,
                        math::Vec3<T>& t) const {
    const Rows& rows = list.rows;
    const PairOut<T>& out = list.out;
    for (PairIndex q = rows.offset[i]; q < rows.offset[i + 1]; ++q) {
      f += out.force[q];
      t += out.torque_i[q];
    }
    for (PairIndex q = rows.offset_j[i]; q < rows.offset_j[i + 1]; ++q) {
      const PairIndex p = rows.by_j[q];
      const math::Vec3<T> force = out.force[p];
      f -= force;
      t += math::cross(xi - e.x[rows.lower[p]], force) - out.torque_i[p];
    }
  }

  /// Share of element i's bonds that have broken: how much of it faces open water (1 for an
  /// element that never had a bond).
  ICEDEM_HD T exposure(Index i) const {
    if (!has_bonds) return T(1);
    unsigned total = 0, broken = 0;
    for (PairIndex q = bonds.rows.offset[i]; q < bonds.rows.offset[i + 1]; ++q) {
      ++total;
      broken += bond_break_step[q] != 0xffffffffu;
    }
    for (PairIndex q = bonds.rows.offset_j[i]; q < bonds.rows.offset_j[i + 1]; ++q) {
      ++total;
      broken += bond_break_step[bonds.rows.by_j[q]] != 0xffffffffu;
    }
    return total > 0 ? T(broken) / T(total) : T(1);
  }

  ICEDEM_HD void operator()(Index i) const {
    const unsigned char fl = e.flags[i];
    if (fl & (dormant | retired)) return;  // moved rigidly by DriftPass, or frozen
    const math::Vec3<T> x = e.x[i], v = e.v[i], w = e.w[i];
    const T r = e.radius[i], m = e.mass[i];
    math::Vec3<T> f = e.f_ext[i] + gravity * m, t{};
    gather(i, x, contacts, f, t);
    if (has_bonds) gather(i, x, bonds, f, t);
    for (PairIndex q = walls.offset[i]; q < walls.offset[i + 1]; ++q) {
      f -= walls.wall_force[q];
      t += walls.element_torque[q];
    }

    T heave_factor = T(1);
    bool wet = false;
    if constexpr (Shape::oriented) {
      if (water.enabled) {
        const shapes::Body<T, typename Shape::Geometry> body{x, e.q[i], geometry[i], m};
        PanelWater<T> pw(water, -gravity.z, x, v, w);
        shapes::wetted_faces_of<Shape>(
            table, body, water.level,
            [&](T area, const math::Vec3<T>& n, const math::Vec3<T>& c) { pw.face(area, n, c); });
        const WaterLoad<T> wl = pw.load(shapes::buoyancy_scale_of<Shape>(table, body.geometry));
        f += wl.force;
        t += wl.moment;
      }
    } else if (water.enabled) {
      const WaterCell<T> cell = water_cell ? water_cell[i] : WaterCell<T>{};
      WaterLoad<T> wl;
      if (cell.area > T(0)) {
        const bool drags = water.drag_coefficient > T(0) || water.moment_coefficient > T(0);
        wl = water_load(water, -gravity.z, x, v, w, r, m, cell, drags ? exposure(i) : T(0));
        wet = submerged_depth(cell, x.z, water.level) > T(0);
      } else {
        wl = water_load(water, -gravity.z, x, v, w, r);
        wet = submerged_volume(x.z, r, water.level) > T(0);
      }
      f += wl.force;
      t += wl.moment;
      heave_factor = wl.heave_factor;
      if (wet) {
        const T rate = water.sponge.damping_rate(x);
        if (rate > T(0)) f -= (v - water.current) * (m * rate);
      }
    }
    if (fl & viscous_boundary) f += boundary.force(m, v);

    if (local_damping > T(0)) {
      // Cundall's non-viscous local damping: each component reduced by alpha |F| against the
      // velocity (Potyondy & Cundall 2004, eq. 8), here the velocity relative to the water's
      // current, so that a drifting floe is damped in its own frame and not dragged to rest.
      const math::Vec3<T> u = water.enabled ? v - water.current : v;
      for (int k = 0; k < 3; ++k) {
        f[k] -= local_damping * std::abs(f[k]) * (u[k] > T(0) ? T(1) : (u[k] < T(0) ? T(-1) : T(0)));
        t[k] -= local_damping * std::abs(t[k]) * (w[k] > T(0) ? T(1) : (w[k] < T(0) ? T(-1) : T(0)));
      }
    }
    // The added mass of the water moves with the element vertically: the force that
    // accelerates the element's own mass is m / (m + m_a) of the vertical force.
    f.z *= heave_factor;

    e.f[i] = f;
    e.t[i] = t;
    if constexpr (integrators::OrientedIntegrator<Integrator>) {
      integrators::OrientedMotion<T> mo{x, v, w, e.q[i]};
      if (fl & fixed_rotation)
        mo.v += moving_force(fl, f) * (T(0.5) * dt * e.inv_mass[i]);
      else
        Integrator::second_half(mo, moving_force(fl, f), t, e.inv_mass[i], e.inv_principal[i], dt);
      e.v[i] = mo.v;
      e.w[i] = mo.w;
    } else {
      integrators::Motion<T> mo{x, v, w};
      Integrator::second_half(mo, moving_force(fl, f), fl & fixed_rotation ? math::Vec3<T>{} : t, e.inv_mass[i],
                              e.inv_inertia[i], dt);
      e.v[i] = mo.v;
      e.w[i] = mo.w;
    }
  }
};
}  // namespace icedem::detail
