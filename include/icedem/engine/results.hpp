// SPDX-License-Identifier: MIT
// What a simulation reports: break events, host copies of the state, wall loads, energies.
#pragma once

#include <cstdint>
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

}  // namespace icedem
