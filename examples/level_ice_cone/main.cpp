// SPDX-License-Identifier: MIT
// Level ice against a conical platform leg: load history, spectrum, design-code comparison.
// usage: level_ice_cone [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <filesystem>
#include <iostream>

#include "../bonded_ice_config.hpp"
#include "icedem/analysis/design_codes.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"
#include "summary.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Scenario = scenarios::LevelIceCone;

/// loads.png (the ice load in the drift direction and vertically against time) and psd.png (the
/// spectrum on log axes over the band that matters, the v / (K h) band marked) from the CSVs.
static void plot(const std::filesystem::path& dir, const Scenario::Params& p) {
  namespace fs = std::filesystem;
  io::plot_png(io::PlotSpec{.csv = dir / "loads.csv",
                            .x = "t",
                            .y = {"Fx", "Fz"},
                            .titles = {"Fx (drift direction)", "Fz (vertical)"},
                            .title = "ice load on the cone",
                            .x_label = "time [s]",
                            .y_label = "ice load on the cone [N]",
                            .png = dir / "loads.png"});
  if (fs::exists(dir / "psd.csv")) {
    // Log frequency over the band that matters, about 0.05-50 Hz at full scale: an eighth of
    // the breaking band's lower end to 80 times its upper end.
    const double f_lo = analysis::breaking_frequency(p.drift_speed, p.thickness, 7.0),
                 f_hi = analysis::breaking_frequency(p.drift_speed, p.thickness, 4.0);
    io::plot_png(io::PlotSpec{.csv = dir / "psd.csv",
                              .x = "f",
                              .y = {"psd"},
                              .titles = {"Welch PSD of Fx"},
                              .title = "power spectral density of the horizontal load",
                              .x_label = "frequency [Hz]",
                              .y_label = "PSD [N^2/Hz]",
                              .png = dir / "psd.png",
                              .log_x = true,
                              .log_y = true,
                              .bands = {{f_lo, f_hi, "v / (K h), K = 4-7"}},
                              .x_min = f_lo / 8,
                              .x_max = f_hi * 80});
  }
}

int main(int argc, char** argv) try {
  const auto parsed = io::parse<Scenario::Params>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& params = *parsed;
  auto sim = Scenario::build<Config>(params);
  const auto summary = Scenario::run(sim, params);
  plot(params.output_dir, params);
  std::cout << "outputs in " << params.output_dir << ": loads.csv, breaks.csv, psd.csv, loads.png, psd.png, summary.txt"
            << (params.frame_every > 0 ? ", vtk/*.pvd" : "")
            << (params.checkpoint_every > 0 || params.wall_limit > 0 ? ", checkpoint.bin" : "") << '\n';
  io::write_file_atomically(std::filesystem::path(params.output_dir) / "summary.txt",
                            [&](std::ostream& os) { examples::cone::print_summary(os, summary, params); });
  return examples::cone::print_summary(std::cout, summary, params);
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
