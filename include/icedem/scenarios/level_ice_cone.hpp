// SPDX-License-Identifier: MIT
// Level ice drifting against an upward-breaking conical platform leg (source paper sec. 3.1).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/analysis/design_codes.hpp"
#include "icedem/analysis/spectrum.hpp"
#include "icedem/analysis/statistics.hpp"
#include "icedem/core/simulation.hpp"
#include "icedem/geometry/generators.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/frames.hpp"
#include "icedem/io/params.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/io/progress.hpp"
#include "icedem/scenarios/ice_sheet.hpp"

namespace icedem::scenarios {

/// Level ice against a cone. Coordinates: cone axis on z through the origin, still water at
/// z = 0, the sheet's front edge `gap` in front of the waterline circle at +x, drifting in -x.
struct LevelIceCone {
  /// Every parameter with default, unit and range (io/params.hpp). The defaults are sized for
  /// the README's main job: a model-scale sheet that breaks against the cone within a few
  /// minutes on 2 CPU cores. Full-scale JZ20-2-like values: see README.
  struct Params {
    // ice sheet
    double thickness = 0.15;          ///< m
    double sheet_length = 1.2;        ///< m, along the drift
    double sheet_width = 1.0;         ///< m
    double radius = 0.02;             ///< sphere radius, m (4 HCP layers through the default thickness)
    double ice_density = 910.0;       ///< kg/m^3
    // Bonds of model ice calibrated in the virtual laboratory at D/h = 0.267 (4 layers):
    //   ice_calibration youngs_modulus=83.3e6 compressive_strength=166.7e3 flexural_strength=50e3 d_over_l=0.26667
    // (Froude-scaled Bohai ice: E/sigma_f = 1667, sigma_c/sigma_f = 3.33; docs/ice-laboratory.md).
    double bond_modulus = 143.98e6;   ///< parallel-bond modulus E_b, Pa
    double stiffness_ratio = 2.5;     ///< kn / ks
    double radius_multiplier = 1.0;   ///< bond radius / sphere radius
    double tensile_strength = 28.02e3;  ///< bond tensile strength, Pa
    double shear_strength = 127.93e3;   ///< bond shear strength, Pa
    double ice_friction = 0.1;        ///< ice-ice, -
    double ice_restitution = 0.3;     ///< -
    double drift_speed = 0.5;         ///< m/s
    double gap = 0.005;               ///< sheet front to cone face at the sheet bottom, m
    // A sheet that meets the rigid cone at full speed sends a stress wave of about rho c v
    // (135 kPa for the default ice at 0.5 m/s, five times the bond tensile strength) that
    // shatters a small sheet: the drive and the current start from rest instead, close to the
    // cone, so contact begins slowly.
    double ramp_time = 0.5;           ///< the drift and the current rise linearly from 0 to drift_speed, s
    // The drive: the sheet's last two rows move at the drift speed. Held rigidly (0) they also
    // clamp the sheet vertically, a wall for flexural waves; pushed (1) they hold only the
    // horizontal velocity and heave and turn with the ice, like the floe behind them.
    int drive_free_heave = 0;         ///< 0 = rigid rear rows, 1 = rear rows pushed horizontally only
    // cone
    double diameter = 0.5;            ///< waterline diameter D, m
    double cone_angle = 60.0;         ///< from the horizontal, deg
    double neck_diameter = 0.25;      ///< m
    double structure_friction = 0.12; ///< ice-steel, -
    int segments = 48;                ///< facets around the cone
    // water
    double water_density = 1025.0;    ///< kg/m^3
    double drag_coefficient = 0.5;    ///< -
    // run
    double t_end = 2.0;               ///< simulated time, s
    double dt = 0.0;                  ///< s; 0 = dt_safety x critical
    double dt_safety = 0.4;           ///< fraction of the critical step (power-iteration estimate of the bonded sheet), -
    double sample_every = 1e-3;       ///< load sampling interval, s
    double frame_every = 0.1;         ///< VTK frame interval, s; 0 = no frames
    std::string output_dir = "out/cone";
    // Long runs in parts: a checkpoint (output_dir/checkpoint.bin) at sample times; a run that
    // reaches wall_limit saves one and stops; resume = 1 continues from it bit for bit (the
    // records up to it are kept), and t_end may be raised to run on.
    double checkpoint_every = 0.0;    ///< simulated s between checkpoints; 0 = only at wall_limit
    double wall_limit = 0.0;          ///< wall s after which the run saves a checkpoint and stops; 0 = none
    int resume = 0;                   ///< 1 = continue from output_dir/checkpoint.bin
    // design-code inputs: macro properties of the DEM ice (from the virtual laboratory)
    // What the calibration achieved with the bonds above (bending E on the nominal section).
    double flexural_strength = 49.24e3;  ///< sigma_f for ISO 19906 and Ralston, Pa
    double youngs_modulus = 80.48e6;     ///< E for the ISO characteristic length, Pa
    double rubble_height = 0.0;       ///< ISO hr; 0 for a narrow cone that clears its ice, m

