// SPDX-License-Identifier: MIT
// A ship at constant speed through broken ice (Voronoi floes as dilated polyhedra, at rest in
// still water): resistance against travelled distance and its mean over the steady window.
// usage: ship_broken_ice [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <filesystem>
#include <iostream>

#include "icedem/io/file.hpp"
#include "report.hpp"

using namespace icedem;
using Scenario = scenarios::ShipBrokenIce;

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& p = *parsed;
  auto sim = Scenario::build<examples::BrokenIce>(p);
  const auto s = Scenario::run(sim, p);
  io::write_file_atomically(std::filesystem::path(p.output_dir) / "summary.txt",
                            [&](std::ostream& os) { examples::print_ship_broken_summary(os, s, p); });
  examples::plot_ship_broken(p.output_dir, s);
  examples::print_ship_broken_summary(std::cout, s, p);
  std::cout << "outputs in " << p.output_dir << ": loads.csv, summary.txt, params.cfg, resistance.png"
            << (p.checkpoint_every > 0 || p.wall_limit > 0 ? ", checkpoint.bin" : "")
            << (p.frame_every > 0 ? ", vtk/*.pvd" : "") << '\n';
  if (s.stopped_at > 0) return 0;  // a part of a longer run: judged when it is complete
  return examples::ship_broken_ok(s) ? 0 : 1;
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
