// SPDX-License-Identifier: MIT
// Run-wide settings of a simulation and their validation.
#pragma once

#include <stdexcept>
#include <string>

#include "icedem/math/vec3.hpp"
#include "icedem/water/water.hpp"

namespace icedem {

/// Run-wide settings, SI units.
template <class T>
struct Settings {
  T dt = T(0);                                  ///< time step, s; 0 = dt_safety x critical step
  T dt_safety = T(0.25);                        ///< fraction of the critical step used when dt = 0, (0, 1]
  T skin = T(0);                                ///< Verlet skin, m; 0 = 0.2 x largest radius
  math::Vec3<T> gravity{T(0), T(0), -T(9.81)};  ///< m/s^2
  T local_damping = T(0);                       ///< Cundall local damping alpha, [0, 1)
  Water<T> water{};
};

/// Throws std::invalid_argument naming the first setting outside its allowed range.
template <class T>
void validate_settings(const Settings<T>& settings) {
  auto need = [](bool ok, const std::string& key, const std::string& range, double v) {
    if (!ok)
      throw std::invalid_argument("setting " + key + " = " + std::to_string(v) + " is outside the allowed range " +
                                  range);
  };
  need(settings.dt >= 0, "dt", "[0, critical time step] s (0 = automatic)", settings.dt);
  need(settings.dt_safety > 0 && settings.dt_safety <= 1, "dt_safety", "(0, 1]", settings.dt_safety);
  need(settings.skin >= 0, "skin", "[0, inf) m (0 = automatic)", settings.skin);
  need(settings.local_damping >= 0 && settings.local_damping < 1, "local_damping", "[0, 1)", settings.local_damping);
  if (settings.water.enabled) {
    need(settings.water.density > 0, "water.density", "(0, inf) kg/m^3", settings.water.density);
    need(settings.water.drag_coefficient >= 0, "water.drag_coefficient", "[0, inf)", settings.water.drag_coefficient);
    need(settings.water.moment_coefficient >= 0, "water.moment_coefficient", "[0, inf)",
         settings.water.moment_coefficient);
    need(settings.water.skin_friction >= 0 && settings.water.skin_friction < 1, "water.skin_friction", "[0, 1)",
         settings.water.skin_friction);
    need(settings.water.added_mass_length >= 0, "water.added_mass_length", "[0, inf) m",
         settings.water.added_mass_length);
    const auto& sp = settings.water.sponge;
    need(sp.width >= 0, "water.sponge.width", "[0, inf) m", sp.width);
    need(sp.rate >= 0, "water.sponge.rate", "[0, inf) 1/s", sp.rate);
    if (sp.width > 0 && sp.edges != 0u) {
      need(sp.x_hi > sp.x_lo, "water.sponge.x_hi", "(x_lo, inf) m", sp.x_hi);
      need(sp.y_hi > sp.y_lo, "water.sponge.y_hi", "(y_lo, inf) m", sp.y_hi);
    }
  }
}

}  // namespace icedem
