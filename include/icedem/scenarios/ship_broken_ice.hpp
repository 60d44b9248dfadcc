// SPDX-License-Identifier: MIT
// A ship at constant speed through broken ice (source paper sec. 3.2, Figs. 13-14): the hull of
// the ship scenarios (scenarios/ship.hpp) a wall with prescribed motion, the Voronoi floes of
// the broken-ice scenarios (scenarios/broken_ice.hpp) at rest in still water; the resistance
// history and its mean over the steady window, whose growth with speed the study fits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "icedem/analysis/statistics.hpp"
#include "icedem/engine/run.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/params.hpp"
#include "icedem/probes/basic.hpp"
#include "icedem/probes/checkpoints.hpp"
#include "icedem/probes/frames.hpp"
#include "icedem/probes/guard.hpp"
#include "icedem/probes/progress.hpp"
#include "icedem/scenarios/broken_ice.hpp"
#include "icedem/scenarios/run_params.hpp"
#include "icedem/scenarios/ship.hpp"

namespace icedem::scenarios {

/// Ship in broken ice. Coordinates as ShipLevelIce: x along the ship's course, z up, still
/// water at z = 0 (no current). The floes (broken_ice::) cover x in [0, field_length],
/// |y| <= field_width / 2, at rest at their level draft, with open water all round. The hull
/// (ship::Hull; x forward, origin midship on the waterline) moves in +x at `speed`, reached from
/// rest over ramp_time (ship::motion); at t = 0 its foremost point within the floes' thickness
/// lies `gap` before the field's near edge x = 0. The ice load is the floes' summed contact
/// force on the hull (wall 0); the resistance is -Fx, positive against the course.
///
/// The steady window (ship::layout): from the travel at which the whole bow is in the ice (the
/// shoulder at the near edge, gap + bow_in_ice) to the travel at which the foremost point
/// reaches the far edge (gap + field_length). The floes the bow pushes ahead leave the field
/// with it; after the window the record is of a hull in the channel it made.
///
/// What the model leaves out: floes never break (sec. 3.2's floes do not either), and the hull
/// meets a floe only at its core's vertices dilated by r (shapes::DilatedPolyhedron's wall
/// spheres): the stem's edge between two vertices of a floe's side is not felt until the bow's
/// flanks reach a vertex.
struct ShipBrokenIce {
  /// Every parameter with default, unit and range (io/params.hpp). The defaults: the model-basin
  /// floes of BrokenIceCone (5 cm, 0.2 m, C = 0.6) in a 1.3 m x 0.9 m field, 29 floes, met by
  /// ShipLevelIce's CPU model hull (2.4 m x 0.45 m, 30 deg stem) at 0.5 m/s: a steady window of
  /// 0.84 m of travel (1.7 s), a few minutes on one core (docs/ship-broken/README.md). The
  /// floes' pair contacts take most of a step (80 %, perf), so a run's cost grows with the floes.
  /// Long runs go on in parts (LongRunParams: checkpoint_every, wall_limit, resume).
  struct Params : broken_ice::IceParams, LongRunParams {
    ship::Hull hull;
    /// Ice field along the course, m: the steady window is field_length - bow_in_ice of travel
    /// (0.46 m of bow in 5 cm ice for the default hull).
    double field_length = 1.3;
    double field_width = 0.9;  ///< ice field across the course, m (2 beams of the default hull)
    double speed = 0.5;        ///< ship speed, m/s
    double ramp_time = 0.2;    ///< the hull reaches its speed from rest over this time, s
    double gap = 0.05;         ///< foremost point of the hull (within the floes' thickness) to the field, m
    // run
    double dt = 0.0;              ///< s; 0 = dt_safety x critical
    double dt_safety = 0.3;       ///< fraction of the critical step, -
    double sample_every = 0.002;  ///< load sampling interval, s (a floe's impact lasts pi sqrt(m / kn), ~10 ms)
    double t_end = 0.0;           ///< s; 0 = until the stem has left the field by 0.3 bow lengths
    /// VTK frame interval, s; 0 = no frames. Each frame (output_dir/vtk, io::FrameWriter): the
    /// floes' cores as polygons (floes.pvd; their dilation r a cell field) and the hull's
    /// triangles (wall0.pvd), as the paper's Fig. 13.
    double frame_every = 0.0;
    std::string output_dir = "out/ship_broken_ice";

