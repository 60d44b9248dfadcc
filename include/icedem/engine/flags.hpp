// SPDX-License-Identifier: MIT
// Element flags: how an element moves (free, driven, part of a reservoir, retired) and the
// one flag that all elements may raise in a step.
#pragma once

#include <atomic>

#include "icedem/core/macros.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::detail {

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
/// Part of a viscous boundary (Settings::boundary): a free element pulled horizontally toward
/// the far field's velocity by a dashpot, the face of the ice beyond the domain.
inline constexpr unsigned char viscous_boundary = 32;

/// The flags of an element retired from the domain.
inline constexpr unsigned char retired_flags = fixed_translation | fixed_rotation | retired;

/// The force that moves an element of flags fl: all of f, none of it, or its vertical part.
template <class T>
ICEDEM_HD ICEDEM_INLINE math::Vec3<T> moving_force(unsigned char fl, const math::Vec3<T>& f) {
  if (!(fl & fixed_translation)) return f;
  return fl & free_heave ? math::Vec3<T>{T(0), T(0), f.z} : math::Vec3<T>{};
}

/// Raises a flag shared by all elements: every writer stores the same 1, so the outcome does
/// not depend on order or thread count (an atomic store: no data race on any backend).
ICEDEM_HD inline void raise_flag(unsigned* flag) {
#if defined(__CUDA_ARCH__)
  atomicOr(flag, 1u);
#else
  std::atomic_ref<unsigned>(*flag).store(1u, std::memory_order_relaxed);
#endif
}

}  // namespace icedem::detail
