// SPDX-License-Identifier: MIT
// A floating strip of bonded ice against beam-on-elastic-foundation theory: static point load
// (Hetenyi), end load to failure, and its first flexural mode (a flexural-gravity wave).
#pragma once

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/engine/simulation.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/params.hpp"
#include "icedem/scenarios/floating_sheet.hpp"
#include "icedem/scenarios/level_ice.hpp"
#include "icedem/scenarios/specimen.hpp"

namespace icedem::scenarios {

/// A strip of level ice, length L along x (centred on the origin), width b, thickness h, floating
/// on still water (scenarios/floating_sheet.hpp: the Winkler foundation k_b = rho_w g b exactly).
/// Beam on elastic foundation (Hetenyi 1946; REFERENCE.md): I = b h^3 / 12,
/// lambda = (k_b / (4 E I))^(1/4), with E the laboratory's bending modulus of the same packing at
/// the same D/h (youngs_modulus). Three tests:
/// - static: a line load P across the width at the centre or at the end (x = -L/2), relaxed to
///   equilibrium; deflection w(x) against w = P lambda / (2 k_b) e^(-lambda x)(cos + sin) (centre)
///   or 2 P lambda / k_b e^(-lambda x) cos lambda x (end);
/// - failure: the end load rising at load_rate; the first tensile break, its distance from the
///   end against pi / (4 lambda), and the load against sigma_f (b h^2 / 6) lambda / 0.3224 (the
///   moment maximum 0.3224 P / lambda reaching sigma_f b h^2 / 6); then, the load rising on,
///   the strip's capacity: the load at which the end's deflection leaves twice its elastic
///   value 2 P lambda / k_b (the crack has run through the section);
/// - vibration: the strip set moving in its first free-free bending mode (beta L = 4.7300); the
///   frequency against w^2 = (E I beta^4 + k_b) / (rho_i h b + rho_w L_a b), and its phase speed
///   w / beta against the deep-water dispersion relation of a floating plate (Squire et al. 1996),
///   which the two match at beta = 1 / L_a.
struct FloatingStrip {
  struct Params {
    double length = 2.0;      ///< L, m
    double width = 0.1;       ///< b, m
    double thickness = 0.06;  ///< h, m
    double radius = 0.01;     ///< mean sphere radius, m
    PackingParams packing = sheet_packing();
    BondedIceParams ice{};           ///< density, bonds, contact after a break
    double water_density = 1025;     ///< kg/m^3
    double added_mass_length = 0;    ///< L_a, m (0: no added mass)
    std::string mode = "static";     ///< static, failure or vibration
    std::string load_at = "centre";  ///< static: centre or end
    double load = 1.0;               ///< static: P, N
    double load_rate = 10.0;         ///< failure: dP/dt, N/s
    double amplitude = 1e-4;         ///< vibration: peak deflection of the mode, m
    double relax_time = 3.0;         ///< static: time to settle, s; failure and vibration: the longest run, s
    double youngs_modulus = 1e7;     ///< E of the packing from the laboratory (bending), Pa
    double flexural_strength = 1e5;  ///< sigma_f of the packing from the laboratory, Pa
    double dt_safety = 0.4;          ///< fraction of the critical step, -

    /// The level-ice sheets' packing (scenarios/level_ice.hpp).
    static PackingParams sheet_packing() { return LevelIceParams::sheet_packing(); }

    template <class V>
    void describe(V& v) {
      v("length", length, "m", io::above(0.0), "strip length L");
      v("width", width, "m", io::above(0.0), "strip width b");
      v("thickness", thickness, "m", io::above(0.0).upto(10.0), "ice thickness h");
      v("radius", radius, "m", io::above(0.0), "mean sphere radius");
      v.group("packing", packing);
      v.group("ice", ice);
      v("water_density", water_density, "kg/m^3", io::above(0.0), "water density");
      v("added_mass_length", added_mass_length, "m", io::at_least(0.0), "heave added-mass length L_a (0 = none)");
      v("mode", mode, "", io::one_of({"static", "failure", "vibration"}), "test: static, failure or vibration");
      v("load_at", load_at, "", io::one_of({"centre", "end"}), "static: load at the centre or the end");
      v("load", load, "N", io::above(0.0), "static: line load P across the width");
      v("load_rate", load_rate, "N/s", io::above(0.0), "failure: rate of the end load");
      v("amplitude", amplitude, "m", io::above(0.0), "vibration: amplitude of the first mode");
      v("relax_time", relax_time, "s", io::above(0.0), "static: settling time; failure, vibration: longest run");
      v("youngs_modulus", youngs_modulus, "Pa", io::above(0.0), "laboratory E of the packing (reference)");
      v("flexural_strength", flexural_strength, "Pa", io::above(0.0), "laboratory sigma_f of the packing (reference)");
      v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
    }
  };

