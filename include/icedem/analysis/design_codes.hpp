// SPDX-License-Identifier: MIT
// Host-only design-code ice-load formulas (cones, ships, piles) the DEM results are compared with.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/ellint_2.hpp>

#include "icedem/math/constants.hpp"

// Formulas and worked examples: the project reference REFERENCE.md (from the cited codes and papers).
// All inputs and outputs are SI (m, s, kg, N, Pa, rad) unless a brief says otherwise.

namespace icedem::analysis {

/// Gravitational acceleration used by the design formulas, 9.81 m/s^2.
/// Not math::standard_gravity (9.80665): the design codes and the IceFloe worked example use 9.81,
/// and only 9.81 reproduces that example to its printed six digits (9.80665 gives Hl = 209,606 N
/// against the printed 209,678 N).
inline constexpr double design_gravity = 9.81;

/// Converts an angle from degrees to radians.
constexpr double deg(double degrees) noexcept { return degrees * (math::pi<double> / 180.0); }

}  // namespace icedem::analysis

namespace icedem::detail {

/// Throws std::invalid_argument "<where>: <param> must be <range>, got <value>" when `ok` is false.
inline void design_require(bool ok, const char* where, const char* param, const std::string& range, double got) {
  if (ok) return;
  std::ostringstream msg;
  msg << where << ": " << param << " must be " << range << ", got " << got;
  throw std::invalid_argument(msg.str());
}

/// Complete elliptic integral of the first kind K(k), modulus k in [0, 1) (Boost.Math, by
/// Carlson's symmetric forms: the same value with every standard library).
inline double comp_ellint_k(double k) { return boost::math::ellint_1(k); }

/// Complete elliptic integral of the second kind E(k), modulus k in [0, 1) (Boost.Math).
inline double comp_ellint_e(double k) { return boost::math::ellint_2(k); }

}  // namespace icedem::detail

