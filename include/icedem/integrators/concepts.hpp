// SPDX-License-Identifier: MIT
// Contract of an integrator: the two halves of a step for one element.
#pragma once

#include <concepts>

#include "icedem/math/vec3.hpp"

namespace icedem::integrators {

/// Translational and rotational state of one element that an integrator advances.
template <class T>
struct Motion {
  math::Vec3<T> x, v, w;  ///< position m, velocity m/s, angular velocity rad/s
};

/// first_half(Motion&, force, torque, inv_mass, inv_inertia, dt) before the force pass,
/// second_half(...) after it.
template <class I>
concept Integrator = requires(Motion<double>& m, const math::Vec3<double>& f, double s) {
  I::first_half(m, f, f, s, s, s);
  I::second_half(m, f, f, s, s, s);
};

}  // namespace icedem::integrators