    template <class V>
    void describe(V& v) {
      describe_floes(v);
      v("field_length", field_length, "m", io::above(0.0), "field length along the course");
      v("field_width", field_width, "m", io::above(0.0), "field width across the course");
      describe_water(v);
      describe_contacts(v);
      v.group("hull", hull);
      v("speed", speed, "m/s", io::above(0.0).upto(20.0), "ship speed");
      v("ramp_time", ramp_time, "s", io::at_least(0.0), "the hull reaches its speed from rest over this time");
      v("gap", gap, "m", io::at_least(0.0), "initial clearance between the hull and the field's near edge");
      v("dt", dt, "s", io::at_least(0.0), "time step (0 = automatic)");
      v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
      v("sample_every", sample_every, "s", io::above(0.0), "load sampling interval");
      v("t_end", t_end, "s", io::at_least(0.0),
        "simulated time (0 = until the foremost point is 0.3 bow lengths past the far edge)");
      LongRunParams::describe(v);
      v("frame_every", frame_every, "s", io::at_least(0.0), "VTK frame interval (0 = none)");
      v("output_dir", output_dir, "", "output folder");
    }
  };

  /// Fewest samples the steady window must hold for its statistics (as ShipLevelIce's summary).
  static constexpr std::size_t min_window_samples = 16;

  /// The floes' slab: z from -draft to h - draft, m (broken_ice::draft).
  static double ice_bottom(const Params& p) { return -broken_ice::draft(p); }
  static double ice_top(const Params& p) { return p.thickness - broken_ice::draft(p); }
  /// The hull mesh in its own axes (ship::hull_mesh: generated or hull.stl).
  static geometry::TriangleMesh hull_mesh(const Params& p) { return ship::hull_mesh(p.hull); }
  /// The hull against the field at t = 0 and the steady window's travels, m (ship::layout).
  static ship::Layout layout(const Params& p, const geometry::TriangleMesh& hull) {
    return ship::layout(p.hull, hull, ice_bottom(p), ice_top(p), p.gap, p.field_length);
  }
  /// Travel by time t, m, and the time of travel d, s (ship::travel, ship::time_of_travel).
  static double travel(const Params& p, double t) { return ship::travel(p.speed, p.ramp_time, t); }
  static double time_of_travel(const Params& p, double d) { return ship::time_of_travel(p.speed, p.ramp_time, d); }
  /// t_end in use: the parameter, or (0) the time the hull has travelled Layout::exit_end, s.
  static double end_time(const Params& p, const ship::Layout& l) {
    return p.t_end > 0 ? p.t_end : time_of_travel(p, l.exit_end);
  }
  /// The steady window in time, s: from reaching steady_from to reaching steady_to or t_end.
  static std::pair<double, double> window_times(const Params& p, const ship::Layout& l) {
    return {time_of_travel(p, l.steady_from), std::min(time_of_travel(p, l.steady_to), end_time(p, l))};
  }

