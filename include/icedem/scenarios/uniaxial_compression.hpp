// SPDX-License-Identifier: MIT
// Virtual uniaxial compression test of a bonded-sphere ice specimen between two rigid platens.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "icedem/engine/run.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/geometry/generators.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/params.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/probes/basic.hpp"
#include "icedem/scenarios/specimen.hpp"

namespace icedem::scenarios {

/// Uniaxial compression (source paper sec. 2.1, Table 1): a prism a x a x H of bonded spheres
/// (H along z) between two rigid square platens that approach each other at a constant
/// nominal strain rate. Stress = mean of the two platen forces / a^2, strain = platen approach
/// / H0 with H0 the platen gap at the start (the specimen's own height, within a layer of H);
/// E is the slope of the pre-peak window fit_low-fit_high of the peak stress, sigma_c the peak.
/// A second modulus, E_gauge, uses the strain between two slabs of spheres at H0/4 and 3H0/4
/// (an extensometer on the specimen, as in laboratory practice): it leaves out the Hertzian
/// compliance of the sphere-platen contacts, which makes the platen stress-strain curve
/// concave at small strain and E depend on the window's stress level.
/// Quasi-static loading: Cundall local damping, a low strain rate, and the ratio of kinetic to
/// elastic energy reported. Gravity and water are off.
struct UniaxialCompression {
  /// Every parameter with default, unit and range. Defaults: the paper's smallest specimen at
  /// D/L = 0.1.
  struct Params {
    double side = 0.07;       ///< a, m
    double height = 0.175;    ///< H, m
    double diameter = 0.007;  ///< sphere diameter D (mean for a random packing), m
    PackingParams packing{};
    BondedIceParams ice{};
    double platen_friction = 0.1;  ///< ice-steel friction (REFERENCE.md: 0.1-0.15), -
    double strain_rate = 0.5;      ///< nominal strain rate, 1/s (quasi-static: see docs/ice-laboratory.md)
    double local_damping = 0.7;    ///< Cundall local damping (Potyondy & Cundall 2004 use 0.7), -
    double dt = 0.0;               ///< s; 0 = dt_safety x critical
    // 0.35 of the power-iteration critical step is the step the laboratory was validated with
    // (0.5 of the earlier, 1.48x smaller Gershgorin bound); at 0.5 the rate-halving check of the
    // smallest prism moves sigma_c by 5.6 %, above the 5 % quasi-static criterion.
    double dt_safety = 0.35;      ///< fraction of the critical step, -
    double max_strain = 0.05;     ///< stop at this strain, -
    double stop_fraction = 0.6;   ///< stop once the stress has fallen below this fraction of the peak, -
    double sample_strain = 1e-5;  ///< sampling interval in strain, -
    double fit_low = 0.1;         ///< E window: lower end, fraction of the peak stress
    double fit_high = 0.4;        ///< E window: upper end, fraction of the peak stress
    std::string output_dir = "out/uniaxial_compression";
    bool rate_check = true;   ///< rerun at half the rate and report the change (doubles the cost)
    bool write_files = true;  ///< write stress_strain.csv, params.cfg and the plot

    template <class V>
    void describe(V& v) {
      v("side", side, "m", io::above(0.0).upto(100.0), "specimen side a");
      v("height", height, "m", io::above(0.0).upto(100.0), "specimen height H (loading axis)");
      v("diameter", diameter, "m", io::above(0.0), "sphere diameter D");
      v.group("packing", packing);
      v.group("ice", ice);
      v("platen_friction", platen_friction, "-", io::at_least(0.0), "ice-platen friction");
      v("strain_rate", strain_rate, "1/s", io::above(0.0).upto(1e3), "nominal strain rate");
      v("local_damping", local_damping, "-", io::at_least(0.0).below(1.0), "Cundall local damping");
      v("dt", dt, "s", io::at_least(0.0), "time step (0 = automatic)");
      v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
      v("max_strain", max_strain, "-", io::above(0.0).upto(0.5), "largest strain");
      v("stop_fraction", stop_fraction, "-", io::above(0.0).below(1.0), "stop below this fraction of the peak");
      v("sample_strain", sample_strain, "-", io::above(0.0), "sampling interval in strain");
      v("fit_low", fit_low, "-", io::at_least(0.0).below(1.0), "E window lower end / peak stress");
      v("fit_high", fit_high, "-", io::above(0.0).upto(1.0), "E window upper end / peak stress");
      v("output_dir", output_dir, "", "output folder");
      v("rate_check", rate_check, "", "rerun at half the loading rate (quasi-static check)");
      v("write_files", write_files, "", "write CSV, config and plot");
    }
  };

