// SPDX-License-Identifier: MIT
// Run-wide settings of a simulation and their validation.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "icedem/core/macros.hpp"
#include "icedem/math/vec3.hpp"
#include "icedem/water/water.hpp"

namespace icedem {

/// The viscous (transmitting) boundary of Lysmer & Kuhlemeyer (1969): where the domain cuts a
/// continuum that goes on beyond it, the cut face carries the traction the lost continuum would,
/// for a plane wave leaving through it, sigma = rho c (v_far - v): a dashpot per unit area, with
/// the P-wave speed along the face's normal and the S-wave speed across it. Lumped onto the
/// elements flagged viscous_boundary (a band of depth b behind the face) in proportion to their
/// mass, each is pulled by m rate (v_far - v), rate = rho c A / M_band (1/s): the band's total is
/// the face's, rho c A. Only the horizontal components act (the normal is horizontal): the face
/// is free to heave and to pitch, as the edge of a floating plate whose far field drifts at
/// v_far. A constant mean push P through the face lags the band behind v_far by P / (rho c A).
template <class T>
struct ViscousBoundary {
  T rate_normal = T(0);                    ///< along `normal`, 1/s; 0 = no boundary
  T rate_shear = T(0);                     ///< horizontal, across `normal`, 1/s
  math::Vec3<T> normal{T(1), T(0), T(0)};  ///< unit, horizontal (z = 0)
  math::Vec3<T> velocity{};                ///< the far field's, m/s: state, changed between steps
  /// The band's mass at initialize() over its mass now: state, 1 until Simulation::
  /// set_viscous_band moves the band, which keeps the face's total rho c A whatever mass lies in it.
  T scale = T(1);

  /// The dashpot's force on an element of mass m (kg) at velocity v (m/s), N; z is never touched.
  ICEDEM_HD math::Vec3<T> force(T m, const math::Vec3<T>& v) const {
    const math::Vec3<T> dv{velocity.x - v.x, velocity.y - v.y, T(0)};
    const T along = dv.x * normal.x + dv.y * normal.y;
    const math::Vec3<T> dn{along * normal.x, along * normal.y, T(0)};
    return (dn * rate_normal + (dv - dn) * rate_shear) * (m * scale);
  }
  /// The fastest of the dashpots' rates as they act now, 1/s: an explicit dashpot needs it x dt <= 0.5.
  ICEDEM_HD T peak_rate() const { return (rate_normal > rate_shear ? rate_normal : rate_shear) * scale; }
};

/// Run-wide settings, SI units.
template <class T>
struct Settings {
  T dt = T(0);                                  ///< time step, s; 0 = dt_safety x critical step
  T dt_safety = T(0.25);                        ///< fraction of the critical step used when dt = 0, (0, 1]
  T skin = T(0);                                ///< Verlet skin, m; 0 = 0.2 x largest radius
  math::Vec3<T> gravity{T(0), T(0), -T(9.81)};  ///< m/s^2
  T local_damping = T(0);                       ///< Cundall local damping alpha, [0, 1)
  Water<T> water{};
  ViscousBoundary<T> boundary{};  ///< acts on the elements flagged viscous_boundary
  /// How a bond between a dormant (reservoir) element and a live one acts. false: as any bond,
  /// so the rigid reservoir holds the domain's rear in every direction. true: it carries nothing
  /// until release() frees its dormant end, and is formed then at that moment's geometry (new
  /// ice freezing onto the domain's rear face, which only the viscous boundary drives: a fed
  /// sheet whose rear is a transmitting face, not a clamp). Its pair touches through the
  /// contact law only while the live end is a loose piece, with no intact bond to live ice
  /// (the reservoir pushes rubble it catches up with, but does not clamp the intact rear).
  bool bonds_form_at_release = false;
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
  const auto& b = settings.boundary;
  need(b.rate_normal >= 0, "boundary.rate_normal", "[0, inf) 1/s", b.rate_normal);
  need(b.rate_shear >= 0, "boundary.rate_shear", "[0, inf) 1/s", b.rate_shear);
  if (b.rate_normal > 0 || b.rate_shear > 0) {
    need(b.normal.z == 0, "boundary.normal.z", "0 (the normal is horizontal)", b.normal.z);
    const double n2 = double(b.normal.x) * double(b.normal.x) + double(b.normal.y) * double(b.normal.y);
    need(std::abs(n2 - 1) < 1e-6, "boundary.normal (its length squared)", "1 +- 1e-6 (a unit vector)", n2);
  }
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
