// SPDX-License-Identifier: MIT
// What a pass reads and writes, grouped by data: raw views of the backend columns of
// engine/state.hpp, handed to the functors of one step by name (designated initialisers).
#pragma once

#include <cstdint>

#include "icedem/contact/concepts.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::detail {

/// Per-element arrays every pass reads.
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
  const T* inv_inertia;  // of the scalar moment; for oriented shapes of the smallest principal one
  const unsigned* material;
  const unsigned char* flags;
  math::Quat<T>* q;                    // orientation, body to world: oriented shapes only (else null)
  const math::Vec3<T>* inv_principal;  // principal inverse moments, body frame: oriented shapes only
};

/// The contact law's constants of every pair of materials (a material with itself too), as the
/// kernels read them (the law's own Pair, mixed on the host): row a, column b.
template <class Law, class T>
struct MaterialTable {
  using Pair = typename Law::template Pair<T>;
  const Pair* pairs;
  unsigned n;
  ICEDEM_HD const Pair& operator()(unsigned a, unsigned b) const { return pairs[a * n + b]; }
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

/// Candidate contact pairs (i < j) and their tangential histories.
template <class History>
struct PairView {
  const Index* i;
  const Index* j;
  History* history;
};

/// Bonds (i < j): the bond law's state, the step and place of each break (all ones: intact),
/// and the contact history of a broken bond's pair.
template <class State, class History, class T>
struct BondView {
  const Index* i;
  const Index* j;
  State* state;
  std::uint32_t* break_step;
  math::Vec3<T>* break_point;
  History* history;
};

/// Rows of one element in a pair list: as the lower end (by i) and as the upper end (by j).
struct Rows {
  const PairIndex* offset;
  const PairIndex* by_j;
  const PairIndex* offset_j;
  const Index* lower;  // lower end i of each pair
};

/// A pair list as an element gathers it: its rows and the pairs' results.
template <class T>
struct Gather {
  Rows rows;
  PairOut<T> out;
};

/// Element-wall contacts of one element and their load on each wall.
template <class T, class History>
struct WallView {
  const PairIndex* offset;   // rows by element
  const unsigned* triangle;  // candidate triangle of each row entry
  History* history;
  math::Vec3<T>* wall_force;      // force on the wall, N (the element feels its opposite)
  math::Vec3<T>* wall_moment;     // moment on the wall about its pivot, N m
  math::Vec3<T>* element_torque;  // torque on the element, arm included, N m
  const Triangle<T>* triangles;   // current placement
  const unsigned* wall_of;        // wall of each triangle
  const WallMotion<T>* motion;
  const unsigned* wall_material;
};

/// The wall rows of each element as ElementPass gathers them.
template <class T>
struct WallGather {
  const PairIndex* offset;              // wall-contact rows by element
  const math::Vec3<T>* wall_force;      // on the wall: the element feels the opposite
  const math::Vec3<T>* element_torque;  // on the element
};

}  // namespace icedem::detail