namespace icedem::analysis {

// ---------------------------------------------------------------------------------------------
// Level ice on an upward-breaking cone
// ---------------------------------------------------------------------------------------------

/// Flexural characteristic length of a floating ice plate, Lc = (E h^3 / (12 rho_w g (1 - nu^2)))^(1/4), in m.
/// E Young's modulus (Pa), h thickness (m), rho_w water density (kg/m^3), nu Poisson's ratio, g gravity (m/s^2).
inline double characteristic_length(double E, double h, double rho_w, double nu = 0.3, double g = design_gravity) {
  constexpr const char* where = "characteristic_length";
  detail::design_require(E > 0.0, where, "E", "> 0 Pa", E);
  detail::design_require(h > 0.0, where, "h", "> 0 m", h);
  detail::design_require(rho_w > 0.0, where, "rho_w", "> 0 kg/m^3", rho_w);
  detail::design_require(nu >= 0.0 && nu < 0.5, where, "nu", "in [0, 0.5)", nu);
  detail::design_require(g > 0.0, where, "g", "> 0 m/s^2", g);
  return std::pow(E * h * h * h / (12.0 * rho_w * g * (1.0 - nu * nu)), 0.25);
}

/// Ice-breaking frequency on a narrow cone, f = v / (K h), in Hz: one failure per breaking length K h.
/// v ice drift speed (m/s), h thickness (m), K breaking length in thicknesses (4-7 typical, REFERENCE.md).
inline double breaking_frequency(double v, double h, double K) {
  constexpr const char* where = "breaking_frequency";
  detail::design_require(v >= 0.0, where, "v", ">= 0 m/s", v);
  detail::design_require(h > 0.0, where, "h", "> 0 m", h);
  detail::design_require(K > 0.0, where, "K", "> 0 (typically 4-7)", K);
  return v / (K * h);
}

/// Inputs of the ISO 19906 (Croasdale & Cammaert 1994) upward-breaking cone model.
/// Defaults are the OpenFAST IceFloe test case quoted in REFERENCE.md.
struct Iso19906ConeParams {
  double diameter = 5.0;                     ///< waterline diameter D, m
  double ice_thickness = 1.0;                ///< level-ice thickness h, m
  double cone_angle = deg(60.0);             ///< cone angle alpha from the horizontal, rad, in (0, pi/2)
  double ice_structure_friction = 0.15;      ///< ice-structure friction coefficient mu
  double ice_ice_friction = 0.05;            ///< ice-ice friction coefficient mu_i
  double flexural_strength = 0.7e6;          ///< flexural strength sigma_f, Pa
  double ice_density = 916.2;                ///< ice density rho_i, kg/m^3
  double water_density = 999.8;              ///< water density rho_w, kg/m^3
  double youngs_modulus = 8.0e9;             ///< ice Young's modulus E, Pa
  double poisson_ratio = 0.3;                ///< ice Poisson's ratio nu
  double rubble_height = 3.0;                ///< ride-up rubble height hr, m
  double rubble_porosity = 0.3;              ///< rubble porosity e, in [0, 1)
  double rubble_angle = deg(40.0);           ///< rubble slope angle theta, rad, in (0, alpha]
  double rubble_friction_angle = deg(45.0);  ///< rubble internal friction angle phi, rad
  double rubble_cohesion = 0.0;              ///< rubble cohesion c, Pa
  double gravity = design_gravity;           ///< gravitational acceleration g, m/s^2
};

/// Horizontal load components of the ISO 19906 cone model, N (and the two lengths, m).
struct Iso19906ConeLoad {
  double h_b = 0.0;                    ///< Hb, breaking the sheet in flexure, N
  double h_p = 0.0;                    ///< Hp, pushing the sheet through the rubble pile, N
  double h_r = 0.0;                    ///< Hr, pushing ice blocks up the slope through the rubble, N
  double h_l = 0.0;                    ///< Hl, lifting the rubble on the slope before breaking, N
  double h_t = 0.0;                    ///< Ht, turning the ice blocks at the top of the cone, N
  double total = 0.0;                  ///< H = (Hp + Hl + Ht + Hr + Hb) / (1 - Hb / (sigma_f lc h)), N
  double characteristic_length = 0.0;  ///< Lc of the sheet, m
  double crack_length = 0.0;           ///< circumferential crack length lc = D + (pi^2/4) Lc, m
};

/// Horizontal level-ice load on an upward-breaking cone by ISO 19906 A.8.2.4.4.2
/// (Croasdale & Cammaert 1994); formula as in REFERENCE.md. Throws std::invalid_argument on
/// inputs outside the model's range, naming the member.
inline Iso19906ConeLoad iso19906_cone(const Iso19906ConeParams& p) {
  constexpr const char* where = "iso19906_cone";
  const double pi = math::pi<double>;
  const double a = p.cone_angle;
  detail::design_require(p.diameter > 0.0, where, "diameter", "> 0 m", p.diameter);
  detail::design_require(p.ice_thickness > 0.0, where, "ice_thickness", "> 0 m", p.ice_thickness);
  detail::design_require(a > 0.0 && a < 0.5 * pi, where, "cone_angle", "in (0, pi/2) rad", a);
  // Both denominators cos a - mu sin a (xi, Hr) and sin a - mu cos a (Ht) must stay positive.
  const double mu = p.ice_structure_friction;
  const double mu_max = std::min(std::tan(a), 1.0 / std::tan(a));
  detail::design_require(mu >= 0.0 && mu < mu_max, where, "ice_structure_friction",
                         "in [0, min(tan, cot)(cone_angle)) = [0, " + std::to_string(mu_max) + ")", mu);
  detail::design_require(p.ice_ice_friction >= 0.0, where, "ice_ice_friction", ">= 0", p.ice_ice_friction);
  detail::design_require(p.flexural_strength > 0.0, where, "flexural_strength", "> 0 Pa", p.flexural_strength);
  detail::design_require(p.ice_density > 0.0, where, "ice_density", "> 0 kg/m^3", p.ice_density);
  detail::design_require(p.water_density > 0.0, where, "water_density", "> 0 kg/m^3", p.water_density);
  detail::design_require(p.youngs_modulus > 0.0, where, "youngs_modulus", "> 0 Pa", p.youngs_modulus);
  detail::design_require(p.poisson_ratio >= 0.0 && p.poisson_ratio < 0.5, where, "poisson_ratio", "in [0, 0.5)",
                         p.poisson_ratio);
  detail::design_require(p.rubble_height >= 0.0, where, "rubble_height", ">= 0 m", p.rubble_height);
  detail::design_require(p.rubble_porosity >= 0.0 && p.rubble_porosity < 1.0, where, "rubble_porosity", "in [0, 1)",
                         p.rubble_porosity);
  // The rubble slope cannot be steeper than the cone; (1 - tan theta / tan a) would turn negative.
  detail::design_require(p.rubble_angle > 0.0 && p.rubble_angle <= a, where, "rubble_angle", "in (0, cone_angle] rad",
                         p.rubble_angle);
  detail::design_require(p.rubble_friction_angle >= 0.0 && p.rubble_friction_angle < 0.5 * pi, where,
                         "rubble_friction_angle", "in [0, pi/2) rad", p.rubble_friction_angle);
  detail::design_require(p.rubble_cohesion >= 0.0, where, "rubble_cohesion", ">= 0 Pa", p.rubble_cohesion);
  detail::design_require(p.gravity > 0.0, where, "gravity", "> 0 m/s^2", p.gravity);

  const double D = p.diameter, h = p.ice_thickness, g = p.gravity, mu_i = p.ice_ice_friction;
  const double rho_i = p.ice_density, rho_w = p.water_density, hr = p.rubble_height, e = p.rubble_porosity;
  const double sa = std::sin(a), ca = std::cos(a), ta = std::tan(a);
  const double tt = std::tan(p.rubble_angle);
  const double cot_t = 1.0 / tt, cot_a = 1.0 / ta;
  const double slope = 1.0 - tt / ta;                  // (1 - tan theta / tan alpha), recurring factor
  const double rubble_weight = rho_i * g * (1.0 - e);  // unit weight of the rubble, N/m^3

  Iso19906ConeLoad r;
  r.characteristic_length = characteristic_length(p.youngs_modulus, h, rho_w, p.poisson_ratio, g);
  r.crack_length = D + 0.25 * pi * pi * r.characteristic_length;
  const double xi = (sa + mu * ca) / (ca - mu * sa);
  r.h_b =
      0.68 * xi * p.flexural_strength * std::pow(rho_w * g * std::pow(h, 5) / p.youngs_modulus, 0.25) * r.crack_length;
  r.h_p = D * hr * hr * mu_i * rubble_weight * slope * slope / (2.0 * tt);
  const double force_p = 0.5 * mu_i * (mu_i + mu) * rubble_weight * hr * hr * sa * (cot_t - cot_a) * slope +
                         0.5 * (mu_i + mu) * rubble_weight * hr * hr * ca / ta * slope +
                         hr * h * rho_i * g * (sa + mu * ca) / sa;
  r.h_r = D * force_p / (ca - mu * sa);
  r.h_l = xi * D * hr * slope *
          (0.5 * hr * rubble_weight * (cot_t - cot_a + std::tan(p.rubble_friction_angle) * slope) + p.rubble_cohesion);
  r.h_t = 1.5 * D * h * h * rho_i * g * ca / (sa - mu * ca);
  // Amplification for the crack-length reduction: meaningful only while Hb < sigma_f lc h.
  const double ratio = r.h_b / (p.flexural_strength * r.crack_length * h);
  detail::design_require(ratio < 1.0, where, "cone_angle/ice_structure_friction",
                         "such that Hb / (flexural_strength lc h) < 1 (xi too large)", ratio);
  r.total = (r.h_p + r.h_l + r.h_t + r.h_r + r.h_b) / (1.0 - ratio);
  return r;
}

/// Inputs of Ralston's plastic-limit cone model (Ralston 1977, POAC; as in IEC 61400-3 and API RP 2N).
struct RalstonConeParams {
  double diameter = 5.0;                 ///< waterline diameter D, m
  double cone_top_diameter = 0.0;        ///< cone-top diameter D_T (where ride-up ends), m, in [0, D]
  double ice_thickness = 1.0;            ///< level-ice thickness h, m
  double ride_up_thickness = 1.0;        ///< thickness t_r of ice riding up the cone, m (often taken = h)
  double cone_angle = deg(60.0);         ///< cone angle alpha from the horizontal, rad, in (0, pi/2)
  double ice_structure_friction = 0.15;  ///< ice-structure friction coefficient mu
  double flexural_strength = 0.7e6;      ///< flexural strength sigma_f, Pa
  double ice_density = 916.2;            ///< ice density rho_i, kg/m^3
  double gravity = design_gravity;       ///< gravitational acceleration g, m/s^2
};

/// Horizontal load components of Ralston's cone model, N.
struct RalstonConeLoad {
  double h_b = 0.0;    ///< Hb, breaking the sheet (plastic limit), N
  double h_r = 0.0;    ///< Hr, ride-up of the broken ice, N
  double total = 0.0;  ///< H = Hb + Hr, N
};

/// Horizontal ice load on a cone by Ralston's plastic-limit analysis, formula as in REFERENCE.md
/// (also OpenFAST IceFloe, IceFlexIEC.f90). K and E are the complete elliptic integrals of modulus
/// k = sin(alpha). Throws std::invalid_argument on inputs outside the model's range.
inline RalstonConeLoad ralston_cone(const RalstonConeParams& p) {
  constexpr const char* where = "ralston_cone";
  const double pi = math::pi<double>;
  const double a = p.cone_angle, mu = p.ice_structure_friction;
  detail::design_require(p.diameter > 0.0, where, "diameter", "> 0 m", p.diameter);
  detail::design_require(p.cone_top_diameter >= 0.0 && p.cone_top_diameter <= p.diameter, where, "cone_top_diameter",
                         "in [0, diameter] m", p.cone_top_diameter);
  detail::design_require(p.ice_thickness > 0.0, where, "ice_thickness", "> 0 m", p.ice_thickness);
  detail::design_require(p.ride_up_thickness >= 0.0, where, "ride_up_thickness", ">= 0 m", p.ride_up_thickness);
  detail::design_require(a > 0.0 && a < 0.5 * pi, where, "cone_angle", "in (0, pi/2) rad", a);
  detail::design_require(mu >= 0.0, where, "ice_structure_friction", ">= 0", mu);
  detail::design_require(p.flexural_strength > 0.0, where, "flexural_strength", "> 0 Pa", p.flexural_strength);
  detail::design_require(p.ice_density > 0.0, where, "ice_density", "> 0 kg/m^3", p.ice_density);
  detail::design_require(p.gravity > 0.0, where, "gravity", "> 0 m/s^2", p.gravity);

  const double D = p.diameter, h = p.ice_thickness, sf = p.flexural_strength, g = p.gravity;
  const double sa = std::sin(a), ca = std::cos(a), ta = std::tan(a);
  // 1 - g_r mu is the common denominator. Solving 1 - g_r(mu) mu = 0 for mu gives the friction
  // limit mu_max = (pi/2) sin^2 a / (sin a + a / cos a - 2 a cos a), positive for a in (0, pi/2).
  const double mu_max = 0.5 * pi * sa * sa / (sa + a / ca - 2.0 * a * ca);
  detail::design_require(mu < mu_max, where, "ice_structure_friction",
                         "< " + std::to_string(mu_max) + " for this cone_angle (1 - g_r mu > 0)", mu);
  const double g_r = (sa + a / ca) / (2.0 * mu * a * ca + 0.5 * pi * sa * sa);
  const double denom = 1.0 - g_r * mu;

  constexpr double y = 2.711;  // Tresca yield-criterion constant of Ralston's analysis
  const double big_g = p.ice_density * g * D * D / (4.0 * sf * h);  // ice weight / ice strength
  const double x = 1.0 + 1.0 / std::sqrt(3.0 * big_g + 0.5 * y);    // > 1, so ln x > 0 and x - 1 > 0
  RalstonConeLoad r;
  r.h_b = sf * h * h / 3.0 * ta / denom * (big_g * (x - 1.0) * (x + 2.0) + (1.0 + y * x * std::log(x)) / (x - 1.0));
  const double w =
      p.ice_density * g * p.ride_up_thickness * (D * D - p.cone_top_diameter * p.cone_top_diameter) / (4.0 * ca);
  const double k = sa;  // elliptic modulus
  const double f = mu * detail::comp_ellint_k(k) * ca + sa;
  r.h_r = w * (ta + mu * (detail::comp_ellint_e(k) - f * g_r * ca)) / denom;
  r.total = r.h_b + r.h_r;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Ship in level ice
// ---------------------------------------------------------------------------------------------

/// Inputs of Lindqvist's (1989) level-ice resistance. Defaults are the Xue Long example of
/// REFERENCE.md, with sea-water density (the example does not state rho_w; 1025 reproduces its 1314 kN).
struct LindqvistParams {
  double length = 167.0;              ///< ship length L, m
  double beam = 22.6;                 ///< beam B, m
  double draft = 9.0;                 ///< draft T, m
  double stem_angle = deg(30.0);      ///< stem angle phi from the horizontal, rad, in (0, pi/2)
  double entrance_angle = deg(30.0);  ///< waterline entrance angle alpha, rad, in (0, pi/2)
  double ice_thickness = 1.0;         ///< level-ice thickness h, m
  double bending_strength = 0.5e6;    ///< ice bending strength sigma_b, Pa
  double friction = 0.1;              ///< hull-ice friction coefficient mu
  double youngs_modulus = 2.0e9;      ///< ice Young's modulus E, Pa
  double poisson_ratio = 0.3;         ///< ice Poisson's ratio nu
  double ice_density = 900.0;         ///< ice density rho_i, kg/m^3
  double water_density = 1025.0;      ///< water density rho_w, kg/m^3
  double speed = 2.0;                 ///< ship speed v, m/s
  double gravity = design_gravity;    ///< gravitational acceleration g, m/s^2
};

/// Lindqvist resistance components, N. r_c, r_b, r_s are the speed-independent parts.
struct LindqvistResistance {
  double r_c = 0.0;    ///< Rc, crushing at the stem, N
  double r_b = 0.0;    ///< Rb, bending failure of the sheet, N
  double r_s = 0.0;    ///< Rs, submersion (buoyancy and friction of broken ice), N
  double total = 0.0;  ///< R = (Rc + Rb)(1 + 1.4 v / sqrt(g h)) + Rs (1 + 9.4 v / sqrt(g L)), N
};

/// Level-ice resistance of a ship by Lindqvist (1989), "A straightforward method for calculation of
/// ice resistance of ships", POAC'89; formula as in REFERENCE.md.
inline LindqvistResistance lindqvist_resistance(const LindqvistParams& p) {
  constexpr const char* where = "lindqvist_resistance";
  const double pi = math::pi<double>;
  detail::design_require(p.length > 0.0, where, "length", "> 0 m", p.length);
  detail::design_require(p.beam > 0.0, where, "beam", "> 0 m", p.beam);
  detail::design_require(p.draft > 0.0, where, "draft", "> 0 m", p.draft);
  detail::design_require(p.stem_angle > 0.0 && p.stem_angle < 0.5 * pi, where, "stem_angle", "in (0, pi/2) rad",
                         p.stem_angle);
  detail::design_require(p.entrance_angle > 0.0 && p.entrance_angle < 0.5 * pi, where, "entrance_angle",
                         "in (0, pi/2) rad", p.entrance_angle);
  detail::design_require(p.ice_thickness > 0.0, where, "ice_thickness", "> 0 m", p.ice_thickness);
  detail::design_require(p.bending_strength > 0.0, where, "bending_strength", "> 0 Pa", p.bending_strength);
  detail::design_require(p.friction >= 0.0, where, "friction", ">= 0", p.friction);
  detail::design_require(p.youngs_modulus > 0.0, where, "youngs_modulus", "> 0 Pa", p.youngs_modulus);
  detail::design_require(p.poisson_ratio >= 0.0 && p.poisson_ratio < 0.5, where, "poisson_ratio", "in [0, 0.5)",
                         p.poisson_ratio);
  detail::design_require(p.ice_density > 0.0, where, "ice_density", "> 0 kg/m^3", p.ice_density);
  detail::design_require(p.water_density >= p.ice_density, where, "water_density", ">= ice_density kg/m^3",
                         p.water_density);
  detail::design_require(p.speed >= 0.0, where, "speed", ">= 0 m/s", p.speed);
  detail::design_require(p.gravity > 0.0, where, "gravity", "> 0 m/s^2", p.gravity);

  const double L = p.length, B = p.beam, T = p.draft, h = p.ice_thickness, mu = p.friction, g = p.gravity;
  const double phi = p.stem_angle, alpha = p.entrance_angle, sb = p.bending_strength;
  const double sp = std::sin(phi), cp = std::cos(phi), tp = std::tan(phi);
  const double sal = std::sin(alpha), tal = std::tan(alpha);
  // psi: angle between the hull normal at the stem and the horizontal plane normal to the
  // waterline, tan psi = tan phi / sin alpha (Lindqvist 1989).
  const double psi = std::atan(tp / sal);
  const double cpsi = std::cos(psi), tpsi = std::tan(psi);
  const double crush_denom = 1.0 - mu * sp / cpsi;
  detail::design_require(crush_denom > 0.0, where, "friction",
                         "< cos(psi)/sin(stem_angle) = " + std::to_string(cpsi / sp), mu);

  LindqvistResistance r;
  r.r_c = 0.5 * sb * h * h * (tp + mu * cp / cpsi) / crush_denom;
  const double plate_term =
      std::sqrt(p.youngs_modulus / (12.0 * (1.0 - p.poisson_ratio * p.poisson_ratio) * g * p.water_density));
  r.r_b = 27.0 / 64.0 * sb * B * std::pow(h, 1.5) / plate_term * (tpsi + mu * cp / (sal * cpsi)) * (1.0 + 1.0 / cpsi);
  r.r_s = (p.water_density - p.ice_density) * g * h * B *
          (T * (B + T) / (B + 2.0 * T) +
           mu * (0.7 * L - T / tp - B / (4.0 * tal) + T * cp * cpsi * std::sqrt(1.0 / (sp * sp) + 1.0 / (tal * tal))));
  r.total =
      (r.r_c + r.r_b) * (1.0 + 1.4 * p.speed / std::sqrt(g * h)) + r.r_s * (1.0 + 9.4 * p.speed / std::sqrt(g * L));
  return r;
}

/// Inputs of the Riska et al. (1997) level-ice resistance (Finnish-Swedish ice class rules).
/// Defaults are the Xue Long example of REFERENCE.md.
struct RiskaParams {
  double length = 167.0;          ///< ship length L, m
  double beam = 22.6;             ///< beam B, m
  double draft = 9.0;             ///< draft T, m
  double parallel_length = 80.0;  ///< length of the parallel midbody Lpar, m
  double bow_length = 35.0;       ///< length of the bow Lbow, m
  double stem_angle = deg(30.0);  ///< stem angle phi, rad, in (0, pi/2) (the formula uses degrees)
  double ice_thickness = 1.0;     ///< level-ice thickness h, m
  double speed = 2.0;             ///< ship speed v, m/s
};

/// Riska resistance R = C1 + C2 v, in SI units.
struct RiskaResistance {
  double c1 = 0.0;     ///< C1, speed-independent part, N
  double c2 = 0.0;     ///< C2, speed coefficient, N s/m
  double total = 0.0;  ///< R = C1 + C2 v, N
};

/// Level-ice resistance by Riska, Wilhelmson, Englund & Leiviskä (1997), "Performance of merchant
/// vessels in ice in the Baltic", Helsinki Univ. of Technology report 52; formula as in REFERENCE.md.
/// The published coefficients give kN (C1) and kN s/m (C2) with the stem angle in degrees; the
/// result is converted to N here.
inline RiskaResistance riska_resistance(const RiskaParams& p) {
  constexpr const char* where = "riska_resistance";
  const double pi = math::pi<double>;
  detail::design_require(p.length > 0.0, where, "length", "> 0 m", p.length);
  detail::design_require(p.beam > 0.0, where, "beam", "> 0 m", p.beam);
  detail::design_require(p.draft > 0.0, where, "draft", "> 0 m", p.draft);
  detail::design_require(p.parallel_length >= 0.0, where, "parallel_length", ">= 0 m", p.parallel_length);
  detail::design_require(p.bow_length >= 0.0, where, "bow_length", ">= 0 m", p.bow_length);
  detail::design_require(p.stem_angle > 0.0 && p.stem_angle < 0.5 * pi, where, "stem_angle", "in (0, pi/2) rad",
                         p.stem_angle);
  detail::design_require(p.ice_thickness > 0.0, where, "ice_thickness", "> 0 m", p.ice_thickness);
  detail::design_require(p.speed >= 0.0, where, "speed", ">= 0 m/s", p.speed);

  // Empirical coefficients (Riska et al. 1997), fitted to Baltic trials; with lengths in m they give C1 in kN
  // and C2 in kN s/m.
  constexpr double f1 = 0.23, f2 = 4.58, f3 = 1.47, f4 = 0.29;
  constexpr double g1 = 18.9, g2 = 0.67, g3 = 1.55;
  const double B = p.beam, T = p.draft, h = p.ice_thickness;
  const double phi_deg = p.stem_angle * (180.0 / pi);
  const double c1_kn =
      f1 * B * p.parallel_length * h / (2.0 * T / B + 1.0) +
      (1.0 + 0.021 * phi_deg) * (f2 * B * h * h + f3 * p.bow_length * h * h + f4 * B * p.bow_length * h);
  const double c2_kn = (1.0 + 0.063 * phi_deg) * (g1 * std::pow(h, 1.5) + g2 * B * h) +
                       g3 * h * (1.0 + 1.2 * T / B) * B * B / std::sqrt(p.length);
  RiskaResistance r;
  r.c1 = 1.0e3 * c1_kn;
  r.c2 = 1.0e3 * c2_kn;
  r.total = r.c1 + r.c2 * p.speed;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Ice crushing on a vertical pile
// ---------------------------------------------------------------------------------------------

/// Inputs of the ISO 19906 global crushing pressure on a vertical structure.
/// Defaults are the worked example of REFERENCE.md.
struct PileCrushingParams {
  double strength_coefficient =
      2.2e6;                   ///< ice strength coefficient C_R, Pa (ISO: 2.8 Arctic, 2.4 sub-Arctic, 1.8 Baltic MPa)
  double ice_thickness = 1.0;  ///< ice thickness h, m
  double width = 5.0;          ///< structure width w, m
  double reference_thickness = 1.0;  ///< reference thickness h1, m
  double exponent_m = -0.16;         ///< aspect-ratio exponent m
};

/// Global crushing pressure and force.
struct PileCrushingLoad {
  double exponent_n = 0.0;  ///< thickness exponent n used (-0.5 + h/5 below 1 m, -0.3 above)
  double pressure = 0.0;    ///< global average pressure p_G, Pa
  double force = 0.0;       ///< global force F = p_G w h, N
};

/// Global ice crushing force on a vertical pile, ISO 19906:2010 A.8.2.4.3.2:
/// F = p_G w h with p_G = C_R (h/h1)^n (w/h)^m. This is the 2010 form, which the worked example
/// follows; the 2019 edition adds an aspect-ratio term f_AR inside the bracket.
inline PileCrushingLoad iso19906_pile_crushing(const PileCrushingParams& p) {
  constexpr const char* where = "iso19906_pile_crushing";
  detail::design_require(p.strength_coefficient > 0.0, where, "strength_coefficient", "> 0 Pa", p.strength_coefficient);
  detail::design_require(p.ice_thickness > 0.0, where, "ice_thickness", "> 0 m", p.ice_thickness);
  detail::design_require(p.width > 0.0, where, "width", "> 0 m", p.width);
  detail::design_require(p.reference_thickness > 0.0, where, "reference_thickness", "> 0 m", p.reference_thickness);
  const double h = p.ice_thickness;
  PileCrushingLoad r;
  // The 1 m switch and the 5 m divisor are in metres by definition of the code, not relative to h1.
  r.exponent_n = h < 1.0 ? -0.5 + h / 5.0 : -0.3;
  r.pressure =
      p.strength_coefficient * std::pow(h / p.reference_thickness, r.exponent_n) * std::pow(p.width / h, p.exponent_m);
  r.force = r.pressure * p.width * h;
  return r;
}

}  // namespace icedem::analysis
