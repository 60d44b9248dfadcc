// SPDX-License-Identifier: MIT
// The level ice and the water that every level-ice scenario shares (the cone, the ship): their
// parameters as describable groups whose keys sit at the scenario's top level, and the pieces of
// a build that turn them into a floating sheet, its material, its bonds and the water settings.
#pragma once

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "icedem/analysis/design_codes.hpp"
#include "icedem/bonds/parallel_bond.hpp"
#include "icedem/contact/hertz_mindlin.hpp"
#include "icedem/contact/material.hpp"
#include "icedem/engine/memory.hpp"
#include "icedem/engine/settings.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/params.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/scenarios/floating_sheet.hpp"
#include "icedem/scenarios/ice_sheet.hpp"

namespace icedem::scenarios {

/// The ice of a level-ice sheet: its thickness, packing and parallel bonds, its contact, and the
/// macro properties the virtual laboratory measured on that ice (the design codes' inputs). The
/// defaults are the model ice of the README's main job, calibrated at D/h = 0.267.
struct LevelIceParams {
  double thickness = 0.15;     ///< m
  double radius = 0.02;        ///< mean sphere radius, m (D/h = 0.267: 4 HCP layers' worth)
  double ice_density = 910.0;  ///< kg/m^3 (the sheet's mass per area is rho_i h)
  /// Random dense packing (isotropic: no lattice rows to cleave along), bonds across gaps up to
  /// 0.7 of the smaller radius; tests/physics/test_isotropic_ice.cpp.
  PackingParams packing = sheet_packing();
  // Bonds of model ice calibrated in the virtual laboratory for that packing at D/h = 0.267,
  // sigma_f at the beams' first crack (the strength a floating strip supports: test_plate.cpp):
  //   ice_calibration youngs_modulus=83.3e6 compressive_strength=166.7e3 flexural_strength=50e3 d_over_l=0.26667
  //     strength_from=first_crack packing.packing=random packing.bond_tolerance=0.7 packing.max_sweeps=200
  // (Froude-scaled Bohai ice: E/sigma_f = 1667, sigma_c/sigma_f = 3.33; docs/ice-laboratory.md).
  double bond_modulus = 127.20e6;     ///< parallel-bond modulus E_b, Pa
  double stiffness_ratio = 2.5;       ///< kn / ks
  double radius_multiplier = 1.0;     ///< bond radius / sphere radius
  double tensile_strength = 77.51e3;  ///< bond tensile strength, Pa
  double shear_strength = 163.2e3;    ///< bond shear strength, Pa
  /// Bond dashpots, critical damping ratios of a bonded pair's modes (bonds/parallel_bond.hpp).
  /// Stiffness-proportional, they damp a mode of frequency w by about zeta w / w_pair: 0.05
  /// gives the lattice's top mode (6.4 kHz for the default ice) a ratio of 0.36, so vibrations
  /// at the scale of one sphere, which the sheet's discreteness makes and real ice has not,
  /// die within a few periods, while flexural waves (near 1 Hz: 1e-5) keep their energy. The
  /// step shrinks to 0.7 of the undamped one. Cone main job, one run each: undamped, mean load
  /// 0.12 of ISO 19906 and 65 % of the bonds broken; 0.05, 0.17 and 61 %; 0.1, 0.18 and 59 %
  /// (docs/cone/README.md).
  double damping_normal = 0.05;
  double damping_shear = 0.05;
  double damping_twist = 0.05;
  double damping_bending = 0.05;
  double ice_friction = 0.1;     ///< ice-ice, -
  double ice_restitution = 0.3;  ///< -
  // What the calibration achieved with the bonds above (bending E on the nominal section): the
  // design codes' inputs (ISO 19906, Ralston; Lindqvist, Riska) and the ice's Lc.
  double flexural_strength = 50.08e3;  ///< sigma_f, Pa
  double youngs_modulus = 83.29e6;     ///< E, Pa

  /// The sheets' packing: random dense, radii D/2 (1 +- 0.2), bonds across gaps up to 0.7 r,
  /// 200 relaxation sweeps per size step (solid fraction about 0.53).
  static PackingParams sheet_packing() {
    PackingParams q;
    q.packing = "random";
    q.bond_tolerance = 0.7;
    q.max_sweeps = 200;
    return q;
  }