  /// Checks no single range can express; refused (io::ParameterError naming the key and its
  /// allowed range) before any work starts.
  static void check(const Params& p) {
    auto fail = [](const std::string& m) { throw io::ParameterError(m); };
    auto num = [](double x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", x);
      return std::string(b);
    };
    if (!(p.ice_density < p.water_density))
      fail("ice_density = " + num(p.ice_density) + " kg/m^3 must be below water_density = " + num(p.water_density) +
           " kg/m^3 for the floes to float; allowed range (0, water_density)");
    const auto hull = hull_mesh(p);
    const auto box = geometry::bounding_box(hull);
    const double beam = box.hi.y - box.lo.y;
    // The hull must fit in the field, or some of its bow meets open water only.
    if (!(p.field_width > beam))
      fail("field_width = " + num(p.field_width) + " m: the hull's beam " + num(beam) +
           " m does not fit in the field; allowed range (" + num(beam) + ", inf) m");
    if (!(box.lo.z < ice_top(p) && box.hi.z > ice_bottom(p)))
      fail("the hull (z from " + num(box.lo.z) + " to " + num(box.hi.z) +
           " m) does not cut the floes' thickness; the floes lie at z in [" + num(ice_bottom(p)) + ", " +
           num(ice_top(p)) + "] m: check hull.draft and hull.depth (or the STL's axes)");
    const ship::Layout l = layout(p, hull);
    // The bow must be wholly in the ice before its foremost point leaves the field.
    if (!(p.field_length > l.bow_in_ice))
      fail("field_length = " + num(p.field_length) + " m is not longer than the bow in the ice, " + num(l.bow_in_ice) +
           " m: the bow leaves the field before the steady window opens; allowed range (" + num(l.bow_in_ice) +
           ", inf) m");
    const double t_end = end_time(p, l);
    if (!(p.sample_every < t_end))
      fail("sample_every = " + num(p.sample_every) + " s gives no record before t_end = " + num(t_end) +
           " s; allowed range (0, " + num(t_end) + ") s");
    if (p.dt > 0 && !(t_end / p.dt <= double(max_run_steps)))
      fail("dt = " + num(p.dt) + " s needs more steps to t_end = " + num(t_end) +
           " s than a run can count; allowed range [" + num(t_end / double(max_run_steps)) + ", critical] s, or 0");
    const auto [w0, w1] = window_times(p, l);
    const double need = double(min_window_samples) * p.sample_every;  // s of window
    if (!(w1 - w0 >= need)) {
      if (p.t_end > 0 && p.t_end < time_of_travel(p, l.steady_to))
        fail("t_end = " + num(p.t_end) + " s leaves " + num(std::max(0.0, w1 - w0)) +
             " s of the steady window (it opens at " + num(w0) + " s), fewer than " +
             std::to_string(min_window_samples) + " samples of sample_every = " + num(p.sample_every) +
             " s; allowed range [" + num(w0 + need) + ", inf) s, or t_end = 0");
      fail("field_length = " + num(p.field_length) + " m gives a steady window of " + num(w1 - w0) +
           " s (from the whole bow in the ice to the stem at the far edge), fewer than " +
           std::to_string(min_window_samples) + " samples of sample_every = " + num(p.sample_every) +
           " s; allowed range [" + num(l.bow_in_ice + need * p.speed) + ", inf) m, or a smaller sample_every");
    }
    if (p.frame_every > t_end)
      io::refuse("frame_every = ", p.frame_every, " s gives no frame after the first before t_end = ", t_end,
                 " s; allowed range (0, ", t_end, "] s, or 0 for no frames");
    p.check_resume(p.output_dir, p.frame_every);
    broken_ice::check_field(p, p.field_length, p.field_width, p.speed, "speed", "hull");
  }

  /// Builds the floes at rest at their draft (the field's near edge at x = 0), the moving hull
  /// (wall 0) and still water.
  template <class Config>
  static Simulation<Config> build(const Params& p) {
    using T = typename Config::scalar;
    using Shape = typename Config::shape;
    io::validate(p);
    check(p);
    auto hull = hull_mesh(p);
    const ship::Layout l = layout(p, hull);
    broken_ice::check_field_memory<Simulation<Config>>(p, p.field_length, p.field_width, hull);
    auto set = broken_ice::floes<Shape>(p, broken_ice::field(p, p.field_length, p.field_width), 0.0);
    Settings<T> s;
    s.dt = T(p.dt);
    s.dt_safety = T(p.dt_safety);
    broken_ice::set_water(s, p, math::Vec3<T>{});
    Simulation<Config> sim(s);
    const auto m = broken_ice::add_materials(sim, p);
    broken_ice::add_floes(sim, std::move(set), m.ice, {0, 0, 0});
    geometry::translate(hull, {l.midship, 0, 0});
    sim.add_wall(hull, m.steel, ship::motion<T>(p.speed, p.ramp_time, l.midship));
    sim.initialize();
    return sim;
  }

