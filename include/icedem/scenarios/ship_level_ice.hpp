// SPDX-License-Identifier: MIT
// A ship at constant speed through level ice (source paper sec. 3.1, Figs. 11-12): the hull a
// wall with prescribed motion (scenarios/ship.hpp, shared with the ship in broken ice), the ice
// a floating sheet of bonded spheres at rest in still water with its sides held; the resistance
// history against Lindqvist (1989) and Riska et al. (1997).
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/analysis/break_log.hpp"
#include "icedem/analysis/design_codes.hpp"
#include "icedem/analysis/statistics.hpp"
#include "icedem/engine/run.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/geometry/hull.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/geometry/stl.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/params.hpp"
#include "icedem/probes/basic.hpp"
#include "icedem/probes/break_log.hpp"
#include "icedem/probes/checkpoints.hpp"
#include "icedem/probes/frames.hpp"
#include "icedem/probes/guard.hpp"
#include "icedem/probes/progress.hpp"
#include "icedem/scenarios/level_ice.hpp"
#include "icedem/scenarios/run_params.hpp"
#include "icedem/scenarios/ship.hpp"
#include "icedem/shapes/triangle.hpp"

namespace icedem::scenarios {

/// Ship in level ice. Coordinates: x along the ship's course, z up, still water at z = 0. The ice
/// field covers x in [0, field_length], |y| <= field_width / 2, at rest at its buoyant draft; its
/// sides are held over a band (edge_hold), as the level ice beside a channel holds it; beyond
/// the far edge x = field_length lies open water, through which the ship leaves the field. The
/// hull (x forward, origin midship on the waterline) moves in +x at `speed`, reached from rest
/// over ramp_time; at t = 0 its foremost point within the ice's thickness lies `gap` before the
/// ice edge. The resistance is the ice's force on the hull against the course, -Fx.
struct ShipLevelIce {
  /// The hull (ship::Hull).
  using Hull = ship::Hull;

  /// Every parameter with default, unit and range (io/params.hpp). The defaults are sized for
  /// a run of a few minutes on 2 CPU cores: the model ice of the cone's main job, a 1 m x 1 m
  /// field, the model hull at 0.5 m/s. Full scale: bench/cases/ship_xuelong_fullscale.cfg.
  struct Params : LevelIceParams, WaterParams, RunParams {
    Hull hull;
    double field_length = 1.0;  ///< ice field along the course, m
    double field_width = 1.0;   ///< ice field across the course, m
    /// The bands along both sides: 0 free, 1 rigid (held in place), 2 horizontal only (free
    /// to heave, as the ice beside a channel that bends with it; every sphere of the band keeps
    /// its horizontal place, so the band cannot roll: the edge's slope is held), 3 viscous (the
    /// band is free ice, and the level ice beyond it, at rest, holds it through the dashpots of
    /// a transmitting boundary: engine/settings.hpp ViscousBoundary, Lysmer & Kuhlemeyer 1969;
    /// free to heave and roll, and the waves the hull sends out leave through it).
    int edge_hold = 1;
    double hold_width = 0.0;           ///< width of each side band, m; 0 = two rows (4 radii)
    double speed = 0.5;                ///< ship speed, m/s
    double ramp_time = 0.2;            ///< the hull reaches its speed from rest over this time, s
    double gap = 0.05;                 ///< foremost point of the hull (within the ice's thickness) to the ice edge, m
    double structure_friction = 0.12;  ///< ice-hull, -
    // run
    double t_end = 0.0;        ///< s; 0 = until the stem has left the field by 0.3 bow lengths
    double frame_every = 0.0;  ///< VTK frame interval, s; 0 = no frames
    std::string output_dir = "out/ship-level";