  /// Keys at the level of the scenario that holds the ice (call as LevelIceParams::describe(v)).
  template <class V>
  void describe(V& v) {
    v("thickness", thickness, "m", io::above(0.0).upto(10.0), "level ice thickness h");
    v("radius", radius, "m", io::above(0.0).upto(1.0), "mean sphere radius");
    v("ice_density", ice_density, "kg/m^3", io::above(0.0), "ice density");
    v.group("packing", packing);
    v("bond_modulus", bond_modulus, "Pa", io::above(0.0), "parallel-bond modulus");
    v("stiffness_ratio", stiffness_ratio, "-", io::above(0.0), "bond normal/shear stiffness ratio");
    v("radius_multiplier", radius_multiplier, "-", io::above(0.0).upto(1.0), "bond radius / sphere radius");
    v("tensile_strength", tensile_strength, "Pa", io::above(0.0), "bond tensile strength");
    v("shear_strength", shear_strength, "Pa", io::above(0.0), "bond shear strength");
    v("damping_normal", damping_normal, "-", io::at_least(0.0).below(1.0), "bond dashpot damping ratio, normal");
    v("damping_shear", damping_shear, "-", io::at_least(0.0).below(1.0), "bond dashpot damping ratio, shear");
    v("damping_twist", damping_twist, "-", io::at_least(0.0).below(1.0), "bond dashpot damping ratio, twist");
    v("damping_bending", damping_bending, "-", io::at_least(0.0).below(1.0), "bond dashpot damping ratio, bending");
    v("ice_friction", ice_friction, "-", io::at_least(0.0), "ice-ice friction coefficient");
    v("ice_restitution", ice_restitution, "-", io::above(0.0).upto(1.0), "ice-ice restitution");
    v("flexural_strength", flexural_strength, "Pa", io::above(0.0), "sigma_f of the ice for the design codes");
    v("youngs_modulus", youngs_modulus, "Pa", io::above(0.0), "ice E for the design codes and Lc");
  }
};

/// The water under a floating sheet (water/water.hpp): density, drag by wetted area, heave added
/// mass, absorbing bands.
struct WaterParams {
  double water_density = 1025.0;  ///< kg/m^3
  double drag_coefficient = 0.5;  ///< form drag on exposed edges C_d, - (Lu et al. 2011: 0.5-1)
  double skin_friction = 0.004;   ///< skin friction on the wetted bottom C_w, - (McPhee 1980: 0.003-0.006)
  /// 1 = heave added mass rho_w L_a per unit area (deep water, wavelength 2 pi L_a; Squire et
  /// al. 1996), 0 = none.
  int added_mass = 1;
  double added_mass_length = 0.0;  ///< L_a, m; 0 = the ice's characteristic length Lc
  /// Absorbing bands at the domain's open edges (Israeli & Orszag 1981): width, m (0 = none),
  /// and the damping rate at their outer edge, 1/s. Which edges: the scenario says.
  double sponge_width = 0.0;
  double sponge_rate = 2.0;

