// SPDX-License-Identifier: MIT
// Uniaxial compression of a bonded-sphere ice specimen: stress-strain curve, E and sigma_c.
// usage: uniaxial_compression [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <cmath>
#include <cstdio>
#include <iostream>
#include <ostream>

#include "../bonded_ice_config.hpp"
#include "icedem/scenarios/uniaxial_compression.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Scenario = scenarios::UniaxialCompression;

/// Prints E, sigma_c and the quasi-static check; returns 0 for a physical run (a positive
/// modulus and peak, the specimen failed, kinetic energy below 1 % of the elastic energy).
static int print_summary(std::ostream& os, const Scenario::Result& r, const Scenario::Params& p,
                         const scenarios::RateCheck& c) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "E = %.4g Pa from the platen approach (fit %g-%g of peak stress, %zu points, R^2 = %.5f)\n"
                "E_gauge = %.4g Pa from the gauge strain between H0/4 and 3H0/4 (R^2 = %.5f)\n"
                "sigma_c = %.4g Pa at strain %.4g; broken bonds %zu of %zu\n"
                "quasi-static check: kinetic / elastic energy max %.3g in the E window, %.3g from the window to "
                "the peak (bond breaks), %.3g at the peak\n"
                "%zu spheres, %llu steps of %.3g s, run time %.2f s%s\n",
                r.youngs_modulus, p.fit_low, p.fit_high, r.fit_points, r.fit_r2, r.youngs_modulus_gauge, r.gauge_r2,
                r.strength, r.strain_at_peak, r.broken, r.bonds, r.elastic_kinetic_ratio, r.max_kinetic_ratio,
                r.kinetic_ratio_at_peak, r.particles, static_cast<unsigned long long>(r.steps), r.dt, r.wall_s,
                r.failed ? "" : "\nwarning: the specimen did not fail before max_strain");
  os << buf;
  if (c.done) {
    std::snprintf(buf, sizeof buf, "at half the loading rate: sigma_c = %.4g Pa (%+.2f %%), E = %.4g Pa (%+.2f %%)\n",
                  c.strength, 100 * c.strength_change, c.modulus, 100 * c.modulus_change);
    os << buf;
  }
  const bool ok = (!c.done || std::abs(c.strength_change) < 0.05) && r.youngs_modulus > 0 && r.strength > 0 &&
                  r.failed && r.elastic_kinetic_ratio < 0.01;
  return ok ? 0 : 1;
}

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& params = *parsed;
  auto sim = Scenario::build<Config>(params);
  const auto result = Scenario::run(sim, params);
  const auto check = Scenario::rate_check<Config>(params, result);
  std::cout << "outputs in " << params.output_dir << ": stress_strain.csv, stress_strain.png\n";
  return print_summary(std::cout, result, params, check);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
