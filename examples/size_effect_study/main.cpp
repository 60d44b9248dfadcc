// SPDX-License-Identifier: MIT
// Particle-size study of the source paper (Table 1, Figs. 3-5): E, sigma_c, sigma_f against D/L.
// usage: size_effect_study [--config=FILE] [key=value ...]   (--quick: CI subset; --help lists all)
#include <iostream>
#include <string>
#include "../bonded_ice_config.hpp"
#include "study.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Study = examples::SizeEffectStudy;

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Study::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& params = *parsed;
  const auto outcome = Study::run<Config>(params, examples::backend_label());
  return Study::print_summary(std::cout, outcome, params);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