    template <class V>
    void describe(V& v) {
      LevelIceParams::describe(v);
      v.group("hull", hull);
      v("field_length", field_length, "m", io::above(0.0), "ice field length along the course");
      v("field_width", field_width, "m", io::above(0.0), "ice field width across the course");
      v("edge_hold", edge_hold, "-", io::at_least(0).upto(3),
        "side bands of the field: 0 free, 1 rigid, 2 held horizontally only, 3 viscous boundary");
      v("hold_width", hold_width, "m", io::at_least(0.0), "width of each held side band (0 = 4 radii)");
      v("speed", speed, "m/s", io::above(0.0).upto(20.0), "ship speed");
      v("ramp_time", ramp_time, "s", io::at_least(0.0), "the hull reaches its speed from rest over this time");
      v("gap", gap, "m", io::at_least(0.0), "initial clearance between the hull and the ice edge");
      v("structure_friction", structure_friction, "-", io::at_least(0.0), "ice-hull friction");
      WaterParams::describe(v);
      v("t_end", t_end, "s", io::at_least(0.0),
        "simulated time (0 = until the foremost point is 0.3 bow lengths past the far edge)");
      RunParams::describe(v);
      v("frame_every", frame_every, "s", io::at_least(0.0), "VTK frame interval (0 = none)");
      v("output_dir", output_dir, "", "output folder");
    }
  };

  /// The ice's characteristic length Lc of the design-code inputs, m.
  static double characteristic_length(const Params& p) { return level_ice::characteristic_length(p, p); }
  static double ice_draft(const Params& p) { return p.ice_density / p.water_density * p.thickness; }
  static double hold_band(const Params& p) { return p.hold_width > 0 ? p.hold_width : 4 * p.radius; }

  /// The hull mesh in its own axes (ship::hull_mesh).
  static geometry::TriangleMesh hull_mesh(const Params& p) { return ship::hull_mesh(p.hull); }

  /// The hull's foremost x between heights z0 <= z1, m (ship::foremost_x).
  static double foremost_x(const geometry::TriangleMesh& mesh, double z0, double z1) {
    return ship::foremost_x(mesh, z0, z1);
  }

  /// Where the hull lies against the ice at t = 0 and the steady window's travels (ship::layout).
  using Layout = ship::Layout;
  static Layout layout(const Params& p, const geometry::TriangleMesh& hull) {
    return ship::layout(p.hull, hull, -ice_draft(p), p.thickness - ice_draft(p), p.gap, p.field_length);
  }

  /// Travel of the hull by time t, m, and the time it reaches travel d, s (ship::travel).
  static double travel(const Params& p, double t) { return ship::travel(p.speed, p.ramp_time, t); }
  static double time_of_travel(const Params& p, double d) { return ship::time_of_travel(p.speed, p.ramp_time, d); }
  /// t_end in use: the parameter, or (0) the time the hull has travelled Layout::exit_end.
  static double end_time(const Params& p, const Layout& l) {
    return p.t_end > 0 ? p.t_end : time_of_travel(p, l.exit_end);
  }

