// SPDX-License-Identifier: MIT
// Contract of a bond law: force and moment between two bonded elements, and failure.
#pragma once

#include <concepts>
#include <type_traits>

#include "icedem/math/vec3.hpp"

namespace icedem::bonds {

/// Kinematics of one bond at the current step (spheres: centres, velocities, spins).
template <class T>
struct BondKinematics {
  math::Vec3<T> xi, xj;  ///< centres, m
  math::Vec3<T> vi, vj;  ///< velocities, m/s
  math::Vec3<T> wi, wj;  ///< angular velocities, rad/s
  T ri, rj;              ///< radii, m
  /// Masses (kg) and moments of inertia (kg m^2), for laws with dashpots; zero when the law
  /// says it needs none (damped(params) false), so an undamped bond reads no more than before.
  T mi = T(0), mj = T(0), ii = T(0), ij = T(0);
};

/// Load on side i (j receives the opposite force, the opposite moment and its own arm).
template <class T>
struct BondLoad {
  math::Vec3<T> force;   ///< N, on i, applied at `point`
  math::Vec3<T> moment;  ///< N m, couple on i
  math::Vec3<T> point;   ///< bond centre, m
};

/// How a bond failed.
enum class BreakMode : unsigned char { intact = 0, tension = 1, shear = 2 };

/// update(Params, Kinematics, State&, dt) -> BondLoad, breaking the bond in State when its
/// failure criterion is met (a broken bond stays broken and carries nothing).
template <class L>
concept BondModel = requires(const L law, const typename L::Params& p, const BondKinematics<typename L::scalar>& k,
                             typename L::State& s, typename L::scalar dt) {
  typename L::scalar;
  typename L::Params;
  typename L::State;
  requires std::is_trivially_copyable_v<typename L::Params>;
  requires std::is_trivially_copyable_v<typename L::State>;
  { law.update(p, k, s, dt) } -> std::same_as<BondLoad<typename L::scalar>>;
  { L::enabled } -> std::convertible_to<bool>;
};

}  // namespace icedem::bonds
