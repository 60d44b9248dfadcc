// SPDX-License-Identifier: MIT
// Ship in broken ice over a list of speeds, each with a few floe fields (realizations): the
// steady mean resistance and vertical force of each run, and over all runs the power law a v^n
// and the laws a + b v^2 and a + c v by least squares (source paper sec. 3.2, Fig. 14: nearly square).
// usage: ship_broken_ice_study [--config=FILE] [key=value ...]   (--help lists every parameter)
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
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
  /// Floe fields per speed: realization k (0, 1, ...) has ship.seed + k, the same fields at
  /// every speed, so that each speed sees the same ice.
  int realizations = 2;
  /// Every run: the scenario's defaults (the same field and hull at each speed).
  Ship::Params ship;
  /// 1 = each run ends when the stem reaches the far edge (the steady window's end), 0 = at
  /// ship.t_end (0: 0.3 bow lengths later).
  int stop_at_window_end = 1;
  std::string output_dir = "out/ship_broken_study";

  template <class V>
  void describe(V& v) {
    v("speeds", speeds, "m/s", "ship speeds v, comma separated, each in (0, 20] m/s");
    v("realizations", realizations, "-", io::range(1, 64),
      "floe fields per speed (seeds ship.seed, ship.seed + 1, ...)");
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
  std::vector<int> realization;
  for (double v : vs)
    for (int k = 0; k < sp.realizations; ++k) {
      Ship::Params p = sp.ship;
      p.speed = v;
      p.seed = sp.ship.seed + std::uint64_t(k);
      char tag[64];
      std::snprintf(tag, sizeof tag, "v%g_seed%llu", v, static_cast<unsigned long long>(p.seed));
      p.output_dir = (std::filesystem::path(sp.output_dir) / tag).string();
      io::validate(p);
      if (sp.stop_at_window_end && p.t_end == 0) {
        Ship::check(p);  // the layout needs a valid hull
        p.t_end = Ship::time_of_travel(p, Ship::layout(p, Ship::hull_mesh(p)).steady_to) + p.sample_every;
      }
      Ship::check(p);
      cases.push_back(p);
      realization.push_back(k);
    }
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path dir = sp.output_dir;
  std::filesystem::create_directories(dir);
  // Rewritten whole after each case (io::write_text_file): a study stopped midway leaves the
  // table of the cases done, never half a row.
  std::string table =
      "speed_m_per_s,realization,seed,mean_N,sem_N,std_N,max_N,mean_Fz_N,samples,window_from_m,window_to_m,floes,"
      "wall_s\n";
  std::vector<double> speeds, means, lifts;
  std::string rows;  // the table printed at the end
  int bad = 0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const auto& p = cases[c];
    std::cout << "== v = " << p.speed << " m/s, seed " << p.seed << "\n";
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
    table += num(p.speed) + ',' + std::to_string(realization[c]) + ',' + std::to_string(p.seed) + ',' +
             num(s.resistance.mean) + ',' + num(s.mean_error) + ',' + num(s.resistance.std_dev) + ',' +
             num(s.resistance.max) + ',' + num(s.mean_fz) + ',' + std::to_string(s.steady_samples) + ',' +
             num(s.steady_from) + ',' + num(s.steady_to) + ',' + std::to_string(s.floes) + ',' + num(s.wall_s) + '\n';
    io::write_text_file(dir / "study.csv", table);
    char row[160];
    std::snprintf(row, sizeof row, "%-10g %6llu %12.4g %12.2g %12.4g %12.4g %10zu\n", p.speed,
                  static_cast<unsigned long long>(p.seed), s.resistance.mean, s.mean_error, s.resistance.std_dev,
                  s.mean_fz, s.steady_samples);
    rows += row;
  }
  std::printf("%-10s %6s %12s %12s %12s %12s %10s\n%s", "v [m/s]", "seed", "mean [N]", "sem [N]", "std [N]",
              "mean Fz [N]", "samples", rows.c_str());
  std::string fit_text;
  // The paper's Fig. 14 shows the mean loads in x and z: both are fitted, over every run (each
  // realization its own point), resistance first. The power law in log-log (its R^2 of the
  // logs); a + b v^2 and a + c v by least squares on the loads (R^2 of the loads themselves).
  std::vector<std::vector<double>> fit_rows;  // fit.csv: quantity, law, a, b, n, r2
  auto fit_lines = [&](const char* what, double quantity, const std::vector<double>& y) {
    std::string out;
    char b[320];
    if (std::any_of(y.begin(), y.end(), [](double v) { return !(v > 0); })) {
      out += std::string("no power law of the ") + what + ": a mean is not positive\n";
    } else {
      const auto f = analysis::power_law_fit(speeds, y);
      std::snprintf(b, sizeof b,
                    "%s = %.4g v^%.3f N (v in m/s; log-log least squares over %zu runs: exponent standard error "
                    "%.2g, r2 of the logs = %.3f)\n",
                    what, f.coefficient, f.exponent, speeds.size(), f.exponent_error, f.r2);
      out += b;
      fit_rows.push_back({quantity, 0, 0, f.coefficient, f.exponent, f.r2});
    }
    const auto q = analysis::offset_power_fit(speeds, y, 2), l = analysis::offset_power_fit(speeds, y, 1);
    std::snprintf(b, sizeof b,
                  "%s = a + b v^2 = %.4g + %.4g v^2 N (R^2 = %.4f); = a + c v = %.4g + %.4g v N (R^2 = %.4f); "
                  "least squares over %zu runs: %s\n",
                  what, q.offset, q.coefficient, q.r2, l.offset, l.coefficient, l.r2, speeds.size(),
                  q.r2 >= l.r2 ? "a + b v^2 fits no worse" : "a + c v fits better");
    out += b;
    fit_rows.push_back({quantity, 2, q.offset, q.coefficient, 2, q.r2});
    fit_rows.push_back({quantity, 1, l.offset, l.coefficient, 1, l.r2});
    return out;
  };
  // Two distinct speeds at least: a line through one speed's runs is undefined.
  const bool fits = std::any_of(speeds.begin(), speeds.end(), [&](double v) { return v != speeds.front(); });
  if (fits) {
    fit_text = fit_lines("mean resistance", 0, means);  // first: the rows of fit.csv in this order
    fit_text += fit_lines("mean vertical force", 1, lifts);
    io::write_text_file(dir / "fit.txt", fit_text);
    // fit.csv: one row per quantity (0 resistance, 1 vertical force) and law (0: a v^n, the
    // coefficient in b; 2: a + b v^2; 1: a + c v, c in b), with its R^2.
    io::CsvWriter::write_file(dir / "fit.csv", {"quantity", "law", "a_N", "b", "n", "r2"}, fit_rows);
    // The two offset laws of the resistance from v = 0 to 1.1 x the fastest run (fit_curves.csv)
    // drawn over each run's mean (study.csv), on linear axes: the intercepts a show.
    const auto q = analysis::offset_power_fit(speeds, means, 2), l = analysis::offset_power_fit(speeds, means, 1);
    const double v_max = 1.1 * *std::max_element(speeds.begin(), speeds.end());
    io::CsvWriter csv(dir / "fit_curves.csv", {"v", "quadratic_N", "linear_N"});
    for (int k = 0; k <= 50; ++k) {
      const double v = v_max * k / 50;
      csv.row({v, q.offset + q.coefficient * v * v, l.offset + l.coefficient * v});
    }
    csv.flush();
    io::plot_png(io::XyPlotSpec{
        .series = {{dir / "study.csv", "speed_m_per_s", "mean_N", "DEM, steady mean (each run)", io::PlotStyle::points},
                   {dir / "fit_curves.csv", "v", "quadratic_N", "a + b v^2", io::PlotStyle::lines},
                   {dir / "fit_curves.csv", "v", "linear_N", "a + c v", io::PlotStyle::lines}},
        .title = "steady mean resistance in broken ice against speed",
        .x_label = "ship speed v [m/s]",
        .y_label = "mean resistance [N]",
        .png = dir / "resistance_vs_speed.png"});
  } else {
    fit_text = "no fit: fewer than 2 distinct speeds among the runs with a positive mean resistance\n";
  }
  std::cout << fit_text << "study: " << cases.size() << " runs in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s; outputs in "
            << sp.output_dir
            << ": study.csv, fit.txt, fit.csv, fit_curves.csv, resistance_vs_speed.png, one folder per run\n";
  return bad ? 1 : 0;
} catch (const std::exception& e) {
  std::cerr << "error: " << e.what() << '\n';
  return 2;
}
