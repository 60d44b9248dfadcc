// SPDX-License-Identifier: MIT
// Ship in broken ice over a list of speeds: the steady mean resistance of each run and the
// power law mean = a v^n fitted to them (source paper sec. 3.2, Fig. 14: nearly square).
// usage: ship_broken_ice_study [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "../ship_broken_ice/report.hpp"
#include "icedem/analysis/fit.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/lists.hpp"
#include "icedem/io/params.hpp"

using namespace icedem;
using Ship = scenarios::ShipBrokenIce;

/// What the study sweeps and what every run shares.
struct StudyParams {
  std::string speeds = "0.3,0.4,0.5,0.7";  ///< ship speeds v, m/s, comma separated
  /// Every run: the scenario's defaults (the same floes, field and hull at each speed).
  Ship::Params ship;
  /// 1 = each run ends when the stem reaches the far edge (the steady window's end), 0 = at
  /// ship.t_end (0: 0.3 bow lengths later).
  int stop_at_window_end = 1;
  std::string output_dir = "out/ship_broken_study";

  template <class V>
  void describe(V& v) {
    v("speeds", speeds, "m/s", "ship speeds v, comma separated, each in (0, 20] m/s");
    v.group("ship", ship);
    v("stop_at_window_end", stop_at_window_end, "-", io::range(0, 1),
      "1 = each run ends at the steady window's end (the stem at the far edge)");
    v("output_dir", output_dir, "", "output folder (one subfolder v<v> per run)");
  }
};

static std::string num(double x) {
  char b[32];
  return std::string(b, std::to_chars(b, b + sizeof b, x).ptr);
}

int main(int argc, char** argv) try {
  const auto parsed = io::parse<StudyParams>(argc, argv);
  if (!parsed) return 0;  // --help was asked for and printed
  const auto& sp = *parsed;
  const auto vs = io::parse_list(sp.speeds, "speeds", io::above(0.0).upto(20.0), "m/s");
  // Every case is checked before the first one runs: a bad combination is refused before any work.
  std::vector<Ship::Params> cases;
  for (double v : vs) {
    Ship::Params p = sp.ship;
    p.speed = v;
    char tag[32];
    std::snprintf(tag, sizeof tag, "v%g", v);
    p.output_dir = (std::filesystem::path(sp.output_dir) / tag).string();
    io::validate(p);
    if (sp.stop_at_window_end && p.t_end == 0) {
      Ship::check(p);  // the layout needs a valid hull
      p.t_end = Ship::time_of_travel(p, Ship::layout(p, Ship::hull_mesh(p)).steady_to) + p.sample_every;
    }
    Ship::check(p);
    cases.push_back(p);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path dir = sp.output_dir;
  std::filesystem::create_directories(dir);
  // Rewritten whole after each case (io::write_text_file): a study stopped midway leaves the
  // table of the cases done, never half a row.
  std::string table =
      "speed_m_per_s,mean_N,sem_N,std_N,max_N,mean_Fz_N,samples,window_from_m,window_to_m,floes,wall_s\n";
  std::vector<double> speeds, means, lifts;
  std::string rows;  // the table printed at the end
  int bad = 0;
  for (const auto& p : cases) {
    std::cout << "== v = " << p.speed << " m/s\n";
    auto sim = Ship::build<examples::BrokenIce>(p);
    const auto s = Ship::run(sim, p);
    io::write_file_atomically(std::filesystem::path(p.output_dir) / "summary.txt",
                              [&](std::ostream& os) { examples::print_ship_broken_summary(os, s, p); });
    examples::plot_ship_broken(p.output_dir, s);
    examples::print_ship_broken_summary(std::cout, s, p);
    const bool ok = examples::ship_broken_ok(s);
    bad += !ok;
    if (ok) {
      speeds.push_back(p.speed);
      means.push_back(s.resistance.mean);
      lifts.push_back(s.mean_fz);
    }
    table += num(p.speed) + ',' + num(s.resistance.mean) + ',' + num(s.mean_error) + ',' + num(s.resistance.std_dev) +
             ',' + num(s.resistance.max) + ',' + num(s.mean_fz) + ',' + std::to_string(s.steady_samples) + ',' +
             num(s.steady_from) + ',' + num(s.steady_to) + ',' + std::to_string(s.floes) + ',' + num(s.wall_s) + '\n';
    io::write_text_file(dir / "study.csv", table);
    char row[128];
    std::snprintf(row, sizeof row, "%-10g %12.4g %12.2g %12.4g %12.4g %10zu\n", p.speed, s.resistance.mean,
                  s.mean_error, s.resistance.std_dev, s.mean_fz, s.steady_samples);
    rows += row;
  }
  std::printf("%-10s %12s %12s %12s %12s %10s\n%s", "v [m/s]", "mean [N]", "sem [N]", "std [N]", "mean Fz [N]",
              "samples", rows.c_str());
  std::string fit_text;
  // The paper's Fig. 14 shows the mean loads in x and z: both are fitted, resistance first.
  auto fit_line = [&](const char* what, const std::vector<double>& y) {
    if (std::any_of(y.begin(), y.end(), [](double v) { return !(v > 0); }))
      return std::string("no fit of the ") + what + ": a mean is not positive\n";
    const auto f = analysis::power_law_fit(speeds, y);
    char b[256];
    std::snprintf(b, sizeof b,
                  "%s = %.4g v^%.3f N (v in m/s; log-log least squares over %zu speeds: exponent standard error "
                  "%.2g, r2 = %.3f)\n",
                  what, f.coefficient, f.exponent, speeds.size(), f.exponent_error, f.r2);
    return std::string(b);
  };
  if (speeds.size() >= 2) {
    const auto f = analysis::power_law_fit(speeds, means);
    fit_text = fit_line("mean resistance", means) + fit_line("mean vertical force", lifts);
    io::write_text_file(dir / "fit.txt", fit_text);
    // The means and the fitted law at the same speeds, on log-log axes (the law a straight line).
    io::CsvWriter csv(dir / "fit.csv", {"v", "mean_N", "fit_N"});
    for (std::size_t k = 0; k < speeds.size(); ++k)
      csv.row({speeds[k], means[k], f.coefficient * std::pow(speeds[k], f.exponent)});
    csv.flush();
    io::plot_png(io::XyPlotSpec{.series = {{dir / "fit.csv", "v", "mean_N", "DEM, steady mean", io::PlotStyle::points},
                                           {dir / "fit.csv", "v", "fit_N", "a v^n", io::PlotStyle::lines}},
                                .title = "steady mean resistance in broken ice against speed",
                                .x_label = "ship speed v [m/s]",
                                .y_label = "mean resistance [N]",
                                .png = dir / "resistance_vs_speed.png",
                                .log_x = true,
                                .log_y = true});
  } else {
    fit_text = "no fit: fewer than 2 runs with a positive mean resistance\n";
  }
  std::cout << fit_text << "study: " << cases.size() << " runs in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s; outputs in "
            << sp.output_dir << ": study.csv, fit.txt, fit.csv, resistance_vs_speed.png, one folder per run\n";
  return bad ? 1 : 0;
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
