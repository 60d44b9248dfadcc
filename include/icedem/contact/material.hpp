// SPDX-License-Identifier: MIT
// Element materials, pair properties and the combination rules between two materials.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/core/macros.hpp"

namespace icedem::contact {

/// Bulk material of an element or a wall (SI units).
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

/// Properties of one ordered material pair, computed on the host, read in kernels.
template <class T>
struct PairMaterial {
  T e_star;       ///< effective modulus E* = 1 / ((1-nu_a^2)/E_a + (1-nu_b^2)/E_b), Pa
  T g_star;       ///< effective shear modulus G* = 1 / (2(2-nu_a)(1+nu_a)/E_a + ...), Pa
  T friction;     ///< -
  T rolling;      ///< rolling resistance coefficient, -
  T damping;      ///< dimensionless damping c of the law's reduced equation, from restitution
  T restitution;  ///< -
  T kn_linear;    ///< N/m: series combination of the materials' linear_stiffness (0: the linear law uses 4 E* R*)
  T kt_ratio;     ///< kt / kn of the linear law
};

/// Combination rules (documented in the README): E*, G* exact for two elastic spheres (Hertz,
/// Mindlin); friction and restitution by geometric mean unless a pair override is given;
/// rolling friction by arithmetic mean; linear springs in series.
struct PairOverride {
  int a, b;
  double friction, restitution;
};

inline double effective_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}
inline double effective_shear_modulus(const Material& a, const Material& b) {
  return 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
}

/// The law constants of every ordered material pair, row a, column b, by the combination rules
/// above (overrides for friction and restitution in both orders); the law turns restitution
/// into its damping constant (Law::damping_for_restitution).
template <class Law, class T>
std::vector<PairMaterial<T>> pair_table(const std::vector<Material>& materials,
                                        const std::vector<PairOverride>& overrides) {
  const unsigned nm = static_cast<unsigned>(materials.size());
  std::vector<PairMaterial<T>> table(nm * nm);
  for (unsigned a = 0; a < nm; ++a)
    for (unsigned b = 0; b < nm; ++b) {
      const auto& ma = materials[a];
      const auto& mb = materials[b];
      double mu = std::sqrt(ma.friction * mb.friction), e = std::sqrt(ma.restitution * mb.restitution);
      for (const auto& o : overrides)
        if ((o.a == int(a) && o.b == int(b)) || (o.a == int(b) && o.b == int(a))) {
          mu = o.friction;
          e = o.restitution;
        }
      double kn = 0;
      if (ma.linear_stiffness > 0 && mb.linear_stiffness > 0)
        kn = ma.linear_stiffness * mb.linear_stiffness / (ma.linear_stiffness + mb.linear_stiffness);
      table[a * nm + b] = {T(effective_modulus(ma, mb)),
                           T(effective_shear_modulus(ma, mb)),
                           T(mu),
                           T(0.5 * (ma.rolling_friction + mb.rolling_friction)),
                           T(Law::damping_for_restitution(e)),
                           T(e),
                           T(kn),
                           T(0.5 * (ma.linear_shear_ratio + mb.linear_shear_ratio))};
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
