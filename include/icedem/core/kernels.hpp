// SPDX-License-Identifier: MIT
// The named functors of one step; the same source runs on the host backends and on CUDA.
#pragma once

#include <atomic>

#include "icedem/bonds/concepts.hpp"
#include "icedem/contact/concepts.hpp"
#include "icedem/core/types.hpp"
#include "icedem/core/walls.hpp"
#include "icedem/core/water.hpp"
#include "icedem/integrators/concepts.hpp"
#include "icedem/shapes/triangle.hpp"

// Blocks of 256 threads per multiprocessor that the CUDA backend asks of the heavy passes
// (backends/cuda.hpp, __launch_bounds__): it caps their registers at 65536 / (256 x blocks).
// Compiled without a cap (1) BondPass took 106 registers and ElementPass 128, 2 blocks = 25 %
// occupancy, and both ran far below the card's bandwidth (ncu, H200, bench/RESULTS.md).
#ifndef ICEDEM_CUDA_PASS_BLOCKS
#define ICEDEM_CUDA_PASS_BLOCKS 3
#endif

namespace icedem::detail {

inline constexpr int pass_blocks = ICEDEM_CUDA_PASS_BLOCKS;

/// Element flags: prescribed translation keeps v, prescribed rotation keeps w; with free_heave
/// a prescribed translation holds only the horizontal velocity (x, y) and z follows the forces.
/// A dormant element (always with both fixed) belongs to a rigidly driven reservoir: it moves
/// at its velocity, and no pass evaluates its forces or a bond between two dormant elements
/// (such a bond, created at rest and moved rigidly, carries exactly nothing). A retired element
/// has left the domain: it is frozen, out of the neighbour lists, and its bonds act no more.
inline constexpr unsigned char fixed_translation = 1;
inline constexpr unsigned char fixed_rotation = 2;
inline constexpr unsigned char free_heave = 4;
inline constexpr unsigned char dormant = 8;
inline constexpr unsigned char retired = 16;

/// The force that moves an element of flags fl: all of f, none of it, or its vertical part.
template <class T>
ICEDEM_HD ICEDEM_INLINE math::Vec3<T> moving_force(unsigned char fl, const math::Vec3<T>& f) {
  if (!(fl & fixed_translation)) return f;
  return fl & free_heave ? math::Vec3<T>{T(0), T(0), f.z} : math::Vec3<T>{};
}

/// Per-element arrays every pass reads (raw views of the backend vectors).
template <class T>
struct ElementView {
  math::Vec3<T>* x;
  math::Vec3<T>* v;
  math::Vec3<T>* w;
  math::Vec3<T>* f;
  math::Vec3<T>* t;
  const math::Vec3<T>* f_ext;
  const T* radius;
  const T* mass;
  const T* inv_mass;
  const T* inv_inertia;
  const unsigned* material;
  const unsigned char* flags;
};

/// Raises a flag shared by all elements: every writer stores the same 1, so the outcome does
/// not depend on order or thread count (an atomic store: no data race on any backend).
ICEDEM_HD inline void raise_flag(unsigned* flag) {
#if defined(__CUDA_ARCH__)
  atomicOr(flag, 1u);
#else
  std::atomic_ref<unsigned>(*flag).store(1u, std::memory_order_relaxed);
#endif
}

/// Integrator first half: kick and drift; elements with prescribed motion keep their velocity.
/// It also checks the neighbour lists: an element that has moved more than `reach` from its
/// position at the last rebuild raises `moved` (reach2 < 0: rebuild whatever the motion). This
/// replaces a separate maximum-displacement reduction per step (measured 0.54 ms of a 0.8 ms
/// step of the 183,310-sphere cone on an H200: it ran in too few threads).
template <class Integrator, class T>
struct DriftPass {
  ElementView<T> e;
  T dt;
  const math::Vec3<T>* x_ref;
  T reach2;
  unsigned* moved;
  ICEDEM_HD void operator()(Index i) const {
    const unsigned char fl = e.flags[i];
    if (fl & retired) return;
    integrators::Motion<T> m{e.x[i], e.v[i], e.w[i]};
    Integrator::first_half(m, moving_force(fl, e.f[i]),
                           fl & fixed_rotation ? math::Vec3<T>{} : e.t[i], e.inv_mass[i], e.inv_inertia[i], dt);
    e.x[i] = m.x;
    e.v[i] = m.v;
    e.w[i] = m.w;
    if (math::norm2(m.x - x_ref[i]) > reach2) raise_flag(moved);
  }
};

/// Sets the velocity of the elements with prescribed translation.
template <class T>
struct SetPrescribedVelocity {
  math::Vec3<T>* v;
  const unsigned char* flags;
  math::Vec3<T> value;
  ICEDEM_HD void operator()(Index i) const {
    const unsigned char fl = flags[i];
    if (fl & fixed_translation) v[i] = fl & free_heave ? math::Vec3<T>{value.x, value.y, v[i].z} : value;
  }
};

/// Pair results, stored once per pair and gathered by both ends. Only i's torque is stored:
/// about the two centres the torques of a pair sum to (xj - xi) x F whatever the contact point
/// p and couple M ((p - xi) x F + M + (p - xj) x (-F) - M), so j takes (xj - xi) x F - torque_i
/// (ElementPass), which saves 24 bytes of writes and of reads per pair and step.
template <class T>
struct PairOut {
  math::Vec3<T>* force;     // on i
  math::Vec3<T>* torque_i;  // on i about its centre, arm included
  T* energy;
};

/// Contact law of elements i and j, written to slot p of `out` (zero, and history reset, when
/// they are apart). Shared by ContactPass and by BondPass for the pairs of broken bonds.
template <class Shape, class Law, class T>
ICEDEM_HD ICEDEM_INLINE void element_contact(const ElementView<T>& e, Index i, Index j, typename Law::History& history,
                                             const contact::PairMaterial<T>* pair_table, unsigned n_materials,
                                             const Law& law, T dt, const PairOut<T>& out, PairIndex p) {
  const auto pc = Shape::pair_contact(e.x[i], e.radius[i], e.mass[i], e.x[j], e.radius[j], e.mass[j]);
  if (pc.geometry.overlap <= T(0)) {
    history = {};
    out.force[p] = {};
    out.torque_i[p] = {};
    out.energy[p] = T(0);
    return;
  }
  const math::Vec3<T> ai = pc.point - e.x[i], aj = pc.point - e.x[j];
  const contact::RelativeMotion<T> rel{(e.v[j] + math::cross(e.w[j], aj)) - (e.v[i] + math::cross(e.w[i], ai)),
                                       e.w[j] - e.w[i]};
  const auto& pm = pair_table[e.material[i] * n_materials + e.material[j]];
  const contact::ContactForce<T> cf = law(pm, pc.geometry, rel, history, dt);
  out.force[p] = cf.force;
  out.torque_i[p] = math::cross(ai, cf.force) + cf.moment;
  out.energy[p] = cf.energy;
}

/// Element-element contacts of the pairs that hold no bond: one law evaluation per pair (i < j).
/// The pair list leaves bonded pairs out (neighbor::build_pairs): each is the bond's, through
/// the bond law while it holds and the contact law once it has broken (BondPass). So level ice,
/// whose near pairs are nearly all bonded, keeps a short contact list.
template <class Shape, class Law, class T>
struct ContactPass {
  static constexpr int cuda_min_blocks = pass_blocks;
  ElementView<T> e;
  const Index* pi;
  const Index* pj;
  typename Law::History* history;
  const contact::PairMaterial<T>* pair_table;
  unsigned n_materials;
  PairOut<T> out;
  T dt;
  Law law;

