// SPDX-License-Identifier: MIT
// Three-point bending of a bonded-sphere ice beam: force-deflection curve, sigma_f and E.
// usage: three_point_bending [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <iostream>

#include "../bonded_ice_config.hpp"
#include "icedem/scenarios/three_point_bending.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Scenario = scenarios::ThreePointBending;

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& params = *parsed;
  auto sim = Scenario::build<Config>(params);
  const auto result = Scenario::run(sim, params);
  const auto check = Scenario::rate_check<Config>(params, result);
  std::cout << "outputs in " << params.output_dir << ": force_deflection.csv, breaks.csv, force_deflection.png\n";
  return Scenario::print_summary(std::cout, result, params, check);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