    template <class V>
    void describe(V& v) {
      v("thickness", thickness, "m", io::above(0.0).upto(10.0), "level ice thickness h");
      v("sheet_length", sheet_length, "m", io::above(0.0), "sheet length along the drift");
      v("sheet_width", sheet_width, "m", io::above(0.0), "sheet width across the drift");
      v("radius", radius, "m", io::above(0.0).upto(1.0), "sphere radius");
      v("ice_density", ice_density, "kg/m^3", io::above(0.0), "ice density");
      v("bond_modulus", bond_modulus, "Pa", io::above(0.0), "parallel-bond modulus");
      v("stiffness_ratio", stiffness_ratio, "-", io::above(0.0), "bond normal/shear stiffness ratio");
      v("radius_multiplier", radius_multiplier, "-", io::above(0.0).upto(1.0), "bond radius / sphere radius");
      v("tensile_strength", tensile_strength, "Pa", io::above(0.0), "bond tensile strength");
      v("shear_strength", shear_strength, "Pa", io::above(0.0), "bond shear strength");
      v("ice_friction", ice_friction, "-", io::at_least(0.0), "ice-ice friction coefficient");
      v("ice_restitution", ice_restitution, "-", io::above(0.0).upto(1.0), "ice-ice restitution");
      v("drift_speed", drift_speed, "m/s", io::above(0.0).upto(10.0), "ice drift speed");
      v("gap", gap, "m", io::at_least(0.0), "initial gap between sheet bottom and cone face");
      v("ramp_time", ramp_time, "s", io::at_least(0.0), "drift and current rise from rest over this time (0 = start at speed)");
      v("drive_free_heave", drive_free_heave, "-", io::at_least(0).upto(1),
        "0 = rigid driven rear rows, 1 = rear rows pushed horizontally, free to heave and turn");
      v("diameter", diameter, "m", io::above(0.0), "cone waterline diameter D");
      v("cone_angle", cone_angle, "deg", io::above(0.0).below(90.0), "cone angle from the horizontal");
      v("neck_diameter", neck_diameter, "m", io::above(0.0), "neck diameter above the cone");
      v("structure_friction", structure_friction, "-", io::at_least(0.0), "ice-structure friction");
      v("segments", segments, "-", io::at_least(8).upto(1024), "facets around the cone");
      v("water_density", water_density, "kg/m^3", io::above(0.0), "water density");
      v("drag_coefficient", drag_coefficient, "-", io::at_least(0.0), "drag coefficient");
      v("t_end", t_end, "s", io::above(0.0), "simulated time");
      v("dt", dt, "s", io::at_least(0.0), "time step (0 = automatic)");
      v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
      v("sample_every", sample_every, "s", io::above(0.0), "load sampling interval");
      v("frame_every", frame_every, "s", io::at_least(0.0), "VTK frame interval (0 = none)");
      v("output_dir", output_dir, "", "output folder");
      v("checkpoint_every", checkpoint_every, "s", io::at_least(0.0), "simulated time between checkpoints (0 = only at wall_limit)");
      v("wall_limit", wall_limit, "s", io::at_least(0.0), "wall time after which the run saves a checkpoint and stops (0 = none)");
      v("resume", resume, "-", io::at_least(0).upto(1), "1 = continue from output_dir/checkpoint.bin");
      v("flexural_strength", flexural_strength, "Pa", io::above(0.0), "sigma_f for the design codes");
      v("youngs_modulus", youngs_modulus, "Pa", io::above(0.0), "ice E for the design codes");
      v("rubble_height", rubble_height, "m", io::at_least(0.0), "ISO 19906 rubble height");
    }
  };