  /// Checks no single range can express; refused before any work starts (io::ParameterError).
  static void check(const Params& p) {
    level_ice::check_layers(p);
    level_ice::check_floats(p, p);
    const auto hull = hull_mesh(p);
    const auto box = geometry::bounding_box(hull);
    const double band = p.edge_hold ? hold_band(p) : 0.0;
    const double beam = box.hi.y - box.lo.y;
    // Held sides also need free ice between them and the hull, at least one sphere across:
    // narrower, the hull drives elements straight into ice that cannot move, a vice no contact
    // law is meant for (seen: a 0.03 m strip, 0.66 r, beside a 0.2 m beam in 0.13 m ice squeezed
    // two spheres to an overlap of 0.5 r at 1 m/s). The physical scale is larger: the pieces the
    // bow breaks turn on edge along the hull (Lindqvist 1989's submersion term) and need about h.
    const double strip = p.edge_hold ? 2 * p.radius : 0.0;
    if (!(p.field_width > beam + 2 * (band + strip)))
      io::refuse("field_width = ", p.field_width, " m leaves no channel for the hull's beam ", beam,
                 " m between the held side bands of ", band, " m each",
                 p.edge_hold
                     ? " and a free strip one sphere across (" + io::message_number(strip) + " m) beside the hull"
                     : "",
                 "; allowed range (", beam + 2 * (band + strip), ", inf) m");
    if (!(box.lo.z < -ice_draft(p) + p.thickness && box.hi.z > -ice_draft(p)))
      io::refuse("the hull (z from ", box.lo.z, " to ", box.hi.z,
                 " m) does not cut the ice's thickness; the ice lies at z in [", -ice_draft(p), ", ",
                 p.thickness - ice_draft(p), "] m: check hull.draft and hull.depth (or the STL's axes)");
    const Layout l = layout(p, hull);
    p.check_times(end_time(p, l), p.frame_every);
    if (!(p.field_length > l.bow_in_ice))
      io::refuse("field_length = ", p.field_length, " m is not longer than the bow in the ice, ", l.bow_in_ice,
                 " m: the whole bow is never in the ice; allowed range (", l.bow_in_ice, ", inf) m");
    if (p.t_end > 0 && !(travel(p, p.t_end) > p.gap))
      io::refuse("t_end = ", p.t_end, " s: the hull travels ", travel(p, p.t_end),
                 " m by then and never reaches the ice ", p.gap, " m ahead; allowed range (", time_of_travel(p, p.gap),
                 ", inf) s at speed = ", p.speed, " m/s, or t_end = 0");
    // The design formulas' own limits (angles below 90 deg; Lindqvist: a friction the stem's
    // wedge can overcome), before the run rather than in its summary.
    try {
      (void)lindqvist(p);
      (void)riska(p);
    } catch (const std::invalid_argument& e) {
      io::refuse("the design formulas refuse this hull and ice: ", e.what(),
                 "; check hull.stem_angle and hull.entrance_angle (allowed (0, 90) deg) and structure_friction");
    }
    p.check_resume(p.output_dir, p.frame_every);
    if (p.sponge_width > 0 && !(p.sponge_width < 0.5 * (p.field_width - beam)))
      io::refuse("sponge_width = ", p.sponge_width,
                 " m: the side bands would reach the hull's path; allowed range [0, ", 0.5 * (p.field_width - beam),
                 ") m");
  }

  /// Builds the field, its held side bands and bonds, the moving hull and the water.
  template <class Config>
  static Simulation<Config> build(const Params& p) {
    using T = typename Config::scalar;
    io::validate(p);
    check(p);
    auto hull = hull_mesh(p);
    const Layout l = layout(p, hull);
    const auto sheet = level_ice::sheet(p, p, 0.0, -p.field_width / 2, p.field_length, p.field_width);
    Settings<T> s;
    s.dt = p.dt;
    s.dt_safety = p.dt_safety;
    level_ice::set_water(s, p, p);
    if (p.sponge_width > 0)
      s.water.sponge = {.width = T(p.sponge_width),
                        .rate = T(p.sponge_rate),
                        .x_lo = T(-1e6),
                        .x_hi = T(1e6),
                        .y_lo = T(-p.field_width / 2),
                        .y_hi = T(p.field_width / 2),
                        .edges = 4u | 8u};
    const double inner = p.field_width / 2 - hold_band(p);
    if (p.edge_hold == 3)
      s.boundary =
          level_ice::viscous_band<T>(p, sheet, [&](std::size_t k) { return std::abs(sheet.packing.x[k].y) > inner; },
                                     2 * p.field_length, {0, 1, 0});
    Simulation<Config> sim(s);
    const unsigned m_ice = sim.add_material(level_ice::material(p, sheet));
    const unsigned m_steel = sim.add_material(contact::steel());
    sim.set_pair(m_ice, m_steel, p.structure_friction, p.ice_restitution);
    const Index first = add_floating_sheet(sim, sheet, m_ice);
    if (p.edge_hold) {
      for (std::size_t k = 0; k < sheet.packing.size(); ++k) {
        if (!(std::abs(sheet.packing.x[k].y) > inner)) continue;
        const Index i = first + static_cast<Index>(k);
        if (p.edge_hold == 1)
          sim.make_dormant(i);
        else if (p.edge_hold == 2)
          sim.prescribe(i, true, false, true);
        else
          sim.add_to_viscous_boundary(i);
      }
    }
    level_ice::bond(sim, p, sheet);
    geometry::translate(hull, {l.midship, 0, 0});
    sim.add_wall(hull, m_steel, ship::motion<T>(p.speed, p.ramp_time, l.midship));
    sim.initialize();
    return sim;
  }