  ICEDEM_HD void operator()(PairIndex p) const {
    element_contact<Shape>(e, pi[p], pj[p], history[p], pair_table, n_materials, law, dt, out, p);
  }
};

/// Bonds: one bond-law evaluation per intact bond, the step of failure and its place recorded;
/// the pair of a broken bond touches through the contact law, its history kept per bond (a
/// bond never heals, so the pair is the bond's for good). The contact energy slot of a bond is
/// written only once it has broken (zero before: the bond's elastic energy is BondLaw::energy).
template <class BondLaw, class Shape, class Law, class T>
struct BondPass {
  static constexpr int cuda_min_blocks = pass_blocks;
  ElementView<T> e;
  const Index* bi;
  const Index* bj;
  typename BondLaw::State* state;
  typename BondLaw::Params params;
  std::uint32_t* break_step;
  math::Vec3<T>* break_point;
  typename Law::History* history;  // contact history of the broken bonds' pairs
  const contact::PairMaterial<T>* pair_table;
  unsigned n_materials;
  PairOut<T> out;
  std::uint32_t step;
  T dt;
  BondLaw law;
  Law contact_law;

  ICEDEM_HD void operator()(PairIndex b) const {
    const Index i = bi[b], j = bj[b];
    const unsigned char fi = e.flags[i], fj = e.flags[j];
    if ((fi & fj) & dormant) return;  // at rest in the rigid reservoir: its outputs stay zero
    if ((fi | fj) & retired) {
      out.force[b] = {};
      out.torque_i[b] = {};
      out.energy[b] = T(0);
      return;
    }
    if (state[b].mode == bonds::BreakMode::intact) {
      bonds::BondKinematics<T> k{e.x[i], e.x[j], e.v[i], e.v[j], e.w[i], e.w[j], e.radius[i], e.radius[j]};
      if (BondLaw::damped(params)) {
        k.mi = e.mass[i];
        k.mj = e.mass[j];
        k.ii = T(1) / e.inv_inertia[i];
        k.ij = T(1) / e.inv_inertia[j];
      }
      const bonds::BondLoad<T> load = law.update(params, k, state[b], dt);
      if (state[b].mode == bonds::BreakMode::intact) {
        out.force[b] = load.force;
        out.torque_i[b] = math::cross(load.point - k.xi, load.force) + load.moment;
        return;
      }
      break_step[b] = step;
      break_point[b] = load.point;
    }
    // Broken, now or before: the contact law acts from the step of the break on (a pair sheared
    // apart while pressed together feels no gap in its load). One call site, one inlined copy.
    element_contact<Shape>(e, i, j, history[b], pair_table, n_materials, contact_law, dt, out, b);
  }
};

/// Rows of one element in a pair list: as the lower end (by i) and as the upper end (by j).
struct Rows {
  const PairIndex* offset;
  const PairIndex* by_j;
  const PairIndex* offset_j;
  const Index* lower;  // lower end i of each pair
};

/// Element-wall contacts of one element and their load on each wall.
template <class T, class History>
struct WallView {
  const PairIndex* offset;             // rows by element
  const unsigned* triangle;            // candidate triangle of each row entry
  History* history;
  math::Vec3<T>* wall_force;           // force on the wall, N (the element feels its opposite)
  math::Vec3<T>* wall_moment;          // moment on the wall about its pivot, N m
  math::Vec3<T>* element_torque;       // torque on the element, arm included, N m
  const Triangle<T>* triangles;        // current placement
  const unsigned* wall_of;             // wall of each triangle
  const WallMotion<T>* motion;
  const unsigned* wall_material;
};

/// Element-wall contacts: one law evaluation per candidate row, written per row (the load on
/// the wall, and the torque on the element) for ElementPass to gather. A pass of its own, not
/// part of ElementPass: few elements touch a wall, and the triangle geometry and the contact law
/// would raise the registers of every element's gather (measured 128 per thread with them).
template <class Shape, class Law, class T>
struct WallPass {
  ElementView<T> e;
  WallView<T, typename Law::History> walls;
  const contact::PairMaterial<T>* pair_table;
  unsigned n_materials;
  T time;
  T dt;
  Law law;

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