  /// Geometric checks that no single range can express; refused before any work starts.
  static void check(const Params& p) {
    auto fail = [](const std::string& m) { throw io::ParameterError(m); };
    if (p.neck_diameter >= p.diameter)
      fail("neck_diameter = " + std::to_string(p.neck_diameter) + " m must be below diameter = " +
           std::to_string(p.diameter) + " m (allowed range (0, diameter))");
    // Three HCP layers need h >= 2 r (1 + 2 sqrt(2/3)) = 5.27 r.
    if (hcp_layers(p.thickness, p.radius) < 3)
      fail("thickness = " + std::to_string(p.thickness) + " m gives fewer than 3 HCP layers of radius " +
           std::to_string(p.radius) + " m; allowed range [" + std::to_string(2 * p.radius * (1 + 2 * std::sqrt(2.0 / 3.0))) +
           ", 10] m (flexure needs several particles through the thickness, NRL report AD1096644)");
    if (p.sheet_width < p.diameter)
      fail("sheet_width = " + std::to_string(p.sheet_width) + " m is narrower than the cone diameter " +
           std::to_string(p.diameter) + " m: the sheet would not load the whole structure; allowed range [diameter, inf)");
    const double travel = drift_distance(p, p.t_end);
    if (travel <= p.gap)
      fail("the ice sheet does not reach the structure: its drift by t_end, drift_speed x (t_end - ramp_time / 2) = " +
           std::to_string(travel) + " m, is not above gap = " + std::to_string(p.gap) + " m");
    if (p.resume && p.frame_every > 0)
      fail("resume = 1 with frame_every = " + std::to_string(p.frame_every) +
           " s: a resumed run does not continue the VTK frame series; allowed: frame_every = 0 when resuming");
    if (p.sheet_length < 8 * p.radius)
      fail("sheet_length = " + std::to_string(p.sheet_length) + " m must be at least 8 radii");
    // The two driven rear rows (4 radii) are rigid: they must not reach the cone face.
    const double reach = p.sheet_length - 4 * p.radius + p.gap;
    if (travel >= reach)
      fail("the drift by t_end, " + std::to_string(travel) + " m, would drive the rigid rear rows of the sheet into "
           "the cone; allowed range (gap, sheet_length - 4 radius + gap) = (" + std::to_string(p.gap) + ", " +
           std::to_string(reach) + ") m");
  }

  /// Drift speed at time t (the linear start-up ramp), m/s, and the distance drifted by t, m.
  static double drift_speed_at(const Params& p, double t) {
    return p.ramp_time > 0 && t < p.ramp_time ? p.drift_speed * t / p.ramp_time : p.drift_speed;
  }
  static double drift_distance(const Params& p, double t) {
    if (p.ramp_time > 0 && t < p.ramp_time) return 0.5 * p.drift_speed * t * t / p.ramp_time;
    return p.drift_speed * (t - 0.5 * p.ramp_time);
  }

  /// The cone mesh: pile below, upward-breaking cone through the waterline, neck above.
  static geometry::TriangleMesh cone_mesh(const Params& p) {
    geometry::IceConeParams c;
    c.waterline_diameter = p.diameter;
    c.cone_angle = p.cone_angle * math::pi<double> / 180;
    c.waterline_z = 0;
    c.cone_bottom_z = -std::max(2.5 * p.thickness, 0.1 * p.diameter);
    c.neck_diameter = p.neck_diameter;
    c.pile_diameter = std::min(p.neck_diameter, c.cone_bottom_diameter());
    c.z_bottom = c.cone_bottom_z - 0.5 * p.diameter;
    c.z_top = c.cone_top_z() + 0.5 * p.diameter;
    c.n_segments = p.segments;
    auto mesh = geometry::ice_cone(c);
    mesh.name = "cone";
    return mesh;
  }