  /// What a run keeps of each sample for its summary: time, travel, resistance, vertical force.
  struct Records {
    std::vector<double> t, distance, resistance, fz;  ///< s, m, N, N
  };

  /// Statistics of one run.
  struct Summary {
    std::size_t floes = 0;
    /// The field's dilated floe area over its area, -: the parameter, met by construction
    /// (broken_ice::field; tests/physics/test_broken_ice.cpp measures it to 1e-9).
    double concentration = 0;
    /// The floes' summed mass over the field's area, kg/m^2: a little below rho_i h C, as the
    /// dilated floe's top and bottom edges are rounded (radius r) where its footprint's prism is not.
    double mass_per_area = 0;
    double dt = 0;                          ///< s
    double first_contact = -1;              ///< time of the first sample with a load, s (-1: none)
    double first_contact_travel = 0;        ///< m
    double steady_from = 0, steady_to = 0;  ///< travel bounds of the steady window, m
    double window_t0 = 0, window_t1 = 0;    ///< its times, s (t1: steady_to or t_end)
    std::size_t steady_samples = 0;
    analysis::LoadStatistics resistance;  ///< over the steady window, N (empty with too few samples)
    /// Standard error of the window's mean resistance, N, by batch means (batch_error).
    double mean_error = 0;
    double mean_fz = 0;  ///< mean vertical ice force on the hull over the window, N
    double wall_s = 0, simulated_s = 0;
    std::uint64_t steps = 0;
    double stopped_at = 0;  ///< > 0: stopped by wall_limit at this time, s, a checkpoint saved
  };

  /// Batches of the window for the standard error of its mean.
  static constexpr std::size_t error_batches = 8;
  /// Standard error of the mean of x by batch means (Flyvbjerg & Petersen 1989, J. Chem. Phys.
  /// 91, 461): x cut into error_batches contiguous batches, sqrt(sum (m_k - M)^2 / (B (B - 1)))
  /// over their means m_k. The samples of a load record are correlated over a floe's impact
  /// and more, so the naive std / sqrt(n) would be too small; batches several events long are
  /// nearly independent (here 0.1-0.3 s of travel each).
  static double batch_error(const std::vector<double>& x) {
    const std::size_t b = error_batches, n = x.size();
    if (n < b) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> m(b, 0.0);
    double all = 0;
    for (std::size_t k = 0; k < b; ++k) {
      const std::size_t lo = k * n / b, hi = (k + 1) * n / b;
      for (std::size_t i = lo; i < hi; ++i) m[k] += x[i];
      m[k] /= double(hi - lo);
      all += m[k];
    }
    all /= double(b);
    double ss = 0;
    for (double v : m) ss += (v - all) * (v - all);
    return std::sqrt(ss / double(b * (b - 1)));
  }

  /// The steady window's statistics of a run's records.
  static Summary summarise(const Records& r, const Params& p, const ship::Layout& l) {
    Summary out;
    out.steady_from = l.steady_from;
    out.steady_to = l.steady_to;
    std::tie(out.window_t0, out.window_t1) = window_times(p, l);
    std::vector<double> steady;
    double fz = 0;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      if (out.first_contact < 0 && (r.resistance[k] != 0 || r.fz[k] != 0)) {
        out.first_contact = r.t[k];
        out.first_contact_travel = r.distance[k];
      }
      if (r.distance[k] >= l.steady_from && r.distance[k] <= l.steady_to) {
        steady.push_back(r.resistance[k]);
        fz += r.fz[k];
      }
    }
    out.steady_samples = steady.size();
    if (steady.size() >= min_window_samples) {
      out.resistance = analysis::load_statistics(steady);
      out.mean_error = batch_error(steady);
      out.mean_fz = fz / double(steady.size());
    }
    return out;
  }

  /// Keys a resumed run may change: how long and how it runs, not what it simulates.
  static bool run_control(const std::string& key) { return LongRunParams::run_control(key); }

