// SPDX-License-Identifier: MIT
// Level ice on a cone over ice thicknesses x drift speeds: mean and maximum loads beside ISO 19906 and Ralston.
// usage: cone_parameter_study [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <iostream>

#include "../bonded_ice_config.hpp"
#include "study.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Study = examples::ConeParameterStudy;

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Study::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& params = *parsed;
  const auto outcome = Study::run<Config>(params, examples::backend_label());
  std::cout << "outputs in " << params.output_dir
            << ": study.csv, design_curves.csv, loads_vs_thickness.png, loads_vs_speed.png, one folder per run\n";
  return Study::print_summary(std::cout, outcome, params);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
