// SPDX-License-Identifier: MIT
// Virtual three-point bending test of a bonded-sphere ice beam on two rigid cylinders.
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
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/params.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/probes/basic.hpp"
#include "icedem/scenarios/specimen.hpp"

namespace icedem::scenarios {

/// Closed polygonal cylinder of diameter d (m) and length len (m) with its axis along y
/// through center (m); a facet (not a ridge) faces +z and -z, where it meets a beam.
[[nodiscard]] inline geometry::TriangleMesh lying_cylinder(const math::Vec3<double>& center, double d, double len,
                                                           int segments, const std::string& name) {
  auto m = geometry::vertical_pile({d, -len / 2, len / 2, segments});
  // A facet centred at angle 3 pi / 2 (and pi / 2) of the pile's cross-section.
  geometry::rotate_z(m, math::pi<double> / segments);
  // Proper rotation (x, y, z) -> (x, z, -y): the pile's axis becomes y, normals stay outward,
  // angle 3 pi / 2 (-y) of the cross-section points to +z.
  for (auto& p : m.vertices) p = {p.x, p.z, -p.y};
  geometry::translate(m, center);
  m.name = name;
  return m;
}

namespace detail {

/// Distance (m) in the x-z plane from point (px, pz) to the boundary of the cross-section of
/// lying_cylinder(d, segments) centred at (cx, cz): a regular polygon with vertices on the
/// circle of diameter d at angles pi/n + 2 pi k/n of the pile frame, (x, -y) -> (x, z).
inline double polygon_distance(double px, double pz, double cx, double cz, double d, int n) {
  double best = std::numeric_limits<double>::max();
  const double r = d / 2;
  for (int k = 0; k < n; ++k) {
    const double a0 = math::pi<double> / n + 2 * math::pi<double> * k / n, a1 = a0 + 2 * math::pi<double> / n;
    const double ax = cx + r * std::cos(a0), az = cz - r * std::sin(a0);
    const double bx = cx + r * std::cos(a1), bz = cz - r * std::sin(a1);
    const double ex = bx - ax, ez = bz - az;
    const double t = std::clamp(((px - ax) * ex + (pz - az) * ez) / (ex * ex + ez * ez), 0.0, 1.0);
    best = std::min(best, std::hypot(px - ax - t * ex, pz - az - t * ez));
  }
  return best;
}

/// Height (m) of the centre of a cylinder at x = cx that just touches the specimen from below
/// (side = -1: the highest position without overlap) or from above (side = +1: the lowest).
/// A cylinder under a row of spheres touches only the nearest spheres; placing it at the
/// beam's nominal face would leave gaps up to (D/2)^2 / d, larger than the elastic deflection.
inline double touching_height(const Specimen& s, double cx, double d, int n, int side) {
  std::vector<std::size_t> near;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (std::abs(s.x[k].x - cx) < d / 2 + s.radius[k]) near.push_back(k);
  const auto [lo, hi] = s.extent();
  // Bracket: far from the specimen (no contact) .. through it (overlap).
  double free_z = side < 0 ? lo.z - d : hi.z + d, hit_z = side < 0 ? hi.z : lo.z;
  for (int it = 0; it < 100; ++it) {
    const double z = 0.5 * (free_z + hit_z);
    bool overlap = false;
    for (std::size_t k : near) {
      const double dist = polygon_distance(s.x[k].x, s.x[k].z, cx, z, d, n);
      // The centre inside the polygon counts as overlap too.
      const bool inside = side < 0 ? s.x[k].z < z : s.x[k].z > z;
      if (dist < s.radius[k] || (inside && std::abs(s.x[k].x - cx) < d / 2)) {
        overlap = true;
        break;
      }
    }
    (overlap ? hit_z : free_z) = z;
  }
  return free_z;
}

}  // namespace detail

/// Three-point bending (source paper sec. 2.1, Table 1): a beam b x h (y x z) spanning L0
/// between two rigid cylinders (axes along y, at x = +-L0/2, under the beam), with an
/// overhang beyond each support, loaded at mid-span from above by a third cylinder moving
/// down at constant speed. F = mean of the loader force and the sum of the support reactions;
/// sigma_f = 3 F_max L0 / (2 b h^2); E = k L0^3 / (48 I), I = b h^3 / 12, with k the slope of F
/// against the deflection in the pre-peak window fit_low-fit_high of F_max. Two deflections:
/// the loader's travel (includes the Hertzian indentation at the three cylinders) and the
/// beam's own, measured like an LVDT on the neutral axis: the mean z of the spheres within D/2
/// of mid-height near mid-span, relative to those above the supports. Gravity is off (the
/// beam's weight stress, rho g L0^2 / h ~ 1e4 Pa, is below 1 % of sigma_f).
struct ThreePointBending {
  /// Every parameter with default, unit and range. Defaults: the paper's smallest beam at
  /// D/L = 0.2 (L = h).
  struct Params {
    double width = 0.0375;     ///< b, m (along y)
    double depth = 0.0375;     ///< h, m (along z)
    double span = 0.25;        ///< L0, m (support distance, along x)
    double overhang = 0.5;     ///< beam length beyond each support, in units of h
    double diameter = 0.0075;  ///< sphere diameter D, m
    PackingParams packing{};
    BondedIceParams ice{};
    double cylinder_diameter = 0.5;  ///< supports and loader, in units of h
    int segments = 64;               ///< facets around each cylinder
    double cylinder_friction = 0.1;  ///< ice-steel friction, -
    double loader_speed = 0.025;     ///< m/s (quasi-static: see docs/ice-laboratory.md)
    double local_damping = 0.7;      ///< Cundall local damping, -
    double dt = 0.0;                 ///< s; 0 = dt_safety x critical
    // 0.35 of the power-iteration critical step is the step the laboratory was validated with
    // (0.5 of the earlier, 1.48x smaller Gershgorin bound); at 0.5 the rate-halving check of the
    // smallest prism moves sigma_c by 5.6 %, above the 5 % quasi-static criterion.
    double dt_safety = 0.35;      ///< fraction of the critical step, -
    double max_travel = 0.02;     ///< stop at this loader travel, in units of L0
    double stop_fraction = 0.5;   ///< stop once F has fallen below this fraction of its peak, -
    double sample_travel = 5e-6;  ///< sampling interval of the loader travel, in units of L0
    double fit_low = 0.1;         ///< E window: lower end, fraction of F_max
    double fit_high = 0.4;        ///< E window: upper end, fraction of F_max
    std::string output_dir = "out/three_point_bending";
    bool rate_check = true;   ///< rerun at half the rate and report the change (doubles the cost)
    bool write_files = true;  ///< write force_deflection.csv, breaks.csv, params.cfg, plot