  ICEDEM_HD void operator()(Index i) const {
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
                                           motion.angular_velocity - w};
      const auto& pm = pair_table[e.material[i] * n_materials + walls.wall_material[wall]];
      const contact::ContactForce<T> cf = law(pm, pc.geometry, rel, walls.history[q], dt);
      walls.wall_force[q] = -cf.force;
      walls.wall_moment[q] = math::cross(pc.point - motion.pivot_at(time), -cf.force) - cf.moment;
      walls.element_torque[q] = math::cross(arm, cf.force) + cf.moment;
    }
  }
};

/// Gathers every force on an element in a fixed order (external force and gravity, pairs by i,
/// pairs by j, bonds by i, bonds by j, wall rows, water, absorbing bands), applies local
/// damping and finishes the step.
template <class Integrator, class T>
struct ElementPass {
  static constexpr int cuda_min_blocks = pass_blocks;
  ElementView<T> e;
  Rows contacts;
  PairOut<T> contact_out;
  Rows bonds;
  PairOut<T> bond_out;
  bool has_bonds;
  const std::uint32_t* bond_break_step;      // step of each bond's break (all ones: intact)
  const PairIndex* wall_offset;              // wall-contact rows by element
  const math::Vec3<T>* wall_force;           // on the wall: the element feels the opposite
  const math::Vec3<T>* wall_element_torque;  // on the element
  const WaterCell<T>* water_cell;            // per element; null when no element has one
  Water<T> water;
  math::Vec3<T> gravity;
  T local_damping;
  T dt;