  /// The design formulas for the run's hull and ice: Lindqvist (1989) and Riska et al. (1997), N.
  static analysis::LindqvistResistance lindqvist(const Params& p) {
    const auto& h = p.hull.form;
    analysis::LindqvistParams q;
    q.length = h.length;
    q.beam = h.beam;
    q.draft = h.draft;
    q.stem_angle = h.stem_angle * math::pi<double> / 180;
    q.entrance_angle = h.entrance_angle * math::pi<double> / 180;
    q.ice_thickness = p.thickness;
    q.bending_strength = p.flexural_strength;
    q.friction = p.structure_friction;
    q.youngs_modulus = p.youngs_modulus;
    q.ice_density = p.ice_density;
    q.water_density = p.water_density;
    q.speed = p.speed;
    return analysis::lindqvist_resistance(q);
  }
  static analysis::RiskaResistance riska(const Params& p) {
    const auto& h = p.hull.form;
    analysis::RiskaParams q;
    q.length = h.length;
    q.beam = h.beam;
    q.draft = h.draft;
    q.parallel_length = h.parallel_length;
    q.bow_length = h.bow_length;
    q.stem_angle = h.stem_angle * math::pi<double> / 180;
    q.ice_thickness = p.thickness;
    q.speed = p.speed;
    return analysis::riska_resistance(q);
  }

  /// What a run records at each sample (travel, resistance, vertical force) and every break.
  struct Records {
    std::vector<double> t, distance, resistance, fz;  ///< s, m, N, N
    std::vector<analysis::BreakRecord> breaks;
  };

  /// Statistics of one run.
  struct Summary {
    std::size_t spheres = 0, bonds = 0, broken = 0;
    double dt = 0;                          ///< s
    double steady_from = 0, steady_to = 0;  ///< travel bounds of the steady window, m
    analysis::LoadStatistics resistance;    ///< over the steady window, N (empty with < 16 samples)
    std::size_t steady_samples = 0;
    double mean_fz = 0;               ///< mean vertical ice force on the hull over the window, N
    double lindqvist = 0, riska = 0;  ///< N
    /// Mean resistance over the last quarter bow length of travel when that lies wholly after
    /// the foremost point has left the field, N; NaN otherwise.
    double after_exit_mean = std::numeric_limits<double>::quiet_NaN();
    /// Share of the breaks farther than 2 Lc from the hull's surface when they broke (Lc of the
    /// design-code inputs): damage far from the ship is no part of its resistance.
    double far_field_fraction = 0;
    double lc = 0;  ///< m
    double wall_s = 0, simulated_s = 0;
    double stopped_at = 0;  ///< > 0: stopped by wall_limit at this time, a checkpoint saved
  };