  /// Builds the floating sheet, its bonds, the driven rear boundary, the cone and the water.
  template <class Config>
  static Simulation<Config> build(const Params& p) {
    io::validate(p);
    check(p);
    Settings<typename Config::scalar> s;
    s.dt = p.dt;
    s.dt_safety = p.dt_safety;
    s.water.enabled = true;
    s.water.level = 0;
    s.water.density = p.water_density;
    s.water.drag_coefficient = p.drag_coefficient;
    // The current moves with the sheet, so undisturbed ice feels no drag (drifting sheet).
    s.water.current = {-drift_speed_at(p, 0), 0, 0};
    Simulation<Config> sim(s);
    contact::Material ice = contact::sea_ice();
    ice.density = p.ice_density;
    ice.friction = p.ice_friction;
    ice.restitution = p.ice_restitution;
    ice.youngs_modulus = p.bond_modulus;
    const unsigned m_ice = sim.add_material(ice);
    const unsigned m_steel = sim.add_material(contact::steel());
    sim.set_pair(m_ice, m_steel, p.structure_friction, p.ice_restitution);

    auto x = hcp_packing({p.sheet_length, p.sheet_width, p.thickness, p.radius});
    const double shift = floating_shift(x, p.radius, p.ice_density, p.water_density, 0);
    // The cone widens below the waterline: the gap is measured at the sheet's bottom face.
    const double bottom_radius = p.diameter / 2 + std::max(0.0, -shift) / std::tan(p.cone_angle * math::pi<double> / 180);
    const double x0 = bottom_radius + p.gap + p.sheet_length / 2;
    const double rear = p.sheet_length / 2 - 4 * p.radius;  // the last two rows are driven
    for (const auto& q : x) {
      const Index i = sim.add_element({q.x + x0, q.y, q.z + shift}, p.radius, m_ice, {-drift_speed_at(p, 0), 0, 0});
      if (q.x > rear) sim.prescribe(i, true, p.drive_free_heave == 0, p.drive_free_heave == 1);
    }
    sim.set_bond_params({p.bond_modulus, p.stiffness_ratio, p.radius_multiplier, p.tensile_strength, p.shear_strength});
    sim.bond_neighbours(1e-6);
    sim.add_wall(cone_mesh(p), m_steel);
    sim.initialize();
    return sim;
  }

  /// The design-code loads of one cone case, N, and the sheet's characteristic length, m.
  struct DesignLoads {
    double iso = 0;                    ///< ISO 19906 (Croasdale) horizontal load, N
    double ralston = 0;                ///< Ralston horizontal load, N
    double characteristic_length = 0;  ///< Lc = (E h^3 / (12 rho_w g (1 - nu^2)))^(1/4), nu = 0.3, m
  };

  /// ISO 19906 and Ralston for the ice and cone of p: the DEM ice's macro properties
  /// (flexural_strength, youngs_modulus, from the virtual laboratory), no rubble unless
  /// rubble_height is set, ride-up thickness = h, cone top = neck diameter.
  static DesignLoads design_loads(const Params& p) {
    analysis::Iso19906ConeParams iso;
    iso.diameter = p.diameter;
    iso.ice_thickness = p.thickness;
    iso.cone_angle = p.cone_angle * math::pi<double> / 180;
    iso.ice_structure_friction = p.structure_friction;
    iso.ice_ice_friction = p.ice_friction;
    iso.flexural_strength = p.flexural_strength;
    iso.ice_density = p.ice_density;
    iso.water_density = p.water_density;
    iso.youngs_modulus = p.youngs_modulus;
    iso.rubble_height = p.rubble_height;
    const auto iso_load = analysis::iso19906_cone(iso);
    analysis::RalstonConeParams ral;
    ral.diameter = p.diameter;
    ral.cone_top_diameter = p.neck_diameter;
    ral.ice_thickness = p.thickness;
    ral.ride_up_thickness = p.thickness;
    ral.cone_angle = iso.cone_angle;
    ral.ice_structure_friction = p.structure_friction;
    ral.flexural_strength = p.flexural_strength;
    ral.ice_density = p.ice_density;
    return {iso_load.total, analysis::ralston_cone(ral).total, iso_load.characteristic_length};
  }

  /// Load statistics, spectrum and design-code loads of one run.
  struct Summary {
    analysis::LoadStatistics fx;
    double steady_from = 0;       ///< start of the analysed window, s
    double dominant_frequency = 0;///< Hz
    double breaking_length = 0;   ///< v / f, m
    /// Where the ice fails, from the break log: distances of the tensile bond breaks of the
    /// steady window from the waterline circle (the cone axis is z through the origin), m. A
    /// flexural crack opens in tension; NaN with fewer than 4 such breaks.
    std::size_t tensile_breaks = 0;
    double break_distance_p25 = std::numeric_limits<double>::quiet_NaN();
    double break_distance_median = std::numeric_limits<double>::quiet_NaN();
    double break_distance_p75 = std::numeric_limits<double>::quiet_NaN();
    double iso = 0, ralston = 0;  ///< horizontal design loads, N
    std::size_t broken = 0, bonds = 0;
    double wall_s = 0;       ///< wall time of this run's steps (since the resume, when resumed), s
    double simulated_s = 0;  ///< simulated time those steps covered, s
    double stopped_at = 0;   ///< > 0: stopped by wall_limit at this time, a checkpoint saved
  };