  /// Checks that no single range can express; refused before any work starts.
  static void check(const Params& p) {
    if (p.fit_low >= p.fit_high)
      io::refuse("fit_low = ", std::to_string(p.fit_low), " must be below fit_high = ", std::to_string(p.fit_high));
    if (p.diameter > std::min(p.side, p.height) / 2)
      io::refuse("diameter = ", std::to_string(p.diameter),
                 " m leaves fewer than 2 spheres across the specimen; allowed "
                 "range (0, min(side, height) / 2]");
  }

  /// The specimen's spheres (without building a simulation): counts and solid fraction.
  static Specimen specimen(const Params& p) {
    check_specimen_memory({p.side, p.side, p.height}, p.diameter, p.packing);  // before a sphere is placed
    return make_specimen({-p.side / 2, -p.side / 2, 0}, {p.side, p.side, p.height}, p.diameter, p.packing);
  }

  /// Builds the specimen, its bonds and the two platens (wall 0 bottom, wall 1 top).
  template <class Config>
  static Simulation<Config> build(const Params& p) {
    io::validate(p);
    check(p);
    using T = typename Config::scalar;
    Settings<T> s;
    s.dt = T(p.dt);
    s.dt_safety = T(p.dt_safety);
    s.gravity = {};
    s.local_damping = T(p.local_damping);
    Simulation<Config> sim(s);
    const unsigned m_ice = sim.add_material(p.ice.material());
    const unsigned m_steel = sim.add_material(contact::steel());
    sim.set_pair(m_ice, m_steel, p.platen_friction, p.ice.restitution);
    const Specimen sp = specimen(p);
    const auto [lo, hi] = sp.extent();
    const double h0 = hi.z - lo.z;
    const double v = p.strain_rate * h0 / 2;  // each platen moves at half the approach speed
    // Start in the affine velocity field of the loading: +v at the bottom, -v at the top.
    const double zmid = 0.5 * (lo.z + hi.z);
    add_specimen(sim, sp, m_ice, p.ice, p.packing.bond_tolerance, [&](const math::Vec3<double>& x) {
      return math::Vec3<double>{0, 0, -p.strain_rate * (x.z - zmid)};
    });
    const double plate = 3 * p.side;  // room for lateral expansion and debris
    auto bottom = geometry::rectangle_plane({0, 0, lo.z}, {0, 0, 1}, plate, plate);
    bottom.name = "bottom_platen";
    auto top = geometry::rectangle_plane({0, 0, hi.z}, {0, 0, -1}, plate, plate);
    top.name = "top_platen";
    sim.add_wall(bottom, m_steel, WallMotion<T>{{0, 0, T(v)}, {}, {0, 0, T(lo.z)}});
    sim.add_wall(top, m_steel, WallMotion<T>{{0, 0, T(-v)}, {}, {0, 0, T(hi.z)}});
    sim.initialize();
    return sim;
  }

