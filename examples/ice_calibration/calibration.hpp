// SPDX-License-Identifier: MIT
// Calibration of the bond micro-parameters against target macro properties E, sigma_c, sigma_f.
// The program ice_calibration's own code, not installed; its tests are scenarios/uniaxial_compression.hpp
// and scenarios/three_point_bending.hpp.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/params.hpp"
#include "icedem/scenarios/three_point_bending.hpp"
#include "icedem/scenarios/uniaxial_compression.hpp"

namespace icedem::examples {

// The calibration is written in the names of the library's laboratory.
using scenarios::BondedIceParams;
using scenarios::PackingParams;
using scenarios::ThreePointBending;
using scenarios::UniaxialCompression;

/// Finds the bond modulus E_b and the bond tensile and shear strengths that give target macro
/// properties in the virtual laboratory at a given D/L (uniaxial compression of the a x a x H
/// prism, three-point bending of the b x h x L0 beam; defaults: the smallest Table 1 specimens).
/// It uses the laboratory's measured relations:
///  - E is proportional to E_b (a linear bond network; the Hertzian contacts make it slightly
///    less than proportional, which the iteration absorbs);
///  - both strengths scale exactly with the bond strengths at a fixed ratio q = shear / tensile
///    (tests/physics/test_ice_lab.cpp: doubling both doubles sigma_f and sigma_c within 1 %);
///  - sigma_f is set by the tensile strength and sigma_c mostly by the shear strength, so the
///    ratio sigma_c / sigma_f is an increasing function of q.
/// Each iteration runs one compression and one bending test, then updates E_b by the ratio
/// target E / measured E (raised to 1 / the secant exponent d log E / d log E_b), q by a secant step on log(sigma_c /
/// sigma_f) against log q (first step: slope 1), and the strength level by the ratio target sigma_f / measured sigma_f.
/// It stops when all three are within the tolerance of their targets; the values printed are those of the last run,
/// made with the parameters printed.
struct Calibration {
  struct Params {
    double youngs_modulus = 1e9;        ///< target E, Pa (Bohai-type ice, issue 3)
    double compressive_strength = 2e6;  ///< target sigma_c, Pa
    double flexural_strength = 0.6e6;   ///< target sigma_f, Pa
    double d_over_l = 0.2;              ///< relative particle size D/L of both tests
    /// Which E is matched: "bending" (beam deflection, nominal b x h: the flexural stiffness a
    /// sheet of the same packing and nominal thickness has, which is what the cone's design
    /// codes use), "compression" (platen strain: includes the Hertzian platen contacts, up to
    /// 70 % of the deformation for calibrated ice at D/L = 0.2) or "compression_gauge".
    std::string modulus_from = "bending";
    /// Which beam stress is sigma_f: "peak" (3 F_max L0 / (2 b h^2)) or "first_crack" (the same at
    /// the largest force before the first bond break). A floating strip loaded at its end gives
    /// way near the first-crack stress of beams at h/D = 4 (its broad moment maximum finds the
    /// weakest section: tests/physics/test_plate.cpp, docs/ice-laboratory.md), so the sheets are
    /// calibrated on it.
    std::string strength_from = "peak";
    double side = 0.07, height = 0.175;                  ///< compression prism a, H, m
    double width = 0.0375, depth = 0.0375, span = 0.25;  ///< bending beam b, h, L0, m
    PackingParams packing{};
    BondedIceParams ice{};         ///< starting point; bond_modulus and strengths are calibrated
    double strain_rate = 0.25;     ///< compression, 1/s (half the lab default: failure strains are lower)
    double loader_speed = 0.0125;  ///< bending, m/s (likewise)
    double tolerance = 0.05;       ///< relative, on each of E, sigma_c, sigma_f
    int max_iterations = 8;
    std::string output_dir = "out/calibration";

    template <class V>
    void describe(V& v) {
      v("youngs_modulus", youngs_modulus, "Pa", io::above(0.0), "target Young's modulus E");
      v("compressive_strength", compressive_strength, "Pa", io::above(0.0), "target sigma_c");
      v("flexural_strength", flexural_strength, "Pa", io::above(0.0), "target sigma_f");
      v("d_over_l", d_over_l, "-", io::above(0.0).upto(0.5), "relative particle size D/L");
      v("strength_from", strength_from, "", io::one_of({"peak", "first_crack"}),
        "the beam stress matched to sigma_f: at the peak force or at the first bond break");
      v("modulus_from", modulus_from, "", io::one_of({"compression", "compression_gauge", "bending"}),
        "the E to match: platen strain, gauge strain or beam deflection");
      v("side", side, "m", io::above(0.0), "compression prism side a");
      v("height", height, "m", io::above(0.0), "compression prism height H");
      v("width", width, "m", io::above(0.0), "bending beam width b");
      v("depth", depth, "m", io::above(0.0), "bending beam depth h");
      v("span", span, "m", io::above(0.0), "bending span L0");
      v.group("packing", packing);
      v.group("ice", ice);
      v("strain_rate", strain_rate, "1/s", io::above(0.0), "compression strain rate");
      v("loader_speed", loader_speed, "m/s", io::above(0.0), "bending loader speed");
      v("tolerance", tolerance, "-", io::above(0.0).below(1.0), "relative tolerance on each target");
      v("max_iterations", max_iterations, "-", io::range(1, 100), "most iterations (2 tests each)");
      v("output_dir", output_dir, "", "output folder (calibrated.cfg, iterations.csv)");
    }
  };

