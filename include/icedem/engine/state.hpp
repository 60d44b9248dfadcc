// SPDX-License-Identifier: MIT
// The state of a simulation on its backend, structure of arrays in groups (elements, contact
// pairs, bonds, walls), each group handing its kernels one named view (engine/views.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include <thrust/copy.h>
#include <thrust/host_vector.h>

#include "icedem/core/types.hpp"
#include "icedem/engine/views.hpp"
#include "icedem/engine/wall_grid.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/neighbor/pair_list.hpp"
#include "icedem/shapes/concepts.hpp"
#include "icedem/water/water.hpp"

namespace icedem::detail {

/// Raw pointer to a backend vector's data (what a functor holds).
template <class Vector>
auto raw(Vector& v) {
  return thrust::raw_pointer_cast(v.data());
}

/// Host copy of a backend vector.
template <class Vector>
std::vector<typename Vector::value_type> to_host(const Vector& d) {
  thrust::host_vector<typename Vector::value_type> h(d);
  return std::vector<typename Vector::value_type>(h.begin(), h.end());
}
/// Backend vector set from a host copy (resized to it).
template <class Vector>
void from_host(Vector& d, const std::vector<typename Vector::value_type>& h) {
  d.resize(h.size());
  // Thrust copies a trivial range with &*first, which for an empty std::vector binds a reference
  // to its null storage (undefined behaviour, found by UBSan in tests/fuzz): nothing to copy.
  if (!h.empty()) thrust::copy(h.begin(), h.end(), d.begin());
}

/// Per-element columns.
template <class Backend, class T>
struct ElementColumns {
  template <class U>
  using vec = typename Backend::template vector<U>;
  using V3 = math::Vec3<T>;
  vec<V3> x, v, w, f, t, f_ext;
  vec<V3> x_ref;                               // positions at the last rebuild of the lists
  vec<T> radius, mass, inv_mass, inv_inertia;  // radius: the shape's bounding radius
  vec<unsigned> material;
  vec<unsigned char> flags;
  vec<math::Quat<T>> q;          // orientation of oriented shapes (else empty)
  vec<V3> inv_principal;         // their principal inverse moments of inertia, body frame, 1/(kg m^2)
  vec<WaterCell<T>> water_cell;  // empty unless some element is a sheet cell

  ElementView<T> view() {
    return {.x = raw(x),
            .v = raw(v),
            .w = raw(w),
            .f = raw(f),
            .t = raw(t),
            .f_ext = raw(f_ext),
            .radius = raw(radius),
            .mass = raw(mass),
            .inv_mass = raw(inv_mass),
            .inv_inertia = raw(inv_inertia),
            .material = raw(material),
            .flags = raw(flags),
            .q = q.empty() ? nullptr : raw(q),
            .inv_principal = inv_principal.empty() ? nullptr : raw(inv_principal)};
  }
  const WaterCell<T>* cells() { return water_cell.empty() ? nullptr : raw(water_cell); }
};

/// The result slots of a pair list (PairOut).
template <class Backend, class T>
struct PairResults {
  template <class U>
  using vec = typename Backend::template vector<U>;
  vec<math::Vec3<T>> force, torque_i;
  vec<T> energy;

  void resize(std::size_t n) {
    force.resize(n);
    torque_i.resize(n);
    energy.resize(n);
  }
  void assign(std::size_t n) {
    force.assign(n, math::Vec3<T>{});
    torque_i.assign(n, math::Vec3<T>{});
    energy.assign(n, T(0));
  }
  PairOut<T> view() { return {.force = raw(force), .torque_i = raw(torque_i), .energy = raw(energy)}; }
};

/// Element-element contact candidates (pairs without a bond), with the lists of the previous
/// rebuild kept for the history carry-over.
template <class Backend, class History, class T>
struct ContactColumns {
  template <class U>
  using vec = typename Backend::template vector<U>;
  neighbor::PairRows<Backend> rows, old_rows;
  vec<History> history, old_history;
  PairResults<Backend, T> out;
  // What a shape of several points per pair found of each pair at the last force pass (cores
  // intersecting, points beyond K, depth), for the run guard; empty for spheres.
  vec<shapes::PairStatus<T>> status;