  /// Share of `breaks` farther than `limit` from the hull's surface at their time (the hull mesh
  /// in its own axes, its origin at world x = midship + travel(t)).
  static double far_field_fraction(const std::vector<analysis::BreakRecord>& breaks, const geometry::TriangleMesh& hull,
                                   const Params& p, double midship, double limit) {
    if (breaks.empty()) return 0;
    const auto box = geometry::bounding_box(hull);
    std::size_t far = 0;
    for (const auto& b : breaks) {
      const math::Vec3<double> q{b.x - midship - travel(p, b.t), b.y, b.z};
      // Outside the box grown by the limit: far without a triangle test.
      const double dx = std::max({box.lo.x - q.x, 0.0, q.x - box.hi.x});
      const double dy = std::max({box.lo.y - q.y, 0.0, q.y - box.hi.y});
      const double dz = std::max({box.lo.z - q.z, 0.0, q.z - box.hi.z});
      bool near = dx * dx + dy * dy + dz * dz <= limit * limit;
      if (near) {
        near = false;
        for (const auto& tri : hull.triangles) {
          const auto c =
              shapes::closest_point_on_triangle(q, hull.vertices[tri[0]], hull.vertices[tri[1]], hull.vertices[tri[2]]);
          if (math::norm2(c.point - q) <= limit * limit) {
            near = true;
            break;
          }
        }
      }
      far += !near;
    }
    return double(far) / double(breaks.size());
  }

  /// The statistics of a run's records (the steady window by travel, the exit, the far field).
  static Summary summarise(const Records& r, const Params& p, const geometry::TriangleMesh& hull) {
    const Layout l = layout(p, hull);
    Summary out;
    out.steady_from = l.steady_from;
    out.steady_to = l.steady_to;
    out.lc = characteristic_length(p);
    std::vector<double> steady;
    double fz = 0;
    for (std::size_t k = 0; k < r.t.size(); ++k)
      if (r.distance[k] >= l.steady_from && r.distance[k] <= l.steady_to) {
        steady.push_back(r.resistance[k]);
        fz += r.fz[k];
      }
    out.steady_samples = steady.size();
    if (steady.size() >= 16) {
      out.resistance = analysis::load_statistics(steady);
      out.mean_fz = fz / double(steady.size());
    }
    if (!r.distance.empty()) {
      const double d_end = r.distance.back(), d0 = d_end - 0.25 * p.hull.form.bow_length;
      if (d0 > l.steady_to) {
        double sum = 0;
        std::size_t n = 0;
        for (std::size_t k = 0; k < r.t.size(); ++k)
          if (r.distance[k] >= d0) {
            sum += r.resistance[k];
            ++n;
          }
        if (n) out.after_exit_mean = sum / double(n);
      }
    }
    out.far_field_fraction = far_field_fraction(r.breaks, hull, p, l.midship, 2 * out.lc);
    out.lindqvist = lindqvist(p).total;
    out.riska = riska(p).total;
    return out;
  }

  /// Keys a resumed run may change: how long and how it runs, not what it simulates.
  static bool run_control(const std::string& key) { return RunParams::run_control(key); }