  /// Beam-on-elastic-foundation constants of the strip.
  struct Beam {
    double k = 0;       ///< foundation per unit length rho_w g b, N/m^2
    double ei = 0;      ///< E b h^3 / 12, N m^2
    double lambda = 0;  ///< (k / (4 E I))^(1/4), 1/m
  };
  static Beam beam(const Params& p) {
    Beam b;
    b.k = p.water_density * 9.81 * p.width;
    b.ei = p.youngs_modulus * p.width * p.thickness * p.thickness * p.thickness / 12;
    b.lambda = std::pow(b.k / (4 * b.ei), 0.25);
    return b;
  }

  /// Hetenyi's deflection at distance s >= 0 from the load, m.
  static double hetenyi(const Params& p, double s) {
    const Beam b = beam(p);
    const double ls = b.lambda * s;
    if (p.load_at == "end") return 2 * p.load * b.lambda / b.k * std::exp(-ls) * std::cos(ls);
    return p.load * b.lambda / (2 * b.k) * std::exp(-ls) * (std::cos(ls) + std::sin(ls));
  }

  static void check(const Params& p) {
    const Beam b = beam(p);
    // The strip must be long against 1 / lambda: 3 / lambda beyond the load on each loaded side.
    const double need = (p.mode == "static" && p.load_at == "centre" ? 6.0 : 3.0) / b.lambda;
    if (p.mode != "vibration" && p.length < need)
      io::refuse("length = ", std::to_string(p.length),
                 " m is short for a beam on elastic foundation of 1/lambda = ", std::to_string(1 / b.lambda),
                 " m; allowed range [", std::to_string(need), ", inf) m");
    if (p.width < 4 * p.radius)
      io::refuse("width = ", std::to_string(p.width), " m holds fewer than 2 spheres; allowed range [4 radius, inf)");
  }

  /// First free-free bending mode of a beam of length L: beta L = 4.7300 and its shape at s in
  /// [0, L] from one end (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1).
  static constexpr double beta_l = 4.730040745;
  static double mode_shape(double s, double L) {
    const double b = beta_l / L,
                 sigma = (std::cosh(beta_l) - std::cos(beta_l)) / (std::sinh(beta_l) - std::sin(beta_l));
    return std::cosh(b * s) + std::cos(b * s) - sigma * (std::sinh(b * s) + std::sin(b * s));
  }

  template <class Config>
  struct Built {
    Simulation<Config> sim;
    FloatingSheet sheet;
  };

  /// The strip at its draft, bonded, with (static, failure) a band of the full rate
  /// 2 sqrt(rho_w g / (rho_i h)) over it, which damps heave critically and lets it settle.
  template <class Config>
  static Built<Config> build(const Params& p) {
    using T = typename Config::scalar;
    io::validate(p);
    check(p);
    auto sheet = floating_sheet(-p.length / 2, -p.width / 2, p.length, p.width, p.thickness, p.radius, p.packing,
                                p.ice.density, p.water_density, 0);
    Settings<T> s;
    s.dt_safety = p.dt_safety;
    s.water.enabled = true;
    s.water.density = p.water_density;
    s.water.added_mass_length = p.added_mass_length;
    if (p.mode != "vibration")
      s.water.sponge = {.width = 1,
                        .rate = 2 * std::sqrt(p.water_density * 9.81 / (p.ice.density * p.thickness)),
                        .x_lo = 1e6,
                        .x_hi = 1e6 + 1,
                        .y_lo = -1,
                        .y_hi = 1,
                        .edges = 1u};
    Simulation<Config> sim(s);
    auto ice = p.ice.material();
    ice.density = sheet.element_density;
    const unsigned m = sim.add_material(ice);
    std::vector<math::Vec3<double>> v0(sheet.packing.size());
    if (p.mode == "vibration") {
      // Velocity in the mode's shape: the strip moves from flat in its first mode only (it is
      // orthogonal to heave and pitch), with amplitude A at the frequency of the reference.
      const double omega = reference_frequency(p);
      for (std::size_t k = 0; k < v0.size(); ++k)
        v0[k] = {0, 0, p.amplitude * omega * mode_shape(sheet.packing.x[k].x + p.length / 2, p.length) / 2};
    }
    for (std::size_t k = 0; k < sheet.packing.size(); ++k) {
      const auto& x = sheet.packing.x[k];
      const Index i = sim.add_element({T(x.x), T(x.y), T(x.z)}, T(sheet.packing.radius[k]), m,
                                      {T(v0[k].x), T(v0[k].y), T(v0[k].z)});
      sim.set_water_cell(i, {T(sheet.cells[k].area), T(sheet.cells[k].below), T(sheet.cells[k].height)});
    }
    sim.set_bond_params({.modulus = T(p.ice.bond_modulus),
                         .stiffness_ratio = T(p.ice.stiffness_ratio),
                         .radius_multiplier = T(p.ice.radius_multiplier),
                         .tensile_strength = T(p.ice.tensile_strength),
                         .shear_strength = T(p.ice.shear_strength)});
    sim.bond_neighbours(p.packing.bond_tolerance + sheet.packing.bond_gap);
    sim.initialize();
    return {std::move(sim), std::move(sheet)};
  }

