// SPDX-License-Identifier: MIT
// What the ship-in-broken-ice programs share: their policy bundle and the run's summary lines.
#pragma once

#include <cstdio>
#include <filesystem>
#include <ostream>

#include "../bonded_ice_config.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/scenarios/ship_broken_ice.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"

namespace icedem::examples {

/// The bundle of broken_ice_cone: dilated polyhedra, linear spring-dashpot contacts, no bonds,
/// rigid-body Verlet; the backend of the other examples (OpenMP where built, else Serial).
using BrokenIce = Policies<shapes::DilatedPolyhedron<double>, contact::LinearSpringDashpot<double>,
                           bonds::NoBond<double>, integrators::RigidBodyVerlet, Backend>;

/// The summary's lines: the steady window and its resistance, the field, the run.
inline void print_ship_broken_summary(std::ostream& os, const scenarios::ShipBrokenIce::Summary& s,
                                      const scenarios::ShipBrokenIce::Params& p) {
  char b[2048];
  std::snprintf(
      b, sizeof b,
      "steady window %.3f-%.3f m of travel, t = %.3f-%.3f s (%zu samples; from the whole bow in the "
      "ice to the stem at the far edge): mean resistance %.4g N (standard error %.2g N by 8 batch means), std "
      "%.4g N, max %.4g N; mean vertical force %.4g N\n"
      "%zu floes, concentration %.3g, ice mass per area %.4g kg/m^2 (rho_i h C = %.4g), h = %.3g m, "
      "floe size %.3g m; speed %.3g m/s\n"
      "first load at t = %.4g s (travel %.4g m)\n"
      "dt = %.3g s, %llu steps; wall time %.1f s for %.3f s simulated\n",
      s.steady_from, s.steady_to, s.window_t0, s.window_t1, s.steady_samples, s.resistance.mean, s.mean_error,
      s.resistance.std_dev, s.resistance.max, s.mean_fz, s.floes, s.concentration, s.mass_per_area,
      p.ice_density * p.thickness * p.concentration, p.thickness, p.floe_size, p.speed, s.first_contact,
      s.first_contact_travel, s.dt, static_cast<unsigned long long>(s.steps), s.wall_s, s.simulated_s);
  os << b;
  if (s.stopped_at > 0)
    os << "stopped by wall_limit at t = " << s.stopped_at
       << " s; checkpoint saved, resume=1 (same parameters, same output_dir) continues\n";
}

/// resistance.png beside loads.csv: resistance and vertical force against travel, the steady
/// window shaded (a missing gnuplot only prints a line: io::plot_png).
inline void plot_ship_broken(const std::filesystem::path& dir, const scenarios::ShipBrokenIce::Summary& s) {
  io::plot_png(io::PlotSpec{.csv = dir / "loads.csv",
                            .x = "distance",
                            .y = {"resistance", "Fz"},
                            .titles = {"resistance -Fx", "vertical force Fz"},
                            .title = "broken ice load on the hull against travelled distance",
                            .x_label = "distance travelled [m]",
                            .y_label = "ice force on the hull [N]",
                            .png = dir / "resistance.png",
                            .bands = {{s.steady_from, s.steady_to, "steady window"}}});
}

/// A physical run: the hull met the floes and they resisted it on average over the window.
inline bool ship_broken_ok(const scenarios::ShipBrokenIce::Summary& s) {
  return s.first_contact >= 0 && s.steady_samples >= scenarios::ShipBrokenIce::min_window_samples &&
         s.resistance.mean > 0;
}

}  // namespace icedem::examples
