// SPDX-License-Identifier: MIT
// Contract of a contact law: one pair, one contact point, no traversal.
#pragma once

#include <concepts>
#include <type_traits>

#include "icedem/contact/material.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::contact {

/// Geometry of one contact point between a (side i) and b (side j).
template <class T>
struct ContactGeometry {
  math::Vec3<T> normal;  ///< unit normal from i toward j
  T overlap;             ///< > 0 when touching, m
  T radius;              ///< effective radius R* = Ri Rj / (Ri + Rj) (Ri for a wall), m
  T mass;                ///< effective mass m* = mi mj / (mi + mj) (mi for a wall), kg
};

/// Motion of j relative to i at the contact point.
template <class T>
struct RelativeMotion {
  math::Vec3<T> velocity;  ///< v_j(p) - v_i(p), m/s
  math::Vec3<T> spin;      ///< omega_j - omega_i, rad/s (rolling resistance)
};

/// Result acting on side i; side j receives the opposite force and moment.
template <class T>
struct ContactForce {
  math::Vec3<T> force;   ///< N, on i, applied at the contact point
  math::Vec3<T> moment;  ///< N m, pure couple on i (rolling resistance), not from the force's arm
  T normal_force;        ///< magnitude of the normal force, N (probes, bond-free contact stress)
  T energy;              ///< elastic energy stored in the contact, J
};

/// A law that needs no memory between steps.
struct NoHistory {};

/// operator()(Pair, ContactGeometry, RelativeMotion, History&, dt) -> ContactForce. The law owns
/// its pair constants `Pair<U>` (what its kernel reads of a material pair, in scalar U, each
/// convertible to another scalar by `as<V>()`) and their mixing rule `mix(a, b, choice)` from two
/// host materials and the pair's choice of friction and restitution. Pair and History are
/// trivially copyable; the law never loops or knows the backend.
template <class L>
concept ContactModel = requires(const L law, const typename L::template Pair<typename L::scalar>& pm,
                                const ContactGeometry<typename L::scalar>& g,
                                const RelativeMotion<typename L::scalar>& m, typename L::History& h,
                                typename L::scalar dt) {
  typename L::scalar;
  typename L::History;
  typename L::template Pair<typename L::scalar>;
  typename L::template Pair<double>;
  requires std::is_trivially_copyable_v<typename L::History>;
  requires std::is_trivially_copyable_v<typename L::template Pair<typename L::scalar>>;
  { law(pm, g, m, h, dt) } -> std::same_as<ContactForce<typename L::scalar>>;
  /// The pair constants of materials a and b (host, in double), the friction and restitution
  /// chosen for the pair given.
  { L::mix(Material{}, Material{}, PairChoice{}) } -> std::same_as<typename L::template Pair<double>>;
  /// Conversion of the constants between the host's double and the kernels' scalar.
  {
    L::mix(Material{}, Material{}, PairChoice{}).template as<typename L::scalar>()
    } -> std::same_as<typename L::template Pair<typename L::scalar>>;
  { pm.template as<double>() } -> std::same_as<typename L::template Pair<double>>;
  /// Critical time step (s) of an element of material m, radius r (m) and mass (kg) in contact,
  /// with pair constants pm, with a like element or (wall = true) a wall; the step loop
  /// refuses a step above the smallest over all pairs that can occur.
  {
    L::critical_time_step(Material{}, typename L::template Pair<double>{}, double{}, double{}, bool{})
    } -> std::convertible_to<double>;
  /// Dimensionless damping constant that reproduces restitution e (solved on the host).
  { L::damping_for_restitution(double{}) } -> std::convertible_to<double>;
  /// Critical damping ratio zeta of the contact linearised about any overlap (its dashpot over
  /// 2 sqrt(m* k_tangent)): the step loop shortens the critical step by sqrt(1 + zeta^2) - zeta.
  { L::damping_ratio(typename L::template Pair<double>{}) } -> std::convertible_to<double>;
};

}  // namespace icedem::contact