    template <class V>
    void describe(V& v) {
      v("width", width, "m", io::above(0.0).upto(100.0), "beam width b");
      v("depth", depth, "m", io::above(0.0).upto(100.0), "beam depth h (load direction)");
      v("span", span, "m", io::above(0.0).upto(1000.0), "support span L0");
      v("overhang", overhang, "h", io::at_least(0.0).upto(10.0), "beam beyond each support / h");
      v("diameter", diameter, "m", io::above(0.0), "sphere diameter D");
      v.group("packing", packing);
      v.group("ice", ice);
      v("cylinder_diameter", cylinder_diameter, "h", io::above(0.0).upto(10.0), "support/loader diameter / h");
      v("segments", segments, "-", io::range(8, 4096), "facets around each cylinder");
      v("cylinder_friction", cylinder_friction, "-", io::at_least(0.0), "ice-cylinder friction");
      v("loader_speed", loader_speed, "m/s", io::above(0.0).upto(100.0), "loader speed");
      v("local_damping", local_damping, "-", io::at_least(0.0).below(1.0), "Cundall local damping");
      v("dt", dt, "s", io::at_least(0.0), "time step (0 = automatic)");
      v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
      v("max_travel", max_travel, "L0", io::above(0.0).upto(0.5), "largest loader travel / L0");
      v("stop_fraction", stop_fraction, "-", io::above(0.0).below(1.0), "stop below this fraction of the peak");
      v("sample_travel", sample_travel, "L0", io::above(0.0), "sampling interval of the loader travel / L0");
      v("fit_low", fit_low, "-", io::at_least(0.0).below(1.0), "E window lower end / peak force");
      v("fit_high", fit_high, "-", io::above(0.0).upto(1.0), "E window upper end / peak force");
      v("output_dir", output_dir, "", "output folder");
      v("rate_check", rate_check, "", "rerun at half the loading rate (quasi-static check)");
      v("write_files", write_files, "", "write CSV, config and plot");
    }
  };

