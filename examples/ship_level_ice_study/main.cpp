// SPDX-License-Identifier: MIT
// Ship in level ice over ice thicknesses x ship speeds: the steady mean resistance of each run
// beside Lindqvist (1989) and Riska et al. (1997) for the same hull and ice.
// usage: ship_level_ice_study [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "../bonded_ice_config.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/lists.hpp"
#include "icedem/io/params.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/scenarios/ship_level_ice.hpp"

using namespace icedem;
using Config = examples::BondedIce;
using Ship = scenarios::ShipLevelIce;

/// What the study sweeps and what every run shares.
struct StudyParams {
  std::string thicknesses = "0.11,0.15,0.2";  ///< ice thicknesses h, m, comma separated
  std::string speeds = "0.25,0.5,1.0";        ///< ship speeds v, m/s, comma separated
  /// Every run keeps the ice's D/h, at which its bonds were calibrated in the virtual
  /// laboratory: the sphere radius is ship.radius x h / ship.thickness.
  Ship::Params ship = defaults();
  std::string scale = "model";  ///< written into study.csv: "model" or "full"
  std::string output_dir = "out/ship_study";

  static Ship::Params defaults() {
    Ship::Params p;
    p.frame_every = 0;
    return p;
  }
  template <class V>
  void describe(V& v) {
    v("thicknesses", thicknesses, "m", "ice thicknesses h, comma separated, each in (0, 10] m");
    v("speeds", speeds, "m/s", "ship speeds v, comma separated, each in (0, 20] m/s");
    v.group("ship", ship);
    v("scale", scale, "", io::one_of({"model", "full"}), "the study's scale, for the table");
    v("output_dir", output_dir, "", "output folder (one subfolder h<h>_v<v> per run)");
  }
};

static std::string tag(double h, double v) {
  char b[64];
  std::snprintf(b, sizeof b, "h%g_v%g", h, v);
  return b;
}

int main(int argc, char** argv) try {
  const auto parsed = io::parse<StudyParams>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& sp = *parsed;
  const auto hs = io::parse_list(sp.thicknesses, "thicknesses", io::above(0.0).upto(10.0), "m");
  const auto vs = io::parse_list(sp.speeds, "speeds", io::above(0.0).upto(20.0), "m/s");
  // Every case is built (and so checked) before the first one runs: a bad combination is refused
  // before any work.
  std::vector<Ship::Params> cases;
  for (double h : hs)
    for (double v : vs) {
      Ship::Params p = sp.ship;
      p.radius = sp.ship.radius * h / sp.ship.thickness;
      p.thickness = h;
      p.speed = v;
      p.output_dir = (std::filesystem::path(sp.output_dir) / tag(h, v)).string();
      io::validate(p);
      Ship::check(p);
      cases.push_back(p);
    }
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path dir = sp.output_dir;
  std::filesystem::create_directories(dir);
  // study.csv by hand: its scale and backend columns are text, which CsvWriter does not write.
  // Rewritten whole after each case (io::write_text_file), so a study stopped or a disk filled
  // midway leaves the table of the cases done, never half a row.
  std::string table = "h_m,v_m_per_s,scale,spheres,dt_s,mean_N,std_N,lindqvist_N,riska_N,far_field_fraction,backend\n";
  auto num = [](double x) {
    char b[32];
    return std::string(b, std::to_chars(b, b + sizeof b, x).ptr);
  };
  std::vector<Ship::Summary> out;
  int bad = 0;
  for (const auto& p : cases) {
    std::cout << "== h = " << p.thickness << " m, v = " << p.speed << " m/s\n";
    auto sim = Ship::build<Config>(p);
    const auto s = Ship::run(sim, p);
    out.push_back(s);
    bad += !(s.broken > 0 && s.resistance.mean > 0);
    table += num(p.thickness) + ',' + num(p.speed) + ',' + sp.scale + ',' + std::to_string(s.spheres) + ',' +
             num(s.dt) + ',' + num(s.resistance.mean) + ',' + num(s.resistance.std_dev) + ',' + num(s.lindqvist) + ',' +
             num(s.riska) + ',' + num(s.far_field_fraction) + ',' + examples::backend_label() + '\n';
    io::write_text_file(dir / "study.csv", table);
  }
  // The same numbers by speed (one column set per thickness) and by thickness (per speed), for
  // the plots: DEM as points, the formulas as lines through the same cases.
  auto curves = [&](const std::string& name, bool by_speed) {
    const auto& xs = by_speed ? vs : hs;
    const auto& ks = by_speed ? hs : vs;
    std::vector<std::string> header{by_speed ? "v" : "h"};
    for (double k : ks)
      for (const char* what : {"dem", "lindqvist", "riska"}) {
        char b[64];
        std::snprintf(b, sizeof b, "%s_%s%g", what, by_speed ? "h" : "v", k);
        header.push_back(b);
      }
    io::CsvWriter csv(dir / name, header);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      std::vector<double> row{xs[i]};
      for (std::size_t j = 0; j < ks.size(); ++j) {
        const auto& s = out[by_speed ? j * vs.size() + i : i * vs.size() + j];
        row.insert(row.end(), {s.resistance.mean, s.lindqvist, s.riska});
      }
      csv.row(row);
    }
    csv.flush();
    io::XyPlotSpec plot{
        .title = by_speed ? "steady mean resistance against speed" : "steady mean resistance against thickness",
        .x_label = by_speed ? "ship speed v [m/s]" : "ice thickness h [m]",
        .y_label = "ice resistance [N]",
        .png = dir / (by_speed ? "resistance_vs_speed.png" : "resistance_vs_thickness.png")};
    for (std::size_t k = 1; k < header.size(); ++k)
      plot.series.push_back({dir / name, header[0], header[k], header[k],
                             header[k].rfind("dem", 0) == 0 ? io::PlotStyle::points : io::PlotStyle::lines});
    io::plot_png(plot);
  };
  curves("by_speed.csv", true);
  curves("by_thickness.csv", false);
  std::printf("%-8s %-8s %10s %10s %12s %10s %8s\n", "h [m]", "v [m/s]", "mean [N]", "std [N]", "Lindqvist [N]",
              "Riska [N]", "far");
  for (std::size_t k = 0; k < cases.size(); ++k)
    std::printf("%-8g %-8g %10.4g %10.4g %12.4g %10.4g %8.3f\n", cases[k].thickness, cases[k].speed,
                out[k].resistance.mean, out[k].resistance.std_dev, out[k].lindqvist, out[k].riska,
                out[k].far_field_fraction);
  std::cout << "study: " << cases.size() << " runs in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s; outputs in "
            << sp.output_dir << ": study.csv, by_speed.csv, by_thickness.csv, resistance_vs_speed.png, "
            << "resistance_vs_thickness.png, one folder per run\n";
  return bad ? 1 : 0;
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