  /// w^2 = (E I beta^4 + k_b) / (rho_i h b + rho_w L_a b) of the first free-free mode, rad/s.
  static double reference_frequency(const Params& p) {
    const Beam b = beam(p);
    const double beta = beta_l / p.length;
    const double mass = (p.ice.density * p.thickness + p.water_density * p.added_mass_length) * p.width;
    return std::sqrt((b.ei * std::pow(beta, 4) + b.k) / mass);
  }
  /// Phase speed of a flexural-gravity wave of wavenumber k over deep water (Squire et al. 1996):
  /// w^2 = (D k^5 / rho_w + g k) / (1 + rho_i h k / rho_w), with the strip's D = E h^3 / 12, m/s.
  static double squire_phase_speed(const Params& p, double k) {
    const double d = p.youngs_modulus * p.thickness * p.thickness * p.thickness / 12;
    const double w2 =
        (d * std::pow(k, 5) / p.water_density + 9.81 * k) / (1 + p.ice.density * p.thickness * k / p.water_density);
    return std::sqrt(w2) / k;
  }

  struct Result {
    std::vector<double> x, w;     ///< deflection profile (static): bin centres (m) and w (m, downward +)
    double w_load = 0;            ///< deflection under the load (static), m
    double w_load_reference = 0;  ///< Hetenyi's, m
    double zero_crossing = 0;     ///< distance of the first zero of w from the load (static), m
    double zero_crossing_reference = 0;
    double failure_load = 0;  ///< failure: P at the first tensile break, N
    double failure_load_reference = 0;
    double failure_distance = 0;  ///< failure: distance of the first tensile break from the end, m
    double failure_distance_reference = 0;
    double capacity = 0;             ///< failure: load at which the end ran away from its elastic deflection, N
    double frequency = 0;            ///< vibration: measured, rad/s
    double frequency_reference = 0;  ///< rad/s
    double phase_speed = 0;          ///< vibration: w / beta, m/s
    double phase_speed_squire = 0;   ///< m/s
    double lambda = 0;               ///< 1/m
    std::size_t elements = 0, bonds = 0;
  };

  /// Deflection profile: the downward displacement of the column bottoms, averaged by cell area
  /// over bins of one sphere diameter along x, m.
  template <class Sim>
  static void profile(const Sim& sim, const FloatingSheet& sheet, const Params& p, std::vector<double>& xs,
                      std::vector<double>& ws) {
    const auto st = sim.state();
    const double bin = 2 * p.radius;
    const std::size_t nb = static_cast<std::size_t>(std::ceil(p.length / bin));
    std::vector<double> sum(nb, 0), area(nb, 0);
    for (std::size_t k = 0; k < st.x.size(); ++k) {
      const auto b = std::min(nb - 1, static_cast<std::size_t>((sheet.packing.x[k].x + p.length / 2) / bin));
      sum[b] += sheet.cells[k].area * (sheet.bottom - (double(st.x[k].z) - sheet.cells[k].below));
      area[b] += sheet.cells[k].area;
    }
    xs.clear();
    ws.clear();
    for (std::size_t b = 0; b < nb; ++b)
      if (area[b] > 0) {
        xs.push_back(-p.length / 2 + (double(b) + 0.5) * bin);
        ws.push_back(sum[b] / area[b]);
      }
  }

