// SPDX-License-Identifier: MIT
// The explicit time step: the critical step of the contact law and of the bonded network
// (each law supplies its own constants: Law::critical_time_step, the bond law through the
// power iteration of engine/stability.hpp and its dashpots' damping_beta), and the step
// chosen from it or checked against it.
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/contact/material.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/settings.hpp"
#include "icedem/engine/stability.hpp"
#include "icedem/math/constants.hpp"

namespace icedem::detail {

/// What the critical step depends on, host copies as built (masses and inverse inertias per
/// element, the material pair table, wall materials, bonds).
template <class Law, class BondParams, class T>
struct TimeStepInputs {
  const std::vector<contact::Material>& materials;
  const std::vector<typename Law::template Pair<T>>& pair_table;  // the law's constants, as the kernels read them
  const std::vector<unsigned>& element_material;
  const std::vector<unsigned>& wall_material;
  const std::vector<math::Vec3<T>>& x;
  const std::vector<T>& radius;
  const std::vector<T>& mass;
  const std::vector<T>& inv_inertia;
  const std::vector<unsigned char>& flags;
  const std::vector<std::pair<Index, Index>>& bonds;
  const BondParams& bond_params;
};

/// The critical step, s, and what sets it.
struct CriticalStep {
  double step;
  std::string limit;
};

/// Critical step: the contact law's (Rayleigh for Hertz) over all elements and the partners
/// they can meet, and for bonds 2 / omega_max of the bonded network (damped: Hughes 1987),
/// omega_max^2 the largest eigenvalue of M^-1 K by power iteration through the bond law.
template <class Law, class BondLaw, class BondParams, class T>
CriticalStep critical_step(const TimeStepInputs<Law, BondParams, T>& in) {
  using BondState = typename BondLaw::State;
  double crit = std::numeric_limits<double>::infinity();
  std::string limit;
  // Partners that can occur: every element material, and every wall material as a wall.
  std::vector<bool> elem_mat(in.materials.size(), false), wall_mat(in.materials.size(), false);
  for (unsigned m : in.element_material) elem_mat[m] = true;
  for (unsigned m : in.wall_material) wall_mat[m] = true;
  const auto& table = in.pair_table;
  const unsigned n_materials = static_cast<unsigned>(in.materials.size());
  const Index n = static_cast<Index>(in.x.size());
  for (Index k = 0; k < n; ++k)
    for (unsigned m = 0; m < in.materials.size(); ++m)
      for (bool wall : {false, true}) {
        if (!(wall ? wall_mat[m] : elem_mat[m])) continue;
        // The kernels' constants (rounded to T), back in double.
        const auto pm = table[in.element_material[k] * n_materials + m].template as<double>();
        // The contact's dashpot shortens its step as any damped oscillator's (Hughes 1987,
        // sec. 9.1): by sqrt(1 + zeta^2) - zeta, 0.43 at e = 1e-4 for the linear law.
        const double zeta = Law::damping_ratio(pm);
        const double c =
            Law::critical_time_step(in.materials[in.element_material[k]], pm, in.radius[k], in.mass[k], wall) *
            (std::sqrt(1 + zeta * zeta) - zeta);
        if (c < crit) {
          crit = c;
          limit = "contact law of element " + std::to_string(k) + " (material '" +
                  in.materials[in.element_material[k]].name + "') against " +
                  (wall ? "a wall of '" : "an element of '") + in.materials[m].name + "'";
          if (zeta > 0) limit += ", damping ratio " + std::to_string(zeta) + " from its restitution";
        }
      }
  if constexpr (BondLaw::enabled) {
    const double lambda = detail::bonded_max_eigenvalue<BondLaw>(in.bond_params, in.x, in.radius, in.bonds, in.mass,
                                                                 in.inv_inertia, in.flags);
    // Bond dashpots damp the network's modes about in proportion to their frequency
    // (C = beta K): the top mode, at omega_max, has zeta = beta omega_max / 2.
    double beta = 0;
    if constexpr (requires { BondLaw::damping_beta(in.bond_params, BondState{}, T(1), T(1), T(1), T(1)); }) {
      if (BondLaw::damped(in.bond_params))
        for (const auto& [i, j] : in.bonds) {
          const BondState st = BondLaw::create(in.bond_params, in.x[i], in.x[j], in.radius[i], in.radius[j]);
          beta = std::max(beta, double(BondLaw::damping_beta(in.bond_params, st, in.mass[i], in.mass[j],
                                                             T(1) / in.inv_inertia[i], T(1) / in.inv_inertia[j])));
        }
    }
    const double omega = std::sqrt(lambda), zeta = 0.5 * beta * omega;
    if (lambda > 0 && detail::damped_critical_step(omega, zeta) < crit) {
      crit = detail::damped_critical_step(omega, zeta);
      std::ostringstream msg;
      msg << "bonded network (highest natural frequency " << omega / (2 * math::pi<double>) << " Hz";
      if (zeta > 0) msg << ", damping ratio " << zeta << " from the bond dashpots";
      msg << ")";
      limit = msg.str();
    }
  }
  return {crit, limit};
}

/// The smallest step a user may set, as a fraction of the critical step: a run at a thousandth
/// of it takes more than 1000 times the steps it needs (the automatic step is dt_safety = 0.4 of
/// it), which is a typo (dt = 1e-12 for 1e-5 s), not a choice any result needs.
inline constexpr double min_dt_fraction = 1e-3;

/// The step of a run: settings.dt when it is set (refused above the critical step or below
/// min_dt_fraction of it), else dt_safety x critical; refused too when an absorbing band would
/// be unstable at it.
template <class T>
T chosen_step(const Settings<T>& settings, T critical, const std::string& limit) {
  T dt;
  if (settings.dt > T(0)) {
    // No floor where nothing limits the step (a lone element: the critical step is infinite).
    const double lowest = std::isfinite(double(critical)) ? min_dt_fraction * double(critical) : 0.0;
    if (settings.dt > critical || double(settings.dt) < lowest) {
      std::ostringstream msg;
      msg << "time step dt = " << settings.dt << " s is "
          << (settings.dt > critical ? "above the critical time step " : "far below the critical time step ")
          << critical << " s set by the " << limit;
      if (settings.dt <= critical)
        msg << " (below " << min_dt_fraction << " of it the run takes more than " << 1 / min_dt_fraction
            << " times the steps it needs)";
      msg << "; allowed range [" << lowest << ", " << critical
          << "] s. Use a dt in that range, or dt = 0 for dt_safety x critical.";
      throw std::invalid_argument(msg.str());
    }
    dt = settings.dt;
  } else {
    dt = settings.dt_safety * critical;
  }
  // An absorbing band damps at a rate gamma explicitly: a velocity kept by e^(-gamma dt) per
  // step needs gamma dt well below 1 (at 2 the damped update overshoots and grows).
  const auto& sp = settings.water.sponge;
  if (settings.water.enabled && sp.width > T(0) && sp.edges != 0u && sp.rate * dt > T(0.5)) {
    std::ostringstream msg;
    msg << "setting water.sponge.rate = " << sp.rate << " 1/s is too high for the time step " << dt
        << " s: allowed range [0, " << T(0.5) / dt << "] 1/s (rate x dt <= 0.5)";
    throw std::invalid_argument(msg.str());
  }
  // The viscous boundary's dashpots are explicit in the same way.
  const auto& vb = settings.boundary;
  const T vb_rate = vb.peak_rate();
  if (vb_rate * dt > T(0.5)) {
    std::ostringstream msg;
    msg << "setting boundary.rate_normal / rate_shear = " << vb_rate << " 1/s is too high for the time step " << dt
        << " s: allowed range [0, " << T(0.5) / dt << "] 1/s (rate x dt <= 0.5)";
    throw std::invalid_argument(msg.str());
  }
  return dt;
}

}  // namespace icedem::detail