  static void check(const Params& p) {
    if (p.fit_low >= p.fit_high)
      io::refuse("fit_low = ", std::to_string(p.fit_low), " must be below fit_high = ", std::to_string(p.fit_high));
    if (p.diameter > std::min(p.width, p.depth) / 2)
      io::refuse("diameter = ", std::to_string(p.diameter),
                 " m leaves fewer than 2 spheres across the beam; allowed "
                 "range (0, min(width, depth) / 2]");
    if (p.span < 2 * p.depth)
      io::refuse("span = ", std::to_string(p.span), " m is below 2 depths; allowed range [2 depth, inf) (a beam)");
  }

  /// Beam length, m.
  static double length(const Params& p) { return p.span + 2 * p.overhang * p.depth; }

  static Specimen specimen(const Params& p) {
    const double len = length(p);
    check_specimen_memory({len, p.width, p.depth}, p.diameter, p.packing);  // before a sphere is placed
    return make_specimen({-len / 2, -p.width / 2, 0}, {len, p.width, p.depth}, p.diameter, p.packing);
  }

  /// Builds the beam, its bonds and the cylinders (wall 0 loader, walls 1 and 2 supports).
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
    sim.set_pair(m_ice, m_steel, p.cylinder_friction, p.ice.restitution);
    const Specimen sp = specimen(p);
    // Start in the quasi-static velocity field: the loader speed times the Euler-Bernoulli
    // deflection shape of a simply supported beam under a central load, w(s) / w(L0/2) =
    // s (3 L0^2 - 4 s^2) / L0^3 at distance s from the nearer support (s < 0 on the overhang).
    const double half = p.span / 2;
    add_specimen(sim, sp, m_ice, p.ice, p.packing.bond_tolerance, [&](const math::Vec3<double>& x) {
      const double s = half - std::abs(x.x), l0 = p.span;
      const double shape = s >= 0 ? s * (3 * l0 * l0 - 4 * s * s) / (l0 * l0 * l0) : 3 * s / l0;
      return math::Vec3<double>{0, 0, -p.loader_speed * shape};
    });
    const double dc = p.cylinder_diameter * p.depth, len = 2 * p.width;
    // Each cylinder just touches the nearest spheres (no gap, no overlap).
    const math::Vec3<double> c_load{0, 0, detail::touching_height(sp, 0, dc, p.segments, +1)};
    sim.add_wall(lying_cylinder(c_load, dc, len, p.segments, "loader"), m_steel,
                 WallMotion<T>{{0, 0, T(-p.loader_speed)}, {}, {0, 0, T(c_load.z)}});
    for (int side : {-1, 1}) {
      const math::Vec3<double> c{side * p.span / 2, 0,
                                 detail::touching_height(sp, side * p.span / 2, dc, p.segments, -1)};
      sim.add_wall(lying_cylinder(c, dc, len, p.segments, side < 0 ? "support_left" : "support_right"), m_steel,
                   WallMotion<T>{{}, {}, {T(c.x), 0, T(c.z)}});
    }
    sim.initialize();
    return sim;
  }