  template <class Config>
  static Result run(Built<Config>& b, const Params& p, std::ostream& log = std::cout) {
    using T = typename Config::scalar;
    auto& sim = b.sim;
    const auto& sheet = b.sheet;
    const Beam beam_c = beam(p);
    Result r;
    r.lambda = beam_c.lambda;
    r.elements = sim.size();
    r.bonds = sim.bond_count();
    const double x_load = p.mode == "static" && p.load_at == "centre" ? 0.0 : -p.length / 2;
    // The load: downward, over the elements within one diameter of x_load, shared by cell area.
    std::vector<Index> loaded;
    double loaded_area = 0;
    for (std::size_t k = 0; k < sheet.packing.size(); ++k)
      if (std::abs(sheet.packing.x[k].x - x_load) < 2 * p.radius) {
        loaded.push_back(static_cast<Index>(k));
        loaded_area += sheet.cells[k].area;
      }
    auto apply = [&](double load) {
      for (const Index i : loaded) sim.set_external_force(i, {0, 0, T(-load * sheet.cells[i].area / loaded_area)});
    };
    log << "floating strip " << p.mode << ": " << r.elements << " elements, " << r.bonds << " bonds, dt " << sim.dt()
        << " s, 1/lambda = " << 1 / beam_c.lambda << " m\n";
    if (p.mode == "static") {
      apply(p.load);
      sim.run(static_cast<std::uint64_t>(p.relax_time / double(sim.dt())));
      profile(sim, sheet, p, r.x, r.w);
      // Under the load: the bins within one diameter of it; the first zero beyond them.
      double wsum = 0;
      int n = 0;
      for (std::size_t k = 0; k < r.x.size(); ++k)
        if (std::abs(r.x[k] - x_load) < 2 * p.radius) {
          wsum += r.w[k];
          ++n;
        }
      r.w_load = n ? wsum / n : 0;
      r.w_load_reference = hetenyi(p, 0);
      for (std::size_t k = 1; k < r.x.size(); ++k)
        if (r.x[k] > x_load && r.w[k - 1] > 0 && r.w[k] <= 0) {
          const double s = r.x[k - 1] + (r.x[k] - r.x[k - 1]) * r.w[k - 1] / (r.w[k - 1] - r.w[k]);
          r.zero_crossing = s - x_load;
          break;
        }
      r.zero_crossing_reference = (p.load_at == "end" ? 0.5 : 0.75) * math::pi<double> / beam_c.lambda;
    } else if (p.mode == "failure") {
      const std::uint64_t chunk = std::max<std::uint64_t>(1, std::llround(1e-3 / double(sim.dt())));
      auto end_deflection = [&] {
        double sum = 0, area = 0;
        const auto st = sim.state();
        for (const Index i : loaded) {
          sum += sheet.cells[i].area * (sheet.bottom - (double(st.x[i].z) - sheet.cells[i].below));
          area += sheet.cells[i].area;
        }
        return sum / area;
      };
      while (double(sim.time()) < p.relax_time) {
        const double load = p.load_rate * double(sim.time());
        apply(load);
        sim.run(chunk);
        // Twice the elastic deflection, and at least one break: the strip has given way.
        if (sim.broken_bond_count() > 0 && end_deflection() > 2 * (2 * load * beam_c.lambda / beam_c.k)) {
          r.capacity = load;
          break;
        }
      }
      // The earliest tensile break (breaks_since lists them in bond order).
      std::uint64_t first_step = std::numeric_limits<std::uint64_t>::max();
      for (const auto& e : sim.breaks_since(0))
        if (e.mode == bonds::BreakMode::tension && e.step < first_step) {
          first_step = e.step;
          r.failure_load = p.load_rate * double(e.time);
          r.failure_distance = double(e.point.x) - x_load;
        }
      r.failure_load_reference = p.flexural_strength * p.width * p.thickness * p.thickness / 6 * beam_c.lambda / 0.3224;
      r.failure_distance_reference = 0.25 * math::pi<double> / beam_c.lambda;
    } else {
      // Mode amplitude: the projection of w on the mode shape; its zero crossings give the period.
      std::vector<double> phi(sheet.packing.size());
      double norm = 0;
      for (std::size_t k = 0; k < phi.size(); ++k) {
        phi[k] = mode_shape(sheet.packing.x[k].x + p.length / 2, p.length);
        norm += sheet.cells[k].area * phi[k] * phi[k];
      }
      auto amplitude = [&] {
        const auto st = sim.state();
        double a = 0;
        for (std::size_t k = 0; k < phi.size(); ++k)
          a += sheet.cells[k].area * phi[k] * (double(st.x[k].z) - sheet.cells[k].below - sheet.bottom);
        return a / norm;
      };
      double prev = amplitude(), first = -1, last = -1;
      int crossings = 0;
      while (double(sim.time()) < p.relax_time && crossings < 7) {
        sim.step();
        const double a = amplitude();
        if ((prev < 0) != (a < 0)) {
          const double tc = double(sim.time()) - double(sim.dt()) * a / (a - prev);
          (crossings++ == 0 ? first : last) = tc;
        }
        prev = a;
      }
      if (crossings >= 3) r.frequency = math::pi<double> * double(crossings - 1) / (last - first);
      r.frequency_reference = reference_frequency(p);
      const double beta = beta_l / p.length;
      r.phase_speed = r.frequency / beta;
      r.phase_speed_squire = squire_phase_speed(p, beta);
    }
    return r;
  }
};

}  // namespace icedem::scenarios