  /// Results of one test, SI.
  struct Result {
    double youngs_modulus = 0;  ///< E from the platen approach, Pa
    double fit_r2 = 0;          ///< R^2 of the E window
    std::size_t fit_points = 0;
    double youngs_modulus_gauge = 0;   ///< E from the gauge strain, same stress window, Pa
    double gauge_r2 = 0;               ///< R^2 of the gauge fit
    double elastic_kinetic_ratio = 0;  ///< max kinetic / elastic energy inside the E window (before breakage), -
    double strength = 0;               ///< sigma_c, Pa
    double strain_at_peak = 0;         ///< -
    double max_kinetic_ratio = 0;      ///< max over samples up to the peak of kinetic / elastic energy, -
    double kinetic_ratio_at_peak = 0;  ///< -
    double gauge_height = 0;           ///< H0, m
    double packed_area = 0;            ///< cross-section of the spheres' extent (x by y), m^2; a^2 nominal
    std::size_t particles = 0, bonds = 0, broken = 0;
    std::uint64_t steps = 0;
    double dt = 0;        ///< s
    double wall_s = 0;    ///< run time, s
    bool failed = false;  ///< the stress fell below stop_fraction of the peak
  };

  /// Loads the specimen until it has failed (stress below stop_fraction x peak) or reached
  /// max_strain; writes stress_strain.csv into output_dir.
  template <class Sim>
  static Result run(Sim& sim, const Params& p, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    const auto t0 = std::chrono::steady_clock::now();
    const auto state = sim.state();
    math::Vec3<double> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (std::size_t k = 0; k < state.x.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], double(state.x[k][c] - state.radius[k]));
        hi[c] = std::max(hi[c], double(state.x[k][c] + state.radius[k]));
      }
    const double zlo = lo.z;
    Result out;
    out.gauge_height = hi.z - lo.z;
    out.packed_area = (hi.x - lo.x) * (hi.y - lo.y);
    // Gauge slabs: the spheres whose centres lie within D/2 of H0/4 and 3 H0/4.
    std::vector<Index> lower, upper;
    for (Index k = 0; k < Index(state.x.size()); ++k) {
      const double z = double(state.x[k].z) - zlo;
      if (std::abs(z - 0.25 * out.gauge_height) < 0.5 * p.diameter) lower.push_back(k);
      if (std::abs(z - 0.75 * out.gauge_height) < 0.5 * p.diameter) upper.push_back(k);
    }
    auto mean_z = [&sim](const std::vector<Index>& ids) {
      double m = 0;
      for (Index k : ids) m += double(sim.position(k).z);
      return m / double(ids.size());
    };
    const double gauge0 = mean_z(upper) - mean_z(lower);
    out.particles = sim.size();
    out.bonds = sim.bond_count();
    out.dt = double(sim.dt());
    const double area = p.side * p.side;
    const double rate = p.strain_rate;
    const auto sample_steps = std::max<std::uint64_t>(1, std::llround(p.sample_strain / (rate * out.dt)));
    const auto max_steps = static_cast<std::uint64_t>(std::ceil(p.max_strain / (rate * out.dt)));
    log << "uniaxial compression " << p.side << " x " << p.side << " x " << p.height << " m, D = " << p.diameter
        << " m (D/L = " << p.diameter / p.side << "), " << p.packing.packing << ": " << out.particles << " spheres, "
        << out.bonds << " bonds; dt = " << out.dt << " s (critical " << sim.critical_time_step() << " s, "
        << sim.time_step_limit() << "); strain rate " << rate << " 1/s\n";
    std::vector<double> strain, stress, ratio, gauge;
    std::vector<std::array<double, 8>> rows;
    double peak = 0;
    // Sampled every sample_steps steps (the test is paced in strain), stopped once the
    // load has fallen below stop_fraction of its peak after bonds broke.
    probes::EverySteps sampler{
        sample_steps, [&](Sim&, const RunClock&) {
          const double eps = rate * double(sim.time());
          const auto fb = sim.wall_load(0).force, ft = sim.wall_load(1).force;
          // The elements push the bottom platen down (-z) and the top one up (+z).
          const double sig = 0.5 * (double(ft.z) - double(fb.z)) / area;
          const auto e = sim.energies();
          const double kin = double(e.kinetic_translation + e.kinetic_rotation), ela = double(e.bond + e.contact);
          const double eg = 1 - (mean_z(upper) - mean_z(lower)) / gauge0;
          strain.push_back(eps);
          stress.push_back(sig);
          gauge.push_back(eg);
          ratio.push_back(ela > 0 ? kin / ela : 0);
          rows.push_back({eps, sig, eg, -double(fb.z), double(ft.z), kin, ela, double(sim.broken_bond_count())});
          peak = std::max(peak, sig);
          if (peak > 0 && sig < p.stop_fraction * peak && sim.broken_bond_count() > 0) {
            out.failed = true;
            return Verdict::stop;
          }
          return Verdict::go_on;
        }};
    run_to_step(sim, max_steps, sampler);
    out.steps = sim.step_count();
    out.broken = sim.broken_bond_count();
    const fs::path dir = p.output_dir;
    if (p.write_files) {
      fs::create_directories(dir);
      io::write_file_atomically(dir / "params.cfg", [&](std::ostream& os) { io::write_config(os, p); });
      io::CsvWriter csv(dir / "stress_strain.csv", {"strain", "stress", "gauge_strain", "F_bottom", "F_top",
                                                    "kinetic_energy", "elastic_energy", "broken_bonds"});
      for (const auto& r : rows) csv.row({r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7]});
    }
    const ElasticFit fit = fit_rising_part(strain, stress, p.fit_low, p.fit_high);
    out.youngs_modulus = fit.slope;
    out.fit_r2 = fit.r2;
    out.fit_points = fit.points;
    out.strength = fit.peak;
    out.strain_at_peak = strain[fit.peak_index];
    out.kinetic_ratio_at_peak = ratio[fit.peak_index];
    // The first samples carry the start-up transient of the platens' sudden motion: skip the
    // samples below the fit window, where the elastic energy is still tiny.
    for (std::size_t k = 0; k <= fit.peak_index; ++k) {
      if (stress[k] < p.fit_low * fit.peak) continue;
      out.max_kinetic_ratio = std::max(out.max_kinetic_ratio, ratio[k]);
      if (stress[k] <= p.fit_high * fit.peak) out.elastic_kinetic_ratio = std::max(out.elastic_kinetic_ratio, ratio[k]);
    }
    const ElasticFit gfit = fit_rising_part(gauge, stress, p.fit_low, p.fit_high);
    out.youngs_modulus_gauge = gfit.slope;
    out.gauge_r2 = gfit.r2;
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (p.write_files) {
      {
        io::CsvWriter line(dir / "elastic_fit.csv", {"strain", "stress"});
        line.row({-fit.intercept / fit.slope, 0.0});
        line.row({(fit.peak - fit.intercept) / fit.slope, fit.peak});
      }
      io::plot_png(io::XyPlotSpec{
          .series = {{dir / "stress_strain.csv", "strain", "stress", "platen strain", io::PlotStyle::lines},
                     {dir / "stress_strain.csv", "gauge_strain", "stress", "gauge strain", io::PlotStyle::lines},
                     {dir / "elastic_fit.csv", "strain", "stress", "E fit (platen)", io::PlotStyle::lines}},
          .title = "uniaxial compression",
          .x_label = "strain [-]",
          .y_label = "stress [Pa]",
          .png = dir / "stress_strain.png"});
    }
    return out;
  }

  /// With p.rate_check: runs the test again at half the loading rate (no files written) and
  /// returns the change of the strength and modulus against r.
  template <class Config>
  static RateCheck rate_check(const Params& p, const Result& r, std::ostream& log = std::cout) {
    if (!p.rate_check) return {};
    Params q = p;
    q.strain_rate = p.strain_rate / 2;
    return rerun_at_half_rate<UniaxialCompression, Config>(
        q, r, [](const Result& x) { return x.strength; }, log);
  }
};

}  // namespace icedem::scenarios