  /// Runs to t_end (end_time) writing loads.csv (ship::load_columns and the ice's kinetic
  /// energy, J), params.cfg and, with frame_every, VTK frames into output_dir; returns the
  /// statistics of the steady window. With checkpoint_every or wall_limit it saves
  /// output_dir/checkpoint.bin at sample times (probes::Checkpoints; at wall_limit it then stops,
  /// Summary::stopped_at); a resumed run (resume = 1) continues from it bit for bit, loads.csv
  /// kept up to it and continued, refused before any work when its parameters differ from those
  /// of the run that wrote it in any key but LongRunParams::run_control_keys.
  template <class Sim>
  static Summary run(Sim& sim, const Params& p, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    const fs::path dir = p.output_dir;
    const auto hull = hull_mesh(p);
    const ship::Layout l = layout(p, hull);
    const double t_end = end_time(p, l);
    const std::string allowed = LongRunParams::run_control_keys;
    probes::start_or_resume(sim, p, dir, p.resume, t_end, run_control, allowed, log);
    std::vector<std::vector<double>> kept_rows;
    if (p.resume) {
      const auto samples = sim.step_count() / interval_steps(p.sample_every, double(sim.dt()));
      kept_rows = probes::records_until(dir / "loads.csv", double(sim.time()), samples);
    }
    probes::write_params(dir, p);
    log << "ship in broken ice: " << sim.size() << " floes, h = " << p.thickness
        << " m, r = " << broken_ice::dilation(p) << " m, C = " << p.concentration << "; hull "
        << (p.hull.stl.empty() ? std::string("generated") : p.hull.stl) << ", " << hull.triangles.size()
        << " triangles, at " << p.speed << " m/s\n  dt = " << sim.dt() << " s (critical " << sim.critical_time_step()
        << " s, " << sim.time_step_limit() << "); steady window from " << l.steady_from << " m to " << l.steady_to
        << " m of travel; t_end = " << t_end << " s\n";
    if (p.resume) log << "resumed at t = " << sim.time() << " s (step " << sim.step_count() << ")\n";
    auto columns = ship::load_columns();
    columns.push_back("kinetic_energy");
    auto loads = io::CsvWriter::rewrite(dir / "loads.csv", columns, kept_rows);
    Records records;
    auto note_row = [&](const std::vector<double>& row) {
      records.t.push_back(row[0]);
      records.distance.push_back(row[1]);
      records.fz.push_back(row[4]);
      records.resistance.push_back(row[8]);
    };
    for (const auto& row : kept_rows) note_row(row);
    probes::Every load_probe{p.sample_every, [&](Sim& s, const RunClock&) {
                               auto row = ship::load_row(s, p.speed, p.ramp_time);
                               const auto e = s.energies();
                               row.push_back(double(e.kinetic_translation + e.kinetic_rotation));
                               loads.row(row);
                               note_row(row);
                             }};
    probes::Progress progress(log, t_end);
    // First of the probes: a run going wrong stops before that step's records, its kinetic
    // energy held to 1e3 x that of the whole field moving at the ship's speed.
    const double ice_mass = broken_ice::ice_mass(p, p.field_length, p.field_width);
    probes::Guard guard(p.sample_every, {.reference_energy = 0.5 * ice_mass * p.speed * p.speed});
    probes::Checkpoints checkpoints{.path = dir / "checkpoint.bin",
                                    .seconds = p.sample_every,
                                    .checkpoint_every = p.checkpoint_every,
                                    .wall_limit = p.wall_limit,
                                    .flush = [&] { loads.flush(); },
                                    .run = probes::physics_parameters(p, run_control)};
    probes::Frames frames(dir / "vtk", p.frame_every);
    const RunOutcome r = run_until(sim, t_end, guard, load_probe, progress, checkpoints, frames);
    loads.flush();
    Summary out = summarise(records, p, l);
    out.floes = sim.size();
    double mass = 0;
    for (Index i = 0; i < sim.size(); ++i) mass += double(sim.mass(i));
    out.mass_per_area = mass / (p.field_length * p.field_width);
    out.concentration = p.concentration;
    out.dt = double(sim.dt());
    out.wall_s = r.wall_s;
    out.simulated_s = r.simulated_s;
    out.steps = sim.step_count();
    out.stopped_at = r.stopped ? double(sim.time()) : 0.0;
    return out;
  }
};

}  // namespace icedem::scenarios