  PairIndex size() const { return rows.size(); }
  PairView<History> view() { return {.i = raw(rows.i), .j = raw(rows.j), .history = raw(history)}; }
  Gather<T> gather() {
    return {.rows = {.offset = raw(rows.offset),
                     .by_j = raw(rows.by_j),
                     .offset_j = raw(rows.offset_j),
                     .lower = raw(rows.i)},
            .out = out.view()};
  }
};

/// Bonds in rows by their lower end, indexed by their upper end too.
template <class Backend, class State, class History, class T>
struct BondColumns {
  template <class U>
  using vec = typename Backend::template vector<U>;
  vec<Index> i, j;
  vec<PairIndex> offset, by_j, offset_j;
  vec<State> state;
  PairResults<Backend, T> out;    // energy: the contact's of a broken bond's pair (zero while intact), J
  vec<History> history;           // contact history of a broken bond's pair
  vec<std::uint32_t> break_step;  // all ones while intact
  vec<math::Vec3<T>> break_point;
  // With Settings::bonds_form_at_release, per element: 1 for a live one without an intact bond
  // to live ice (a loose piece), which a waiting bond's dormant end touches (LoosePass); empty
  // without the setting.
  vec<unsigned char> loose;

  std::size_t size() const { return i.size(); }
  BondView<State, History, T> view() {
    return {.i = raw(i),
            .j = raw(j),
            .state = raw(state),
            .break_step = raw(break_step),
            .break_point = raw(break_point),
            .history = raw(history)};
  }
  Gather<T> gather() {
    return {.rows = {.offset = raw(offset), .by_j = raw(by_j), .offset_j = raw(offset_j), .lower = raw(i)},
            .out = out.view()};
  }
};

/// Wall triangles (reference and current placement, wall of each, motion and material of each
/// wall) and the element-wall contact rows of the last rebuild with their results.
template <class Backend, class History, class T>
struct WallColumns {
  template <class U>
  using vec = typename Backend::template vector<U>;
  using V3 = math::Vec3<T>;
  vec<Triangle<T>> reference, current;
  vec<unsigned> wall_of, material, begin;  // begin: triangle range of each wall
  vec<WallMotion<T>> motion;
  vec<WallGridInfo<T>> grid;  // each wall's triangle grid (wall_grid.hpp)
  // The triangles the rows name, distinct and ascending: between two rebuilds a step reads no
  // other, so only these are placed (a ship's hull of 5848 triangles near 29 floes).
  vec<unsigned> listed;
  vec<unsigned> grid_cell_begin, grid_cell_triangles;
  vec<V3> box_lo, box_hi;                // wall bounding boxes at the last rebuild
  vec<PairIndex> offset, old_offset;     // rows by element
  vec<unsigned> triangle, old_triangle;  // candidate triangle of each row
  vec<History> history, old_history;
  vec<V3> force, moment, torque;  // on the wall, about its pivot; on the element
  // What a shape meeting walls by its features found of each row at the last force pass
  // (points dropped beyond K, for the run guard); empty for the others.
  vec<shapes::PairStatus<T>> status;

  WallView<T, History> view() {
    return {.offset = raw(offset),
            .triangle = raw(triangle),
            .history = raw(history),
            .wall_force = raw(force),
            .wall_moment = raw(moment),
            .element_torque = raw(torque),
            .triangles = raw(current),
            .wall_of = raw(wall_of),
            .motion = raw(motion),
            .wall_material = raw(material)};
  }
  WallGather<T> gather() { return {.offset = raw(offset), .wall_force = raw(force), .element_torque = raw(torque)}; }
};

}  // namespace icedem::detail