  /// Runs to t_end (end_time) writing resistance.csv, breaks.csv and VTK frames into output_dir;
  /// a resumed run continues from output_dir/checkpoint.bin with the records up to it.
  template <class Sim>
  static Summary run(Sim& sim, const Params& p, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    const fs::path dir = p.output_dir;
    const auto hull = hull_mesh(p);
    const Layout l = layout(p, hull);
    const double t_end = end_time(p, l);
    const std::string allowed = RunParams::run_control_keys;
    probes::start_or_resume(sim, p, dir, p.resume, t_end, run_control, allowed, log);
    std::vector<std::vector<double>> kept_rows, kept_breaks;
    if (p.resume) {
      const auto samples = sim.step_count() / interval_steps(p.sample_every, double(sim.dt()));
      kept_rows = probes::records_until(dir / "resistance.csv", double(sim.time()), samples);
      kept_breaks = probes::records_until(dir / "breaks.csv", double(sim.time()), sim.broken_bond_count());
    }
    probes::write_params(dir, p);
    log << "ship in level ice: " << sim.size() << " spheres, " << sim.bond_count() << " bonds, " << p.packing.packing
        << " packing, h = " << p.thickness << " m, Lc = " << characteristic_length(p) << " m; hull "
        << (p.hull.stl.empty() ? std::string("generated") : p.hull.stl) << ", " << hull.triangles.size()
        << " triangles, at " << p.speed << " m/s\n  dt = " << sim.dt() << " s (critical " << sim.critical_time_step()
        << " s, " << sim.time_step_limit() << "); steady window from " << l.steady_from << " m to " << l.steady_to
        << " m of travel; t_end = " << t_end << " s\n";
    if (p.resume) log << "resumed at t = " << sim.time() << " s (step " << sim.step_count() << ")\n";
    auto columns = ship::load_columns();
    columns.insert(columns.end(), {"broken_bonds", "kinetic_energy"});
    auto rows = io::CsvWriter::rewrite(dir / "resistance.csv", columns, kept_rows);
    auto breaks = io::CsvWriter::rewrite(dir / "breaks.csv", {"t", "x", "y", "z", "mode", "i", "j"}, kept_breaks);
    Records records;
    auto note_row = [&](const std::vector<double>& row) {
      records.t.push_back(row[0]);
      records.distance.push_back(row[1]);
      records.fz.push_back(row[4]);
      records.resistance.push_back(row[8]);
    };
    auto note_break = [&](const std::vector<double>& row) {
      records.breaks.push_back({row[0], row[1], row[2], row[3], int(row[4])});
    };
    for (const auto& row : kept_rows) note_row(row);
    for (const auto& row : kept_breaks) note_break(row);
    probes::BreakLog break_probe{p.sample_every, [&](const auto& b) {
                                   const std::vector<double> row{
                                       double(b.time),      double(b.point.x), double(b.point.y), double(b.point.z),
                                       double(int(b.mode)), double(b.i),       double(b.j)};
                                   breaks.row(row);
                                   note_break(row);
                                 }};
    // The ice's force on the hull, N, and its moment about the midship waterline point, N m
    // (ship::load_row), then the broken bonds and the ice's kinetic energy, J.
    probes::Every load_probe{p.sample_every, [&](Sim& s, const RunClock&) {
                               auto row = ship::load_row(s, p.speed, p.ramp_time);
                               const auto e = s.energies();
                               row.push_back(double(s.broken_bond_count()));
                               row.push_back(double(e.kinetic_translation + e.kinetic_rotation));
                               rows.row(row);
                               note_row(row);
                             }};
    probes::Progress progress(log, t_end);
    probes::Checkpoints checkpoints{.path = dir / "checkpoint.bin",
                                    .seconds = p.sample_every,
                                    .checkpoint_every = p.checkpoint_every,
                                    .wall_limit = p.wall_limit,
                                    .flush =
                                        [&] {
                                          rows.flush();
                                          breaks.flush();
                                        },
                                    .run = probes::physics_parameters(p, run_control)};
    probes::Frames frames(dir / "vtk", p.frame_every);
    // First of the probes: a run going wrong stops before that step's records and checkpoint,
    // its kinetic energy held to 1e3 x that of the whole field moving at the ship's speed.
    const double ice_mass = p.ice_density * p.thickness * p.field_length * p.field_width;
    probes::Guard guard(p.sample_every, {.reference_energy = 0.5 * ice_mass * p.speed * p.speed});
    const RunOutcome run = run_until(sim, t_end, guard, break_probe, load_probe, progress, checkpoints, frames);
    rows.flush();
    breaks.flush();
    Summary out = summarise(records, p, hull);
    out.spheres = sim.size();
    out.bonds = sim.bond_count();
    out.broken = sim.broken_bond_count();
    out.dt = double(sim.dt());
    out.wall_s = run.wall_s;
    out.simulated_s = run.simulated_s;
    out.stopped_at = run.stopped ? double(sim.time()) : 0.0;
    return out;
  }
};

}  // namespace icedem::scenarios