  /// Results of one test, SI.
  struct Result {
    double flexural_strength = 0;     ///< sigma_f, Pa
    double first_crack_strength = 0;  ///< 3 F L0 / (2 b h^2) with F the largest force up to the first bond break, Pa
    double peak_force = 0;            ///< F_max, N
    double youngs_modulus = 0;        ///< E from the beam's own deflection (neutral-axis LVDT), Pa
    double fit_r2 = 0;
    std::size_t fit_points = 0;
    double youngs_modulus_loader = 0;  ///< E from the loader travel, Pa
    double loader_r2 = 0;
    double deflection_at_peak = 0;        ///< beam deflection at F_max, m
    double max_kinetic_ratio = 0;         ///< max kinetic / elastic energy from the E window to the peak, -
    double elastic_kinetic_ratio = 0;     ///< max kinetic / elastic energy inside the E window, -
    double window_top_kinetic_ratio = 0;  ///< kinetic / elastic energy at the top of the E window, -
    double middle_third_fraction = 0;     ///< broken bonds with |x| < L0/6, of all broken bonds, -
    double first_break_x = 0;             ///< x of the first bond to break, m
    double packed_width = 0;              ///< y extent of the spheres, m (b nominal)
    double packed_depth = 0;              ///< z extent of the spheres, m (h nominal)
    std::size_t particles = 0, bonds = 0, broken = 0;
    std::uint64_t steps = 0;
    double dt = 0, wall_s = 0;
    bool failed = false;
  };

