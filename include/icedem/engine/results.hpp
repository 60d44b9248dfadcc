// SPDX-License-Identifier: MIT
// What a simulation reports: break events, host copies of the state, wall loads, energies.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "icedem/bonds/concepts.hpp"
#include "icedem/core/types.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem {

/// A bond break: when, where, how, between which elements.
template <class T>
struct BreakEvent {
  std::uint64_t step;
  T time;
  math::Vec3<T> point;
  bonds::BreakMode mode;
  Index i, j;
};

/// Host copy of the element state (output, tests).
template <class T>
struct HostState {
  std::vector<math::Vec3<T>> x, v, w, f, t;
  std::vector<T> radius;
};

/// Load of the elements on one wall: force and moment about the wall's pivot.
template <class T>
struct WallLoad {
  math::Vec3<T> force, moment;
};

template <class T>
struct Energies {
  T kinetic_translation = T(0);  ///< J
  T kinetic_rotation = T(0);     ///< J
  T bond = T(0);                 ///< elastic energy in intact bonds, J
  T contact = T(0);              ///< elastic energy in element-element contacts, J
  T gravity = T(0);              ///< m g . x summed (potential relative to the origin), J
};

/// The state's health at one step, for the run guards (probes/guard.hpp): live elements whose
/// position, velocity or spin is not a number; the fastest; the box of the live elements; the
/// deepest overlap of two touching or bonded elements; and, for a shape of several points per
/// pair (shapes::PairStatus, written by the step's contact pass), the pairs whose cores
/// intersect and the contact points dropped beyond the K a pair keeps, and for one that meets
/// walls by its features the points its wall rows dropped beyond K (counted as pairs').
template <class T>
struct Health {
  Index nonfinite = 0;               ///< live elements with a NaN or inf in x, v or w
  Index first_nonfinite = no_index;  ///< the lowest of them
  T max_speed = 0;                   ///< m/s
  Index fastest = no_index;
  math::Vec3<T> lo{}, hi{};  ///< box of the live elements' centres, m (lo > hi: none)
  /// Deepest overlap of a pair over the smaller radius, dimensionless: spheres (ri + rj - d) /
  /// min(ri, rj), d the centres' distance (m), ri, rj the radii (m); dilated polyhedra the
  /// deepest kept point's (ra + rb - d) / min(ra, rb), d the cores' distance there (m), ra, rb
  /// the dilation radii (m) (shapes::PairStatus::depth).
  T max_overlap = 0;
  Index overlap_i = no_index, overlap_j = no_index;
  Index intersecting = 0;  ///< pairs whose cores intersect: no point, the contact lost (polyhedra)
  Index intersecting_i = no_index, intersecting_j = no_index;  ///< the first of them by (i, j)
  Index pairs_over_k = 0;            ///< pairs with more touching feature pairs than the K kept
  std::uint64_t dropped_points = 0;  ///< the points those pairs dropped (the shallowest), summed

  /// Nothing seen yet: the identity of the reduction (an empty box).
  ICEDEM_HD static Health none() {
    Health h;
    const T big = std::numeric_limits<T>::max();
    h.lo = {big, big, big};
    h.hi = {-big, -big, -big};
    return h;
  }
};

}  // namespace icedem