  /// One iteration: the micro-parameters used and the macro properties they gave.
  struct Step {
    double bond_modulus = 0, tensile_strength = 0, shear_strength = 0;           ///< Pa
    double youngs_modulus = 0, compressive_strength = 0, flexural_strength = 0;  ///< Pa
    double run_time = 0;                                                         ///< s
  };

  struct Result {
    BondedIceParams ice;  ///< the calibrated micro-parameters (those of the last step)
    std::vector<Step> steps;
    bool converged = false;
    double wall_s = 0;
  };

  /// Relative errors of a step against the targets.
  static std::array<double, 3> errors(const Params& p, const Step& s) {
    return {s.youngs_modulus / p.youngs_modulus - 1, s.compressive_strength / p.compressive_strength - 1,
            s.flexural_strength / p.flexural_strength - 1};
  }

  /// Runs both tests with the micro-parameters ice.
  template <class Config>
  static Step measure(const Params& p, const BondedIceParams& ice) {
    UniaxialCompression::Params c;
    c.side = p.side;
    c.height = p.height;
    c.diameter = p.d_over_l * p.side;
    c.packing = p.packing;
    c.ice = ice;
    c.strain_rate = p.strain_rate;
    c.rate_check = false;
    c.write_files = false;
    ThreePointBending::Params b;
    b.width = p.width;
    b.depth = p.depth;
    b.span = p.span;
    b.diameter = p.d_over_l * p.depth;
    b.packing = p.packing;
    b.ice = ice;
    b.loader_speed = p.loader_speed;
    b.rate_check = false;
    b.write_files = false;
    std::ostringstream quiet;
    auto sc = UniaxialCompression::build<Config>(c);
    const auto rc = UniaxialCompression::run(sc, c, quiet);
    auto sb = ThreePointBending::build<Config>(b);
    const auto rb = ThreePointBending::run(sb, b, quiet);
    Step s;
    s.bond_modulus = ice.bond_modulus;
    s.tensile_strength = ice.tensile_strength;
    s.shear_strength = ice.shear_strength;
    s.youngs_modulus = p.modulus_from == "compression"         ? rc.youngs_modulus
                       : p.modulus_from == "compression_gauge" ? rc.youngs_modulus_gauge
                                                               : rb.youngs_modulus;
    s.compressive_strength = rc.strength;
    s.flexural_strength = p.strength_from == "first_crack" ? rb.first_crack_strength : rb.flexural_strength;
    s.run_time = rc.wall_s + rb.wall_s;
    return s;
  }