  /// Keys a resumed run may change: how long and how it runs, not what it simulates.
  static bool run_control(const std::string& key) {
    return key == "t_end" || key == "resume" || key == "wall_limit" || key == "checkpoint_every" ||
           key == "frame_every" || key == "output_dir";
  }
  /// A resumed run must simulate what the run that wrote the checkpoint simulated (its
  /// params.cfg): the simulation's fingerprint cannot see the ramp, the drift speed or the
  /// sampling, which live in the scenario.
  static void check_resume_params(const Params& p, const std::filesystem::path& cfg) {
    if (!std::filesystem::exists(cfg))
      throw io::ParameterError("resume = 1: " + cfg.string() + " is missing (the run that wrote the checkpoint records its parameters there)");
    Params old{}, now = p;
    io::parse_args(old, {"--config=" + cfg.string()});
    const auto a = io::detail::collect(old), b = io::detail::collect(now);
    std::string diff;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (!run_control(a[k].key) && a[k].get() != b[k].get()) diff += " " + a[k].key + " (" + a[k].get() + " -> " + b[k].get() + ")";
    if (!diff.empty())
      throw io::ParameterError("resume = 1 with other parameters than the run that wrote the checkpoint:" + diff +
                               "; only t_end, wall_limit, checkpoint_every, frame_every and output_dir may change");
  }

