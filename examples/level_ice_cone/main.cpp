// SPDX-License-Identifier: MIT
// Level ice against a conical platform leg: load history, spectrum, design-code comparison.
// usage: level_ice_cone [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <filesystem>
#include <fstream>
#include <iostream>

#include "../bonded_ice_config.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Scenario = scenarios::LevelIceCone;

int main(int argc, char** argv) try {
  const auto params = io::parse<Scenario::Params>(argc, argv);
  auto sim = Scenario::build<Config>(params);
  const auto summary = Scenario::run(sim, params);
  std::cout << "outputs in " << params.output_dir << ": loads.csv, breaks.csv, psd.csv, loads.png, psd.png, summary.txt"
            << (params.frame_every > 0 ? ", vtk/*.pvd" : "")
            << (params.checkpoint_every > 0 || params.wall_limit > 0 ? ", checkpoint.bin" : "") << '\n';
  std::ofstream file(std::filesystem::path(params.output_dir) / "summary.txt");
  Scenario::print_summary(file, summary, params);
  return Scenario::print_summary(std::cout, summary, params);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