  template <class Config>
  static Result run(const Params& p, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    io::validate(p);
    const auto t0 = std::chrono::steady_clock::now();
    Result out;
    BondedIceParams ice = p.ice;
    const double target_ratio = std::log(p.compressive_strength / p.flexural_strength);
    double slope = 1.0;  // d log(sigma_c / sigma_f) / d log q, first guess: sigma_c ~ shear, sigma_f ~ tensile
    // d log E / d log E_b, first guess 1 (a linear bond network); the platen-strain E grows more
    // slowly (measured 0.67) because the Hertzian platen contacts stiffen less than the bonds.
    double exponent = 1.0;
    log << "calibration at D/L = " << p.d_over_l << ": targets E (" << p.modulus_from << ") = " << p.youngs_modulus
        << " Pa, sigma_c = " << p.compressive_strength << " Pa, sigma_f = " << p.flexural_strength << " Pa\n";
    for (int it = 0; it < p.max_iterations; ++it) {
      const Step s = measure<Config>(p, ice);
      out.steps.push_back(s);
      const auto e = errors(p, s);
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "  step %d: E_b = %.4g Pa, tensile = %.4g Pa, shear = %.4g Pa -> E = %.4g (%+.1f %%), sigma_c = "
                    "%.4g (%+.1f %%), sigma_f = %.4g Pa (%+.1f %%)  [%.1f s]\n",
                    it + 1, s.bond_modulus, s.tensile_strength, s.shear_strength, s.youngs_modulus, 100 * e[0],
                    s.compressive_strength, 100 * e[1], s.flexural_strength, 100 * e[2], s.run_time);
      log << buf << std::flush;
      out.ice = ice;
      if (std::abs(e[0]) <= p.tolerance && std::abs(e[1]) <= p.tolerance && std::abs(e[2]) <= p.tolerance) {
        out.converged = true;
        break;
      }
      // Secant slope of log(sigma_c / sigma_f) against log q from the last two steps.
      const double q = s.shear_strength / s.tensile_strength;
      const double ratio = std::log(s.compressive_strength / s.flexural_strength);
      if (out.steps.size() >= 2) {
        const Step& o = out.steps[out.steps.size() - 2];
        const double dq = std::log(q) - std::log(o.shear_strength / o.tensile_strength);
        const double dr = ratio - std::log(o.compressive_strength / o.flexural_strength);
        // Keep the slopes positive and bounded: noise on two close steps must not send a
        // parameter far off.
        if (std::abs(dq) > 1e-3) slope = std::clamp(dr / dq, 0.1, 3.0);
        const double db = std::log(s.bond_modulus / o.bond_modulus);
        if (std::abs(db) > 1e-3) exponent = std::clamp(std::log(s.youngs_modulus / o.youngs_modulus) / db, 0.3, 1.5);
      }
      const double q_new = q * std::exp((target_ratio - ratio) / slope);
      // Strength level: sigma_f scales with both strengths at fixed q and hardly depends on q.
      const double tensile = s.tensile_strength * p.flexural_strength / s.flexural_strength;
      ice.tensile_strength = tensile;
      ice.shear_strength = tensile * q_new;
      ice.bond_modulus = s.bond_modulus * std::pow(p.youngs_modulus / s.youngs_modulus, 1 / exponent);
    }
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const fs::path dir = p.output_dir;
    fs::create_directories(dir);
    {
      io::CsvWriter csv(dir / "iterations.csv", {"step", "bond_modulus", "tensile_strength", "shear_strength", "E",
                                                 "sigma_c", "sigma_f", "run_time_s"});
      for (std::size_t k = 0; k < out.steps.size(); ++k) {
        const auto& s = out.steps[k];
        csv.row({double(k + 1), s.bond_modulus, s.tensile_strength, s.shear_strength, s.youngs_modulus,
                 s.compressive_strength, s.flexural_strength, s.run_time});
      }
    }
    const Step& last = out.steps.back();
    io::write_file_atomically(dir / "calibrated.cfg", [&](std::ostream& cfg) {
      cfg << "# icedem calibration (virtual ice laboratory) at D/L = " << p.d_over_l << ", " << p.packing.packing
          << " packing, E matched from " << p.modulus_from << ", sigma_f from the " << p.strength_from << " stress\n"
          << "# targets: E = " << p.youngs_modulus << " Pa, sigma_c = " << p.compressive_strength
          << " Pa, sigma_f = " << p.flexural_strength << " Pa; achieved: E = " << last.youngs_modulus
          << " Pa, sigma_c = " << last.compressive_strength << " Pa, sigma_f = " << last.flexural_strength << " Pa\n"
          << "# keys as in level_ice_cone (read with --config); use spheres of diameter D = D/L x ice thickness\n";
      cfg.precision(10);
      cfg << "bond_modulus = " << out.ice.bond_modulus << "\nstiffness_ratio = " << out.ice.stiffness_ratio
          << "\nradius_multiplier = " << out.ice.radius_multiplier
          << "\ntensile_strength = " << out.ice.tensile_strength << "\nshear_strength = " << out.ice.shear_strength
          << "\nflexural_strength = " << last.flexural_strength << "\nyoungs_modulus = " << last.youngs_modulus << "\n";
    });
    return out;
  }

  /// Prints the calibrated parameters and the achieved values; returns 0 when converged.
  static int print_summary(std::ostream& os, const Result& r, const Params& p) {
    const Step& s = r.steps.back();
    const auto e = errors(p, s);
    char buf[800];
    std::snprintf(buf, sizeof buf,
                  "%s after %zu steps (%.1f s); micro-parameters at D/L = %.4g:\n"
                  "  bond_modulus = %.5g Pa, tensile_strength = %.5g Pa, shear_strength = %.5g Pa (stiffness_ratio "
                  "%.3g, radius_multiplier %.3g)\n"
                  "achieved: E = %.4g Pa (%+.2f %%), sigma_c = %.4g Pa (%+.2f %%), sigma_f = %.4g Pa (%+.2f %%)\n"
                  "written: %s/calibrated.cfg, %s/iterations.csv\n",
                  r.converged ? "converged" : "NOT converged", r.steps.size(), r.wall_s, p.d_over_l, r.ice.bond_modulus,
                  r.ice.tensile_strength, r.ice.shear_strength, r.ice.stiffness_ratio, r.ice.radius_multiplier,
                  s.youngs_modulus, 100 * e[0], s.compressive_strength, 100 * e[1], s.flexural_strength, 100 * e[2],
                  p.output_dir.c_str(), p.output_dir.c_str());
    os << buf;
    return r.converged ? 0 : 1;
  }
};

}  // namespace icedem::examples