  template <class Sim>
  static Result run(Sim& sim, const Params& p, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    const auto t0 = std::chrono::steady_clock::now();
    const auto state = sim.state();
    double zlo = std::numeric_limits<double>::max(), zhi = -zlo, ylo = zlo, yhi = zhi;
    for (std::size_t k = 0; k < state.x.size(); ++k) {
      zlo = std::min(zlo, double(state.x[k].z - state.radius[k]));
      zhi = std::max(zhi, double(state.x[k].z + state.radius[k]));
      ylo = std::min(ylo, double(state.x[k].y - state.radius[k]));
      yhi = std::max(yhi, double(state.x[k].y + state.radius[k]));
    }
    // LVDT groups on the neutral axis: at mid-span and above each support, within D of x.
    const double zc = 0.5 * (zlo + zhi);
    std::vector<Index> mid, sup;
    for (Index k = 0; k < Index(state.x.size()); ++k) {
      const double x = double(state.x[k].x), z = double(state.x[k].z);
      if (std::abs(z - zc) >= 0.5 * p.diameter) continue;
      if (std::abs(x) < p.diameter) mid.push_back(k);
      if (std::abs(std::abs(x) - p.span / 2) < p.diameter) sup.push_back(k);
    }
    auto mean_z = [&sim](const std::vector<Index>& ids) {
      double m = 0;
      for (Index k : ids) m += double(sim.position(k).z);
      return m / double(ids.size());
    };
    const double lvdt0 = mean_z(sup) - mean_z(mid);
    Result out;
    out.packed_width = yhi - ylo;
    out.packed_depth = zhi - zlo;
    out.particles = sim.size();
    out.bonds = sim.bond_count();
    out.dt = double(sim.dt());
    const double v = p.loader_speed;
    const auto sample_steps = std::max<std::uint64_t>(1, std::llround(p.sample_travel * p.span / (v * out.dt)));
    const auto max_steps = static_cast<std::uint64_t>(std::ceil(p.max_travel * p.span / (v * out.dt)));
    log << "three-point bending " << p.width << " x " << p.depth << " x " << p.span << " m, D = " << p.diameter
        << " m (D/L = " << p.diameter / p.depth << "), " << p.packing.packing << ": " << out.particles << " spheres, "
        << out.bonds << " bonds; dt = " << out.dt << " s (critical " << sim.critical_time_step() << " s, "
        << sim.time_step_limit() << "); loader " << v << " m/s\n";
    std::vector<double> travel, deflection, force, ratio;
    std::vector<std::array<double, 8>> rows;
    double peak = 0, first_crack_force = 0;
    bool cracked = false;
    // Sampled every sample_steps steps (the test is paced in loader travel), stopped once the
    // load has fallen below stop_fraction of its peak after bonds broke.
    probes::EverySteps sampler{
        sample_steps, [&](Sim&, const RunClock&) {
          const double u = v * double(sim.time());
          const double d = (mean_z(sup) - mean_z(mid)) - lvdt0;
          const double f_load = double(sim.wall_load(0).force.z);
          const double f_sup = -double(sim.wall_load(1).force.z) - double(sim.wall_load(2).force.z);
          const double f = 0.5 * (f_load + f_sup);
          const auto e = sim.energies();
          const double kin = double(e.kinetic_translation + e.kinetic_rotation), ela = double(e.bond + e.contact);
          travel.push_back(u);
          deflection.push_back(d);
          force.push_back(f);
          ratio.push_back(ela > 0 ? kin / ela : 0);
          const std::size_t broken = sim.broken_bond_count();
          rows.push_back({u, d, f, f_load, f_sup, kin, ela, double(broken)});
          peak = std::max(peak, f);
          if (!cracked) first_crack_force = std::max(first_crack_force, f);
          cracked = cracked || broken > 0;
          if (peak > 0 && f < p.stop_fraction * peak && broken > 0) {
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
      io::CsvWriter csv(dir / "force_deflection.csv", {"loader_travel", "deflection", "force", "F_loader", "F_supports",
                                                       "kinetic_energy", "elastic_energy", "broken_bonds"});
      for (const auto& r : rows) csv.row({r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7]});
    }
    const ElasticFit fit = fit_rising_part(deflection, force, p.fit_low, p.fit_high);
    const ElasticFit lfit = fit_rising_part(travel, force, p.fit_low, p.fit_high);
    const double inertia = p.width * p.depth * p.depth * p.depth / 12;
    const double l3 = p.span * p.span * p.span;
    out.youngs_modulus = fit.slope * l3 / (48 * inertia);
    out.fit_r2 = fit.r2;
    out.fit_points = fit.points;
    out.youngs_modulus_loader = lfit.slope * l3 / (48 * inertia);
    out.loader_r2 = lfit.r2;
    out.peak_force = fit.peak;
    out.flexural_strength = 3 * fit.peak * p.span / (2 * p.width * p.depth * p.depth);
    out.first_crack_strength = 3 * first_crack_force * p.span / (2 * p.width * p.depth * p.depth);
    out.deflection_at_peak = deflection[fit.peak_index];
    for (std::size_t k = 0; k <= fit.peak_index; ++k) {
      if (force[k] < p.fit_low * fit.peak) continue;
      out.max_kinetic_ratio = std::max(out.max_kinetic_ratio, ratio[k]);
      if (force[k] <= p.fit_high * fit.peak) {
        out.elastic_kinetic_ratio = std::max(out.elastic_kinetic_ratio, ratio[k]);
        out.window_top_kinetic_ratio = ratio[k];
      }
    }
    const auto breaks = sim.breaks_since(1);
    std::size_t inside = 0;
    std::uint64_t first_step = std::numeric_limits<std::uint64_t>::max();
    for (const auto& b : breaks) {
      if (std::abs(double(b.point.x)) < p.span / 6) ++inside;
      if (b.step < first_step) {
        first_step = b.step;
        out.first_break_x = double(b.point.x);
      }
    }
    out.middle_third_fraction = breaks.empty() ? 0.0 : double(inside) / double(breaks.size());
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (p.write_files) {
      {
        io::CsvWriter bcsv(dir / "breaks.csv", {"t", "x", "y", "z", "mode"});
        for (const auto& b : breaks)
          bcsv.row({double(b.time), double(b.point.x), double(b.point.y), double(b.point.z), double(int(b.mode))});
      }
      io::plot_png(io::XyPlotSpec{
          .series = {{dir / "force_deflection.csv", "deflection", "force", "beam deflection (LVDT)",
                      io::PlotStyle::lines},
                     {dir / "force_deflection.csv", "loader_travel", "force", "loader travel", io::PlotStyle::lines}},
          .title = "three-point bending",
          .x_label = "deflection [m]",
          .y_label = "force [N]",
          .png = dir / "force_deflection.png"});
    }
    return out;
  }

  /// With p.rate_check: runs the test again at half the loading rate (no files written) and
  /// returns the change of the strength and modulus against r.
  template <class Config>
  static RateCheck rate_check(const Params& p, const Result& r, std::ostream& log = std::cout) {
    if (!p.rate_check) return {};
    Params q = p;
    q.loader_speed = p.loader_speed / 2;
    return rerun_at_half_rate<ThreePointBending, Config>(
        q, r, [](const Result& x) { return x.flexural_strength; }, log);
  }
};

}  // namespace icedem::scenarios
