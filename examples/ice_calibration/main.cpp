// SPDX-License-Identifier: MIT
// Calibrates bond modulus and strengths to target E, sigma_c, sigma_f at a given D/L.
// usage: ice_calibration [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <iostream>

#include "../bonded_ice_config.hpp"
#include "calibration.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Scenario = examples::Calibration;

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& params = *parsed;
  const auto result = Scenario::run<Config>(params);
  return Scenario::print_summary(std::cout, result, params);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
