// SPDX-License-Identifier: MIT
// Three-point bending of a bonded-sphere ice beam: force-deflection curve, sigma_f and E.
// usage: three_point_bending [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <cmath>
#include <cstdio>
#include <iostream>
#include <ostream>

#include "../bonded_ice_config.hpp"
#include "icedem/scenarios/three_point_bending.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Scenario = scenarios::ThreePointBending;

/// Prints sigma_f, E and the checks; returns 0 for a physical run (positive modulus and
/// strength, the beam failed, kinetic energy at the top of the E window below 2 % of the
/// elastic energy: the steady motion of the beam alone gives 0.25 % at the default speed).
static int print_summary(std::ostream& os, const Scenario::Result& r, const Scenario::Params& p,
                         const scenarios::RateCheck& c) {
  char buf[1200];
  std::snprintf(buf, sizeof buf,
                "sigma_f = %.4g Pa (F_max = %.4g N, beam deflection %.4g m); at the first bond break %.4g Pa\n"
                "E = %.4g Pa from the beam deflection (fit %g-%g of F_max, %zu points, R^2 = %.5f)\n"
                "E_loader = %.4g Pa from the loader travel (R^2 = %.5f)\n"
                "broken bonds %zu of %zu, %.1f %% within the middle third, first at x = %.4g m\n"
                "quasi-static check: kinetic / elastic energy %.3g at the top of the E window (max %.3g in the "
                "window, %.3g up to the peak; the beam's steady motion v^2 m shape^2 / 2 is part of it)\n"
                "%zu spheres, %llu steps of %.3g s, run time %.2f s%s\n",
                r.flexural_strength, r.peak_force, r.deflection_at_peak, r.first_crack_strength, r.youngs_modulus,
                p.fit_low, p.fit_high, r.fit_points, r.fit_r2, r.youngs_modulus_loader, r.loader_r2, r.broken, r.bonds,
                100 * r.middle_third_fraction, r.first_break_x, r.window_top_kinetic_ratio, r.elastic_kinetic_ratio,
                r.max_kinetic_ratio, r.particles, static_cast<unsigned long long>(r.steps), r.dt, r.wall_s,
                r.failed ? "" : "\nwarning: the beam did not fail before max_travel");
  os << buf;
  if (c.done) {
    std::snprintf(buf, sizeof buf, "at half the loading rate: sigma_f = %.4g Pa (%+.2f %%), E = %.4g Pa (%+.2f %%)\n",
                  c.strength, 100 * c.strength_change, c.modulus, 100 * c.modulus_change);
    os << buf;
  }
  const bool ok = (!c.done || std::abs(c.strength_change) < 0.05) && r.youngs_modulus > 0 && r.flexural_strength > 0 &&
                  r.failed && r.window_top_kinetic_ratio < 0.02;
  return ok ? 0 : 1;
}

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& params = *parsed;
  auto sim = Scenario::build<Config>(params);
  const auto result = Scenario::run(sim, params);
  const auto check = Scenario::rate_check<Config>(params, result);
  std::cout << "outputs in " << params.output_dir << ": force_deflection.csv, breaks.csv, force_deflection.png\n";
  return print_summary(std::cout, result, params, check);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