  /// Runs to t_end writing loads.csv, breaks.csv, VTK frames and plots into output_dir.
  template <class Sim>
  static Summary run(Sim& sim, const Params& p, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    const fs::path dir = p.output_dir;
    const fs::path checkpoint = dir / "checkpoint.bin";
    // A resumed run restores the simulation and reads back the records up to the checkpoint
    // before it writes anything: a wrong checkpoint leaves the folder as it was.
    std::vector<std::vector<double>> kept_loads, kept_breaks;
    if (p.resume) {
      if (!fs::exists(checkpoint))
        throw io::ParameterError("resume = 1: " + checkpoint.string() +
                                 " does not exist (a run with wall_limit or checkpoint_every writes it)");
      check_resume_params(p, dir / "params.cfg");
      sim.restore_checkpoint(checkpoint);
      if (!(double(sim.time()) < p.t_end))
        throw io::ParameterError("resume = 1 with t_end = " + std::to_string(p.t_end) + " s: the checkpoint is at t = " +
                                 std::to_string(double(sim.time())) + " s; allowed range (" +
                                 std::to_string(double(sim.time())) + ", inf) s");
      kept_loads = io::read_csv_rows_until(dir / "loads.csv", double(sim.time()));
      kept_breaks = io::read_csv_rows_until(dir / "breaks.csv", double(sim.time()));
    }
    fs::create_directories(dir);
    {
      std::ofstream cfg(dir / "params.cfg");
      io::write_config(cfg, p);
    }
    log << "level ice on a cone: " << sim.size() << " spheres (" << hcp_layers(p.thickness, p.radius)
        << " HCP layers), " << sim.bond_count() << " bonds, dt = " << sim.dt() << " s (critical " << sim.critical_time_step()
        << " s, " << sim.time_step_limit() << ")\n";
    if (p.resume) log << "resumed from " << checkpoint.string() << " at t = " << sim.time() << " s (step " << sim.step_count() << ")\n";
    io::CsvWriter loads(dir / "loads.csv", {"t", "Fx", "Fy", "Fz", "Mx", "My", "Mz", "broken_bonds", "kinetic_energy"});
    io::CsvWriter breaks(dir / "breaks.csv", {"t", "x", "y", "z", "mode", "i", "j"});
    std::vector<double> t_series, fx_series;
    std::vector<std::pair<double, double>> tensile;  // (time, distance from the waterline circle) of tension breaks
    auto record_break = [&](const std::vector<double>& row) {
      breaks.row(row);
      if (row[4] == double(int(bonds::BreakMode::tension))) tensile.emplace_back(row[0], std::hypot(row[1], row[2]) - p.diameter / 2);
    };
    auto record_load = [&](const std::vector<double>& row) {
      loads.row(row);
      t_series.push_back(row[0]);
      // The ice pushes the cone in -x (the drift direction): report the load as positive.
      fx_series.push_back(-row[1]);
    };
    for (const auto& row : kept_loads) record_load(row);
    for (const auto& row : kept_breaks) record_break(row);
    std::unique_ptr<io::FrameWriter> frames;
    if (p.frame_every > 0) frames = std::make_unique<io::FrameWriter>(dir / "vtk");
    io::ProgressReporter progress(log, p.t_end);
    const auto sample_steps = std::max<std::uint64_t>(1, std::llround(p.sample_every / double(sim.dt())));
    const auto frame_steps = p.frame_every > 0 ? std::max<std::uint64_t>(1, std::llround(p.frame_every / double(sim.dt()))) : 0;
    const auto checkpoint_steps =
        p.checkpoint_every > 0 ? std::max<std::uint64_t>(1, std::llround(p.checkpoint_every / double(sim.dt()))) : 0;
    const auto total = static_cast<std::uint64_t>(std::ceil(p.t_end / double(sim.dt())));
    const std::uint64_t first_step = sim.step_count();
    std::uint64_t last_break_scan = sim.step_count();
    bool stopped = false;
    const auto t0 = std::chrono::steady_clock::now();
    if (frame_steps) frames->write(sim);
    progress.update(double(sim.time()), sim.step_count());
    for (std::uint64_t k = first_step + 1; k <= total; ++k) {
      if (p.ramp_time > 0 && double(sim.time()) < p.ramp_time) {
        // The driven rear rows and the current follow the ramp; the ice between is pushed.
        const double v = drift_speed_at(p, double(sim.time()) + double(sim.dt()));
        sim.set_prescribed_velocity({-v, 0, 0});
        sim.set_water_current({-v, 0, 0});
      }
      sim.step();
      if (k % sample_steps == 0) {
        const auto load = sim.wall_load(0);
        const auto e = sim.energies();
        for (const auto& b : sim.breaks_since(last_break_scan + 1))
          record_break({double(b.time), double(b.point.x), double(b.point.y), double(b.point.z), double(int(b.mode)),
                        double(b.i), double(b.j)});
        last_break_scan = sim.step_count();
        // Ice load on the structure, N and N m about the cone axis at the waterline.
        record_load({double(sim.time()), double(load.force.x), double(load.force.y), double(load.force.z),
                     double(load.moment.x), double(load.moment.y), double(load.moment.z), double(sim.broken_bond_count()),
                     double(e.kinetic_translation + e.kinetic_rotation)});
        progress.update(double(sim.time()), sim.step_count());
        // Checkpoints fall on sample steps, so that the records end exactly where they do.
        const bool out_of_time =
            p.wall_limit > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >= p.wall_limit;
        const bool due = checkpoint_steps && (k / checkpoint_steps != (k - sample_steps) / checkpoint_steps);
        if (out_of_time || due || (k + sample_steps > total && (checkpoint_steps || p.wall_limit > 0))) {
          loads.flush();
          breaks.flush();
          sim.save_checkpoint(checkpoint);
        }
        if (out_of_time && k < total) {
          stopped = true;
          break;
        }
      }
      if (frame_steps && k % frame_steps == 0) frames->write(sim);
    }
    progress.finish();
    loads.flush();
    breaks.flush();

    Summary out;
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.simulated_s = double(sim.time()) - double(first_step) * double(sim.dt());
    out.stopped_at = stopped ? double(sim.time()) : 0.0;
    out.broken = sim.broken_bond_count();
    out.bonds = sim.bond_count();
    // Steady window: from first contact (or the end of the ramp, if later) plus a quarter of the
    // remaining time (the first breaking cycle builds up the load), to the end.
    std::size_t first = 0;
    while (first < fx_series.size() && (fx_series[first] <= 0 || t_series[first] < p.ramp_time)) ++first;
    const std::size_t start = first + (fx_series.size() - std::min(first, fx_series.size())) / 4;
    std::vector<double> steady(fx_series.begin() + std::min(start, fx_series.size()), fx_series.end());
    out.steady_from = start < t_series.size() ? t_series[start] : p.t_end;
    if (steady.size() >= 16) {
      out.fx = analysis::load_statistics(steady);
      std::size_t seg = 8;
      while (seg * 2 <= steady.size() / 2) seg *= 2;
      const auto psd = analysis::welch_psd(steady, 1.0 / (double(sample_steps) * double(sim.dt())), {seg, 0.5, analysis::Window::hann});
      out.dominant_frequency = analysis::dominant_frequency(psd, 1.0 / (double(steady.size()) * p.sample_every));
      out.breaking_length = out.dominant_frequency > 0 ? p.drift_speed / out.dominant_frequency : 0;
      io::CsvWriter psd_csv(dir / "psd.csv", {"f", "psd"});
      for (std::size_t k = 0; k < psd.frequency.size(); ++k) psd_csv.row({psd.frequency[k], psd.psd[k]});
      psd_csv.flush();
      log << "PSD: Welch, " << psd.window << " window, " << seg << " samples per segment, 50 % overlap\n";
    }
    std::vector<double> dist;
    for (const auto& [t, d] : tensile)
      if (t >= out.steady_from) dist.push_back(d);
    out.tensile_breaks = dist.size();
    if (dist.size() >= 4) {
      out.break_distance_p25 = analysis::quantile(dist, 0.25);
      out.break_distance_median = analysis::quantile(dist, 0.5);
      out.break_distance_p75 = analysis::quantile(dist, 0.75);
    }
    const DesignLoads codes = design_loads(p);
    out.iso = codes.iso;
    out.ralston = codes.ralston;

    io::plot_png(io::PlotSpec{.csv = dir / "loads.csv", .x = "t", .y = {"Fx", "Fz"}, .titles = {"Fx", "Fz"},
                              .title = "ice load on the cone", .x_label = "time [s]", .y_label = "force on the cone [N]",
                              .png = dir / "loads.png"});
    if (fs::exists(dir / "psd.csv"))
      io::plot_png(io::PlotSpec{.csv = dir / "psd.csv", .x = "f", .y = {"psd"}, .titles = {"Welch PSD of -Fx"},
                                .title = "power spectral density of the horizontal load", .x_label = "frequency [Hz]",
                                .y_label = "PSD [N^2/Hz]", .png = dir / "psd.png", .log_y = true});
    return out;
  }

