// SPDX-License-Identifier: MIT
// Element materials (the host description), the pair choice of friction and restitution, and
// the shared combination rules a contact law mixes its pair constants with.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/core/macros.hpp"

namespace icedem::contact {

/// Bulk material of an element or a wall (SI units): the host description (a name, validated
/// below), never read by a kernel; a contact law mixes two into its own pair constants (Law::mix).
struct Material {
  std::string name = "ice";
  double density = 910.0;         ///< kg/m^3; first-year sea ice 900-920 (REFERENCE.md)
  double youngs_modulus = 1.0e9;  ///< Pa; contact (not bond) modulus
  double poisson_ratio = 0.3;     ///< -
  double friction = 0.2;          ///< Coulomb coefficient against the same material, -
  double restitution = 0.3;       ///< normal coefficient of restitution against the same material, -
  double rolling_friction = 0.0;  ///< rolling resistance coefficient (Ai et al. 2011), -
  double linear_stiffness =
      0.0;  ///< N/m, normal spring of the linear law; 0 = 4 E* R* (E r / (1 - nu^2) for equal spheres)
  double linear_shear_ratio =
      2.0 / 7.0;  ///< kt / kn of the linear law: equal normal and tangential periods for a sphere
};

/// Steel for structures: ice-steel friction 0.1-0.15 (REFERENCE.md).
inline Material steel() { return {"steel", 7850.0, 2.1e11, 0.3, 0.15, 0.5, 0.0, 0.0, 2.0 / 7.0}; }
/// Bohai-type first-year ice for contacts: ice-ice friction 0.05-0.3 (REFERENCE.md).
inline Material sea_ice() { return {}; }

/// A pair override of friction and restitution (Model::set_pair), in both orders.
struct PairOverride {
  int a, b;
  double friction, restitution;
};

/// The friction and restitution chosen for one ordered material pair, before a law mixes the
/// rest: the geometric means of the two materials' values unless a pair override is given.
struct PairChoice {
  double friction;     ///< Coulomb coefficient, -
  double restitution;  ///< normal coefficient of restitution, -
};

/// The choice for materials a and b (indices ia, ib): sqrt(mu_a mu_b) and sqrt(e_a e_b), or the
/// last override naming the pair in either order.
inline PairChoice choose_pair(const Material& a, const Material& b, unsigned ia, unsigned ib,
                              const std::vector<PairOverride>& overrides) {
  PairChoice c{std::sqrt(a.friction * b.friction), std::sqrt(a.restitution * b.restitution)};
  for (const auto& o : overrides)
    if ((o.a == int(ia) && o.b == int(ib)) || (o.a == int(ib) && o.b == int(ia))) c = {o.friction, o.restitution};
  return c;
}

/// Effective modulus of two elastic bodies, E* = 1 / ((1-nu_a^2)/E_a + (1-nu_b^2)/E_b), Pa
/// (Johnson 1985, Contact Mechanics, sec. 4.2).
inline double effective_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}
/// Effective shear modulus of Mindlin's tangential compliance, G* = 1 / ((2-nu_a)/G_a +
/// (2-nu_b)/G_b) with G = E / (2 (1+nu)), Pa (Johnson 1985, sec. 7.2).
inline double effective_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}
/// Rolling resistance coefficient of a pair: the arithmetic mean of the two materials', -.
inline double mixed_rolling_friction(const Material& a, const Material& b) {
  return 0.5 * (a.rolling_friction + b.rolling_friction);
}

/// The contact law's constants of every ordered material pair, row a, column b, in the
/// kernels' scalar T: each mixed on the host by the law (Law::mix) from the two materials and
/// the pair's choice of friction and restitution (choose_pair).
template <class Law, class T>
std::vector<typename Law::template Pair<T>> pair_table(const std::vector<Material>& materials,
                                                       const std::vector<PairOverride>& overrides) {
  const unsigned nm = static_cast<unsigned>(materials.size());
  std::vector<typename Law::template Pair<T>> table(nm * nm);
  for (unsigned a = 0; a < nm; ++a)
    for (unsigned b = 0; b < nm; ++b) {
      const auto& ma = materials[a];
      const auto& mb = materials[b];
      table[a * nm + b] = Law::mix(ma, mb, choose_pair(ma, mb, a, b, overrides)).template as<T>();
    }
  return table;
}

inline void validate(const Material& m) {
  auto need = [&](bool ok, const char* key, const char* range, double v) {
    if (!ok)
      throw std::invalid_argument("material '" + m.name + "': " + key + " = " + std::to_string(v) +
                                  " is outside the allowed range " + range);
  };
  need(m.density > 0, "density", "(0, inf) kg/m^3", m.density);
  need(m.youngs_modulus > 0, "youngs_modulus", "(0, inf) Pa", m.youngs_modulus);
  need(m.poisson_ratio > -1 && m.poisson_ratio < 0.5, "poisson_ratio", "(-1, 0.5)", m.poisson_ratio);
  need(m.friction >= 0, "friction", "[0, inf)", m.friction);
  need(m.restitution > 0 && m.restitution <= 1, "restitution", "(0, 1]", m.restitution);
  need(m.rolling_friction >= 0, "rolling_friction", "[0, inf)", m.rolling_friction);
  need(m.linear_stiffness >= 0, "linear_stiffness", "[0, inf) N/m", m.linear_stiffness);
  need(m.linear_shear_ratio > 0, "linear_shear_ratio", "(0, inf)", m.linear_shear_ratio);
}

}  // namespace icedem::contact
