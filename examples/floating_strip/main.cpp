// SPDX-License-Identifier: MIT
// A floating strip of bonded ice against beam-on-elastic-foundation theory (Hetenyi): static
// point load, end load to failure, first flexural mode against the flexural-gravity dispersion.
// usage: floating_strip [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <iostream>

#include "../bonded_ice_config.hpp"
#include "icedem/scenarios/floating_strip.hpp"

using namespace icedem;
using Strip = scenarios::FloatingStrip;

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Strip::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& p = *parsed;
  auto built = Strip::build<examples::BondedIce>(p);
  const auto r = Strip::run(built, p);
  if (p.mode == "static")
    std::cout << "deflection under the load " << r.w_load << " m (Hetenyi " << r.w_load_reference << " m, "
              << 100 * (r.w_load / r.w_load_reference - 1) << " %); first zero " << r.zero_crossing
              << " m from the load (" << r.zero_crossing_reference << " m)\n";
  else if (p.mode == "failure")
    std::cout << "first tensile break at P = " << r.failure_load
              << " N (sigma_f b h^2 lambda / (6 x 0.3224) = " << r.failure_load_reference << " N), "
              << r.failure_distance << " m from the end (pi / (4 lambda) = " << r.failure_distance_reference
              << " m); capacity " << r.capacity << " N\n";
  else
    std::cout << "first mode " << r.frequency << " rad/s (beam on foundation " << r.frequency_reference
              << " rad/s); phase speed " << r.phase_speed << " m/s (deep-water dispersion " << r.phase_speed_squire
              << " m/s)\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