  /// Prints the DEM statistics beside ISO 19906 and Ralston; returns 0 for a physical run
  /// (bonds broke, the mean horizontal load is positive).
  static int print_summary(std::ostream& os, const Summary& s, const Params& p) {
    const double k = s.breaking_length / p.thickness;
    const std::string stopped =
        s.stopped_at > 0 ? "stopped by wall_limit at t = " + std::to_string(s.stopped_at) + " s of t_end = " +
                               std::to_string(p.t_end) + " s; checkpoint saved, resume=1 continues\n"
                         : std::string();
    char buf[1536];
    std::snprintf(buf, sizeof buf,
                  "horizontal ice load (t >= %.3f s): mean %.4g N, std %.4g N, max %.4g N, mean of peaks %.4g N (%zu peaks)\n"
                  "ISO 19906 (Croasdale): %.4g N   Ralston: %.4g N   (sigma_f = %.3g Pa, E = %.3g Pa, hr = %.3g m)\n"
                  "dominant frequency %.3f Hz; breaking length v/f = %.3f m = %.2f h (design range K = 4-7: %.3f-%.3f Hz)\n"
                  "tensile bond breaks in that window: %zu, distance from the waterline circle: median %.3f m = %.2f h "
                  "(quartiles %.3f-%.3f m)\n"
                  "broken bonds %zu of %zu; wall time %.1f s for %.3f s simulated (%.1f s per simulated s)\n%s",
                  s.steady_from, s.fx.mean, s.fx.std_dev, s.fx.max, s.fx.peak_mean, s.fx.peak_count, s.iso, s.ralston,
                  p.flexural_strength, p.youngs_modulus, p.rubble_height, s.dominant_frequency, s.breaking_length, k,
                  analysis::breaking_frequency(p.drift_speed, p.thickness, 7.0),
                  analysis::breaking_frequency(p.drift_speed, p.thickness, 4.0), s.tensile_breaks, s.break_distance_median,
                  s.break_distance_median / p.thickness, s.break_distance_p25, s.break_distance_p75, s.broken, s.bonds,
                  s.wall_s, s.simulated_s, s.simulated_s > 0 ? s.wall_s / s.simulated_s : 0.0, stopped.c_str());
    os << buf;
    if (s.stopped_at > 0) return 0;  // a part of a longer run: judged when it is complete
    return (s.broken > 0 && s.fx.mean > 0) ? 0 : 1;
  }
};

}  // namespace icedem::scenarios