  /// Keys at the level of the scenario (call as WaterParams::describe(v)).
  template <class V>
  void describe(V& v) {
    v("water_density", water_density, "kg/m^3", io::above(0.0), "water density");
    // Bluff bodies carry 0.5-2 (Hoerner 1965, Fluid-Dynamic Drag, ch. 3: a plate across the flow
    // 1.17, a 2D one 1.98): 10 refuses a typo before a run blows up on it, no physical value.
    v("drag_coefficient", drag_coefficient, "-", io::at_least(0.0).upto(10.0),
      "form drag coefficient on exposed edges");
    v("skin_friction", skin_friction, "-", io::at_least(0.0).below(1.0),
      "skin friction coefficient on the wetted bottom");
    v("added_mass", added_mass, "-", io::at_least(0).upto(1), "1 = heave added mass rho_w L_a per unit area");
    v("added_mass_length", added_mass_length, "m", io::at_least(0.0), "added-mass length L_a (0 = Lc of the ice)");
    v("sponge_width", sponge_width, "m", io::at_least(0.0),
      "width of the absorbing bands at the domain's open edges (0 = none)");
    v("sponge_rate", sponge_rate, "1/s", io::at_least(0.0), "damping rate at the bands' outer edge");
  }
};

namespace level_ice {

/// The ice's characteristic length Lc = (E h^3 / (12 rho_w g (1 - nu^2)))^(1/4), nu = 0.3, of
/// the design-code inputs, m (REFERENCE.md).
inline double characteristic_length(const LevelIceParams& ice, const WaterParams& water) {
  return analysis::characteristic_length(ice.youngs_modulus, ice.thickness, water.water_density);
}

/// The heave added-mass length in use, m (0: none).
inline double added_mass_length(const LevelIceParams& ice, const WaterParams& water) {
  if (!water.added_mass) return 0.0;
  return water.added_mass_length > 0 ? water.added_mass_length : characteristic_length(ice, water);
}

/// Flexure needs several particles through the thickness (NRL report AD1096644): at least the
/// room of 3 HCP layers, h >= 2 r (1 + 2 sqrt(2/3)) = 5.27 r. Throws io::ParameterError naming
/// `thickness` and its range.
inline void check_layers(const LevelIceParams& ice) {
  if (hcp_layers(ice.thickness, ice.radius) < 3)
    io::refuse("thickness = ", ice.thickness, " m holds fewer than 3 sphere layers of radius ", ice.radius,
               " m; allowed range [", 2 * ice.radius * (1 + 2 * std::sqrt(2.0 / 3.0)), ", 10] m");
}

/// The ice must float: ice_density below water_density. Throws io::ParameterError naming both
/// keys and the allowed range (floating_sheet's own check names neither key).
inline void check_floats(const LevelIceParams& ice, const WaterParams& water) {
  if (!(ice.ice_density < water.water_density))
    io::refuse("ice_density = ", ice.ice_density, " kg/m^3 must be below water_density = ", water.water_density,
               " kg/m^3 for the ice to float; allowed range (0, water_density)");
}

/// Spheres in a sheet of ice over length x width (m), from its volume, the packing's solid
/// fraction and the mean sphere volume, without placing them: HCP and the jittered lattice at
/// their densest, pi / (3 sqrt 2) = 0.7405 (an upper bound: the box's faces cut whole rows off);
/// random at its target, radii uniform in r (1 +- s) having the mean cube r^3 (1 + s^2).
inline double sheet_spheres(const LevelIceParams& ice, double length, double width) {
  const auto& q = ice.packing;
  const bool random = q.packing == "random";
  const double phi = random ? q.solid_fraction : math::pi<double> / (3 * std::sqrt(2.0));
  const double spread = random ? q.size_spread : 0.0;
  const double sphere = 4.0 / 3.0 * math::pi<double> * std::pow(ice.radius, 3) * (1 + spread * spread);
  return phi * length * width * ice.thickness / sphere;
}

/// Refuses, before the packing is generated, a sheet whose model would not fit the host's
/// memory or, in a CUDA build, the GPU's free memory (scenarios/specimen.hpp
/// check_bonded_memory). Throws io::ParameterError naming the sheet's size and radius.
inline void check_sheet_memory(const LevelIceParams& ice, double length, double width,
                               std::optional<double> available = available_host_bytes(),
                               std::optional<double> device = available_device_bytes()) {
  const double n = sheet_spheres(ice, length, width);
  char what[200], advice[300];
  std::snprintf(what, sizeof what, "a sheet of %.6g m x %.6g m x %.6g m holds about %.3g spheres of radius %.6g m",
                length, width, ice.thickness, n, ice.radius);
  std::snprintf(advice, sizeof advice,
                "make the sheet smaller or the spheres larger (radius): the count goes as length x width x "
                "thickness / radius^3");
  check_bonded_memory(n, what, advice, available, device);
}

/// The sheet of `ice` over [x0, x0 + length] x [y0, y0 + width], floating at its draft under
/// still water at z = 0; refused first when its model would not fit the memory (check_sheet_memory).
inline FloatingSheet sheet(const LevelIceParams& ice, const WaterParams& water, double x0, double y0, double length,
                           double width) {
  check_sheet_memory(ice, length, width);
  return floating_sheet(x0, y0, length, width, ice.thickness, ice.radius, ice.packing, ice.ice_density,
                        water.water_density, 0);
}

/// The water settings: free surface at z = 0, drag by wetted area, the added mass in use; no
/// bands (the scenario knows its open edges) and no current.
template <class T>
void set_water(Settings<T>& s, const LevelIceParams& ice, const WaterParams& water) {
  s.water.enabled = true;
  s.water.level = 0;
  s.water.density = water.water_density;
  s.water.drag_coefficient = water.drag_coefficient;
  s.water.skin_friction = water.skin_friction;
  s.water.added_mass_length = added_mass_length(ice, water);
}

/// The viscous boundary (engine/settings.hpp ViscousBoundary) of a face of the sheet with
/// horizontal unit normal `normal`, `face_length` long (m; the face is h high), its band the
/// elements k with in_band(k): the dashpots of Lysmer & Kuhlemeyer (1969) for the in-plane waves
/// of a plate in plane stress, c_p = sqrt(E / (rho_i (1 - nu^2))) along the normal and
/// c_s = sqrt(E / (2 rho_i (1 + nu))) across it (nu = 0.3, as Lc; E the laboratory's macro
/// modulus, youngs_modulus), lumped onto the band by mass: rate = rho_i c h face_length / M_band.
/// Two opposite faces of one band (both sides of a channel) share one normal: the dashpot sees
/// the normal only through its projection. Throws std::invalid_argument for an empty band.
template <class T, class InBand>
ViscousBoundary<T> viscous_band(const LevelIceParams& ice, const FloatingSheet& sheet, InBand in_band,
                                double face_length, math::Vec3<double> normal) {
  double band_volume = 0;
  for (std::size_t k = 0; k < sheet.packing.size(); ++k)
    if (in_band(k)) band_volume += detail::sphere_volume(sheet.packing.radius[k]);
  if (!(band_volume > 0)) throw std::invalid_argument("viscous_band: no element of the sheet lies in the band");
  constexpr double nu = 0.3;
  const double rho = ice.ice_density, e = ice.youngs_modulus;
  const double c_p = std::sqrt(e / (rho * (1 - nu * nu))), c_s = std::sqrt(e / (2 * rho * (1 + nu)));
  const double per_speed = rho * ice.thickness * face_length / (sheet.element_density * band_volume);  // 1/m
  ViscousBoundary<T> b;
  b.rate_normal = T(c_p * per_speed);
  b.rate_shear = T(c_s * per_speed);
  b.normal = {T(normal.x), T(normal.y), T(0)};
  return b;
}

/// The viscous boundary of the sheet's rear face x = x_face (width m across), the ice beyond it
/// drifting in +x: viscous_band over the elements behind the face, normal +x.
template <class T>
ViscousBoundary<T> viscous_rear(const LevelIceParams& ice, const FloatingSheet& sheet, double x_face, double width) {
  return viscous_band<T>(ice, sheet, [&](std::size_t k) { return sheet.packing.x[k].x < x_face; }, width, {1, 0, 0});
}

/// The ice material of the sheet: sea ice with the sheet's element density (its mass per area
/// rho_i h whatever the packing), the ice's friction and restitution, E of the bonds.
inline contact::Material material(const LevelIceParams& ice, const FloatingSheet& sheet) {
  contact::Material m = contact::sea_ice();
  m.density = sheet.element_density;
  m.friction = ice.ice_friction;
  m.restitution = ice.ice_restitution;
  m.youngs_modulus = ice.bond_modulus;
  return m;
}

/// Sets sim's parallel-bond law to the ice's bonds and bonds the sheet's neighbours (gaps up to
/// the packing's tolerance).
template <class Sim>
void bond(Sim& sim, const LevelIceParams& ice, const FloatingSheet& sheet) {
  using T = typename Sim::T;
  sim.set_bond_params({.modulus = T(ice.bond_modulus),
                       .stiffness_ratio = T(ice.stiffness_ratio),
                       .radius_multiplier = T(ice.radius_multiplier),
                       .tensile_strength = T(ice.tensile_strength),
                       .shear_strength = T(ice.shear_strength),
                       .damping_normal = T(ice.damping_normal),
                       .damping_shear = T(ice.damping_shear),
                       .damping_twist = T(ice.damping_twist),
                       .damping_bending = T(ice.damping_bending)});
  sim.bond_neighbours(ice.packing.bond_tolerance + sheet.packing.bond_gap);
}

}  // namespace level_ice
}  // namespace icedem::scenarios