  /// Element i as the lower end of its pairs (force and torque as stored) and as the upper
  /// end (the opposite force, torque (xi - x_lower) x F - torque_lower: see PairOut).
  ICEDEM_HD void gather(Index i, const math::Vec3<T>& xi, const Rows& rows, const PairOut<T>& out, math::Vec3<T>& f,
                        math::Vec3<T>& t) const {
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
    for (PairIndex q = bonds.offset[i]; q < bonds.offset[i + 1]; ++q) {
      ++total;
      broken += bond_break_step[q] != 0xffffffffu;
    }
    for (PairIndex q = bonds.offset_j[i]; q < bonds.offset_j[i + 1]; ++q) {
      ++total;
      broken += bond_break_step[bonds.by_j[q]] != 0xffffffffu;
    }
    return total > 0 ? T(broken) / T(total) : T(1);
  }

  ICEDEM_HD void operator()(Index i) const {
    const unsigned char fl = e.flags[i];
    if (fl & (dormant | retired)) return;  // moved rigidly by DriftPass, or frozen
    const math::Vec3<T> x = e.x[i], v = e.v[i], w = e.w[i];
    const T r = e.radius[i], m = e.mass[i];
    math::Vec3<T> f = e.f_ext[i] + gravity * m, t{};
    gather(i, x, contacts, contact_out, f, t);
    if (has_bonds) gather(i, x, bonds, bond_out, f, t);
    for (PairIndex q = wall_offset[i]; q < wall_offset[i + 1]; ++q) {
      f -= wall_force[q];
      t += wall_element_torque[q];
    }

    T heave_factor = T(1);
    bool wet = false;
    if (water.enabled) {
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
    integrators::Motion<T> mo{x, v, w};
    Integrator::second_half(mo, moving_force(fl, f), fl & fixed_rotation ? math::Vec3<T>{} : t,
                            e.inv_mass[i], e.inv_inertia[i], dt);
    e.v[i] = mo.v;
    e.w[i] = mo.w;
  }
};

/// Wall contact candidates of one element: triangles within r + skin, in index order.
template <class T>
struct WallScan {
  const math::Vec3<T>* x;
  const T* radius;
  const unsigned char* flags;   // dormant and retired elements touch no wall
  const Triangle<T>* triangles;
  const unsigned* wall_begin;   // triangle range of each wall
  const math::Vec3<T>* box_lo;  // wall bounding boxes at this rebuild
  const math::Vec3<T>* box_hi;
  unsigned n_walls;
  T skin;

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
      for (unsigned k = wall_begin[wl]; k < wall_begin[wl + 1]; ++k)
        if (distance2(p, triangles[k]) < reach * reach) emit(k);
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

/// Frees the dormant elements whose centres lie in [lo, hi]: they leave the reservoir at the
/// velocity it drove them with.
template <class T>
struct ReleaseInBox {
  const math::Vec3<T>* x;
  unsigned char* flags;
  math::Vec3<T> lo, hi;
  ICEDEM_HD void operator()(Index i) const {
    if (!(flags[i] & dormant)) return;
    const math::Vec3<T> p = x[i];
    if (p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z) flags[i] = 0;
  }
};

/// Retires the live elements whose centres lie outside [lo, hi]: they stop where they are.
template <class T>
struct RetireOutside {
  ElementView<T> e;
  unsigned char* flags;
  math::Vec3<T> lo, hi;
  ICEDEM_HD void operator()(Index i) const {
    if (flags[i] & (dormant | retired)) return;
    const math::Vec3<T> p = e.x[i];
    if (p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z) return;
    flags[i] = fixed_translation | fixed_rotation | retired;
    e.v[i] = {};
    e.w[i] = {};
    e.f[i] = {};
    e.t[i] = {};
  }
};

/// Carries contact history from the old rows to the new ones by key (element, partner); a
/// partner that is new starts from rest.
template <class History>
struct CarryHistory {
  const PairIndex* new_offset;
  const unsigned* new_partner;
  History* new_history;
  const PairIndex* old_offset;
  const unsigned* old_partner;
  const History* old_history;
  ICEDEM_HD void operator()(Index i) const {
    const PairIndex ob = old_offset[i], oe = old_offset[i + 1];
    for (PairIndex q = new_offset[i]; q < new_offset[i + 1]; ++q) {
      History h{};
      for (PairIndex o = ob; o < oe; ++o)
        if (old_partner[o] == new_partner[q]) {
          h = old_history[o];
          break;
        }
      new_history[q] = h;
    }
  }
};

}  // namespace icedem::detail
