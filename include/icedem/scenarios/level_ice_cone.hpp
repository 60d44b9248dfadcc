// SPDX-License-Identifier: MIT
// Level ice drifting against an upward-breaking conical platform leg (source paper sec. 3.1).
// Over 600 lines: its Params hold some 60 described parameters (sheet, packing, bonds, water,
// cone, run control) and its summary the load, window, spectrum, crack and design-code
// statistics; the run itself is probes and run_until. Its printed form is the program's
// (examples/level_ice_cone/summary.hpp); the verdict, a part of a run not judged, stays here.
#pragma once

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/analysis/break_log.hpp"
#include "icedem/analysis/design_codes.hpp"
#include "icedem/analysis/spectrum.hpp"
#include "icedem/analysis/statistics.hpp"
#include "icedem/engine/run.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/geometry/generators.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/params.hpp"
#include "icedem/probes/basic.hpp"
#include "icedem/probes/break_log.hpp"
#include "icedem/probes/checkpoints.hpp"
#include "icedem/probes/frames.hpp"
#include "icedem/probes/guard.hpp"
#include "icedem/probes/progress.hpp"
#include "icedem/scenarios/floating_sheet.hpp"
#include "icedem/scenarios/ice_sheet.hpp"
#include "icedem/scenarios/level_ice.hpp"
#include "icedem/scenarios/run_params.hpp"

namespace icedem::scenarios {

/// Level ice against a cone. Coordinates: cone axis on z through the origin, still water at
/// z = 0, the ice drifting in +x: its front edge starts `gap` before the waterline circle at -x,
/// so the ice load on the cone is positive Fx. The sheet is a floating plate (random dense
/// packing calibrated in the virtual laboratory, water cells: scenarios/floating_sheet.hpp),
/// pushed by a rigid reservoir of the same ice behind it that feeds the domain as the front is
/// consumed; frictionless side walls confine it as the ice around it would, absorbing bands
/// along the sides and the rear let its waves leave, and ice that has passed the cone leaves the
/// domain downstream.
struct LevelIceCone {
  /// Every parameter with default, unit and range (io/params.hpp). The defaults are sized for
  /// the README's main job: a model-scale sheet that breaks against the cone within a few
  /// minutes on 2 CPU cores. Full-scale JZ20-2-like values: bench/cases/cone_jz20_fullscale.cfg.
  struct Params : LevelIceParams, WaterParams, RunParams {
    // the ice (thickness, radius, packing, bonds, contact, design-code inputs) and the water:
    // scenarios/level_ice.hpp; dt, sampling and checkpoints: scenarios/run_params.hpp; the domain:
    double sheet_length = 1.2;  ///< length of the domain's ice along the drift at the start, m
    double sheet_width = 1.0;   ///< m
    double drift_speed = 0.5;   ///< m/s
    double gap = 0.005;         ///< sheet front to cone face at the sheet bottom, m
    // A sheet that meets the rigid cone at full speed sends a stress wave of about rho c v
    // (135 kPa for the default ice at 0.5 m/s, five times the bond tensile strength) that
    // shatters a small sheet: the drive and the current start from rest instead, close to the
    // cone, so contact begins slowly.
    double ramp_time = 0.5;  ///< the drift and the current rise linearly from 0 to drift_speed, s
    // The drive: the reservoir of ice behind the domain, moved rigidly at the drift speed.
    /// Ice behind the domain fed into it as the front is consumed, m; 0 = none: the sheet's
    /// last two rows (4 radii) are its drive.
    double feed_length = 0.0;
    /// How the sheet is driven at its rear (without feed, its last two rows, 4 radii; with feed,
    /// the reservoir behind the feed line):
    /// 0 = rigid, moved at the drift speed (with feed: the reservoir, bonded to the domain's ice,
    ///     holds its rear in every direction);
    /// 1 = pushed horizontally, free to heave: every driven sphere keeps its prescribed
    ///     horizontal velocity, so the band heaves but cannot pitch (its top and bottom would have
    ///     to move apart in x), a guided edge that holds the slope; each sphere spins freely;
    /// 2 = viscous: the rows are free ice, pulled toward the drift by the dashpots of a
    ///     transmitting boundary (engine/settings.hpp ViscousBoundary, Lysmer & Kuhlemeyer 1969)
    ///     with the sheet's in-plane P- and S-wave impedances: the ice beyond the domain, drifting
    ///     at the drift speed, pushes through a face that is free to heave and to pitch, and the
    ///     waves the cone sends back leave through it. With feed the band is the first 4 radii
    ///     in front of the feed line, fixed in space as the ice drifts through it; the reservoir's
    ///     bonds to the domain carry nothing until its ice crosses the feed line and freezes on
    ///     (Settings::bonds_form_at_release), and the reservoir follows the band's mean velocity,
    ///     so that it neither pushes the domain nor opens a gap behind it; a loose piece it catches
    ///     up with it pushes through the contact law.
    int drive = 2;
    /// Ice that has drifted this far past the cone axis leaves the domain, m; 0 = it stays.
    double sink_distance = 0.0;
    /// 1 = frictionless walls along both sides of the sheet (the ice beside it, which a finite
    /// sheet lacks, holds it together against the cone's wedging); 0 = free sides.
    int confined = 1;
    // cone
    double diameter = 0.5;             ///< waterline diameter D, m
    double cone_angle = 60.0;          ///< from the horizontal, deg
    double neck_diameter = 0.25;       ///< m
    double structure_friction = 0.12;  ///< ice-steel, -
    int segments = 48;                 ///< facets around the cone
    // run
    double t_end = 2.0;        ///< simulated time, s
    double frame_every = 0.1;  ///< VTK frame interval, s; 0 = no frames
    std::string output_dir = "out/cone";
    double rubble_height = 0.0;  ///< ISO hr; 0 for a narrow cone that clears its ice, m

    template <class V>
    void describe(V& v) {
      LevelIceParams::describe(v);
      v("sheet_length", sheet_length, "m", io::above(0.0), "length of the domain's ice along the drift");
      v("sheet_width", sheet_width, "m", io::above(0.0), "sheet width across the drift");
      v("drift_speed", drift_speed, "m/s", io::above(0.0).upto(10.0), "ice drift speed");
      v("gap", gap, "m", io::at_least(0.0), "initial gap between sheet bottom and cone face");
      v("ramp_time", ramp_time, "s", io::at_least(0.0),
        "drift and current rise from rest over this time (0 = start at speed)");
      v("feed_length", feed_length, "m", io::at_least(0.0),
        "ice behind the domain fed in as the front is consumed (0 = none)");
      v("drive", drive, "-", io::at_least(0).upto(2),
        "the rear (the last rows, or with feed the reservoir): 0 = rigid, 1 = pushed horizontally, free to heave "
        "(not to pitch; not with feed), 2 = viscous boundary (dashpots toward the drift, free to heave and pitch)");
      v("sink_distance", sink_distance, "m", io::at_least(0.0),
        "ice this far past the cone axis leaves the domain (0 = never)");
      v("confined", confined, "-", io::at_least(0).upto(1), "1 = frictionless side walls, 0 = free sides");
      v("diameter", diameter, "m", io::above(0.0), "cone waterline diameter D");
      v("cone_angle", cone_angle, "deg", io::above(0.0).below(90.0), "cone angle from the horizontal");
      v("neck_diameter", neck_diameter, "m", io::above(0.0), "neck diameter above the cone");
      v("structure_friction", structure_friction, "-", io::at_least(0.0), "ice-structure friction");
      v("segments", segments, "-", io::at_least(8).upto(1024), "facets around the cone");
      WaterParams::describe(v);
      v("t_end", t_end, "s", io::above(0.0), "simulated time");
      RunParams::describe(v);
      v("frame_every", frame_every, "s", io::at_least(0.0), "VTK frame interval (0 = none)");
      v("output_dir", output_dir, "", "output folder");
      v("rubble_height", rubble_height, "m", io::at_least(0.0), "ISO 19906 rubble height");
    }
  };

  /// The ice's characteristic length Lc = (E h^3 / (12 rho_w g (1 - nu^2)))^(1/4), nu = 0.3, of
  /// the design-code inputs, m (REFERENCE.md).
  static double characteristic_length(const Params& p) { return level_ice::characteristic_length(p, p); }
  /// The heave added-mass length in use, m (0: none).
  static double added_mass_length(const Params& p) { return level_ice::added_mass_length(p, p); }

  /// Geometric checks that no single range can express; refused before any work starts.
  static void check(const Params& p) {
    if (p.neck_diameter >= p.diameter)
      io::refuse("neck_diameter = ", p.neck_diameter, " m must be below diameter = ", p.diameter,
                 " m (allowed range (0, diameter))");
    level_ice::check_layers(p);
    level_ice::check_floats(p, p);
    p.check_times(p.t_end, p.frame_every);
    if (p.sheet_width < p.diameter)
      io::refuse("sheet_width = ", p.sheet_width, " m is narrower than the cone diameter ", p.diameter,
                 " m: the sheet would not load the whole structure; allowed range [diameter, inf)");
    const double travel = drift_distance(p, p.t_end);
    if (travel <= p.gap)
      io::refuse(
          "the ice sheet does not reach the structure: its drift by t_end, drift_speed x (t_end - ramp_time / 2) = ",
          travel, " m, is not above gap = ", p.gap, " m");
    if (p.resume && p.frame_every > 0)
      io::refuse("resume = 1 with frame_every = ", p.frame_every,
                 " s: a resumed run does not continue the VTK frame series; allowed: frame_every = 0 when resuming");
    if (p.sheet_length < 8 * p.radius) io::refuse("sheet_length = ", p.sheet_length, " m must be at least 8 radii");
    if (p.feed_length > 0) {
      // The reservoir must outlast the run: it drifts into the domain at the drift speed.
      if (travel >= p.feed_length - 4 * p.radius)
        io::refuse("feed_length = ", p.feed_length, " m cannot keep up with the drift: the ice drifts ", travel,
                   " m by t_end; allowed range (", travel + 4 * p.radius, ", inf) m, or 0 for no feed");
      if (p.drive == 1)
        io::refuse("drive = 1 with feed_length = ", p.feed_length,
                   " m: a fed sheet is driven by its reservoir, rigid or through a viscous face; allowed: drive = 0 "
                   "or 2 with feed, or feed_length = 0");
    } else {
      // The two driven rear rows (4 radii) must not reach the cone face.
      const double reach = p.sheet_length - 4 * p.radius + p.gap;
      if (travel >= reach)
        io::refuse("the drift by t_end, ", travel,
                   " m, would drive the rear rows of the sheet into the cone; "
                   "allowed range (gap, sheet_length - 4 radius + gap) = (",
                   p.gap, ", ", reach, ") m, or a feed_length");
    }
    if (p.sponge_width > 0 && 2 * p.sponge_width >= p.sheet_width)
      io::refuse("sponge_width = ", p.sponge_width,
                 " m: the bands on both sides would cover the sheet; allowed range [0, ", p.sheet_width / 2, ") m");
    if (p.sponge_width > 0 && p.sponge_width >= p.sheet_length)
      io::refuse("sponge_width = ", p.sponge_width, " m is not below sheet_length = ", p.sheet_length,
                 " m: the rear band would cover the domain");
    if (p.sink_distance > 0 && p.sink_distance <= p.diameter / 2)
      io::refuse("sink_distance = ", p.sink_distance, " m lies inside the cone's waterline radius ", p.diameter / 2,
                 " m; allowed range (", p.diameter / 2, ", inf) m, or 0");
    // The design codes' own limits (ISO 19906: a friction below min(tan, cot) of the cone
    // angle, a rubble slope no steeper than the cone, Hb below the sheet's strength; Ralston:
    // 1 - g_r mu > 0), before the run rather than in its summary. Their message names their own
    // inputs; the keys that feed them follow, the usual culprits first.
    try {
      (void)design_loads(p);
    } catch (const std::invalid_argument& e) {
      io::refuse("the design codes (ISO 19906, Ralston) refuse this cone and ice: ", e.what(),
                 "; check structure_friction = ", p.structure_friction, " and cone_angle = ", p.cone_angle,
                 " deg (their inputs also: diameter, neck_diameter, thickness, ice_friction, flexural_strength, "
                 "youngs_modulus, ice_density, water_density, rubble_height)");
    }
  }

  /// Drift speed at time t (the linear start-up ramp), m/s, and the distance drifted by t, m.
  static double drift_speed_at(const Params& p, double t) {
    return p.ramp_time > 0 && t < p.ramp_time ? p.drift_speed * t / p.ramp_time : p.drift_speed;
  }
  static double drift_distance(const Params& p, double t) {
    if (p.ramp_time > 0 && t < p.ramp_time) return 0.5 * p.drift_speed * t * t / p.ramp_time;
    return p.drift_speed * (t - 0.5 * p.ramp_time);
  }

  /// Where the domain lies at the start (world x, m): the ice front, the feed line (the rear of
  /// the domain's ice, behind which the reservoir lies) and the reservoir's rear end.
  struct Layout {
    double front = 0, feed = 0, reservoir_end = 0;
    double draft = 0;  ///< (rho_i / rho_w) h, m
  };
  static Layout layout(const Params& p) {
    Layout l;
    l.draft = p.ice_density / p.water_density * p.thickness;
    // The cone widens below the waterline: the gap is measured at the sheet's bottom face.
    const double bottom_radius = p.diameter / 2 + l.draft / std::tan(p.cone_angle * math::pi<double> / 180);
    l.front = -(bottom_radius + p.gap);
    l.feed = l.front - p.sheet_length;
    l.reservoir_end = l.feed - (p.feed_length > 0 ? p.feed_length : 0.0);
    return l;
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

  /// A side wall: the vertical rectangle y = y0 over x in [x0, x1], z in [z0, z1], facing the sheet.
  static geometry::TriangleMesh side_wall(const std::string& name, double y0, double x0, double x1, double z0,
                                          double z1) {
    geometry::TriangleMesh m;
    m.name = name;
    m.vertices = {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
  }

  /// The viscous band of drive = 2 (world x, m): without feed the sheet's last two rows (4 radii)
  /// as they lie at the start, with feed the 4 radii in front of the feed line at all times.
  struct Band {
    double lo = 0, hi = 0;
  };
  static Band viscous_band(const Params& p, const Layout& l) {
    if (p.feed_length > 0) return {l.feed, l.feed + 4 * p.radius};
    return {-std::numeric_limits<double>::infinity(), l.feed + 4 * p.radius};
  }

  /// Builds the floating sheet and its reservoir, their bonds, the cone, the side walls and the water.
  template <class Config>
  static Simulation<Config> build(const Params& p) {
    using T = typename Config::scalar;
    io::validate(p);
    check(p);
    const Layout l = layout(p);
    const double total = p.sheet_length + (p.feed_length > 0 ? p.feed_length : 0.0);
    const auto sheet = level_ice::sheet(p, p, l.reservoir_end, -p.sheet_width / 2, total, p.sheet_width);
    Settings<T> s;
    s.dt = p.dt;
    s.dt_safety = p.dt_safety;
    level_ice::set_water(s, p, p);
    if (p.sponge_width > 0) {
      // Bands along both sides and at the rear (the feed line, or the drive rows); the front,
      // where the cone is, stays open.
      const double rear = p.feed_length > 0 ? l.feed : l.feed + 4 * p.radius;
      s.water.sponge = {.width = p.sponge_width,
                        .rate = p.sponge_rate,
                        .x_lo = rear,
                        .x_hi = rear + 1e6,
                        .y_lo = -p.sheet_width / 2,
                        .y_hi = p.sheet_width / 2,
                        .edges = 1u | 4u | 8u};
    }
    // The current moves with the sheet, so undisturbed ice feels no drag (drifting sheet).
    s.water.current = {drift_speed_at(p, 0), 0, 0};
    // The drive: the reservoir behind the feed line, or without feed the last two rows; the
    // viscous band: those rows, or with feed the first two rows in front of the feed line.
    const bool fed = p.feed_length > 0;
    const double drive_to = fed ? l.feed : l.feed + 4 * p.radius;
    const Band band = viscous_band(p, l);
    auto in_band = [&](std::size_t k) {
      const double x = sheet.packing.x[k].x;
      return x >= band.lo && x < band.hi;
    };
    if (p.drive == 2) {
      s.boundary = level_ice::viscous_band<T>(p, sheet, in_band, p.sheet_width, {1, 0, 0});
      s.boundary.velocity = {T(drift_speed_at(p, 0)), 0, 0};
      s.bonds_form_at_release = fed;
    }
    Simulation<Config> sim(s);
    const unsigned m_ice = sim.add_material(level_ice::material(p, sheet));
    const unsigned m_steel = sim.add_material(contact::steel());
    sim.set_pair(m_ice, m_steel, p.structure_friction, p.ice_restitution);
    const unsigned m_side = sim.add_material(contact::steel());
    sim.set_pair(m_ice, m_side, 0.0, p.ice_restitution);

    const Index first = add_floating_sheet(sim, sheet, m_ice, {drift_speed_at(p, 0), 0, 0});
    for (std::size_t k = 0; k < sheet.packing.size(); ++k) {
      const Index i = first + static_cast<Index>(k);
      if (fed && sheet.packing.x[k].x < drive_to)
        sim.make_dormant(i);
      else if (p.drive == 2 && in_band(k))
        sim.add_to_viscous_boundary(i);
      else if (!fed && sheet.packing.x[k].x < drive_to)
        p.drive == 1 ? sim.prescribe(i, true, false, true) : sim.make_dormant(i);
    }
    level_ice::bond(sim, p, sheet);
    sim.add_wall(cone_mesh(p), m_steel);
    if (p.confined) {
      const double x0 = l.reservoir_end - 1.0, x1 = p.diameter / 2 + std::max(p.sink_distance, 2.0 * p.diameter) + 1.0;
      const double z0 = -2 * p.thickness - p.diameter, z1 = 2 * p.thickness + p.diameter;
      sim.add_wall(side_wall("side_left", -p.sheet_width / 2, x0, x1, z0, z1), m_side);
      sim.add_wall(side_wall("side_right", p.sheet_width / 2, x0, x1, z0, z1), m_side);
    }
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

  /// Load statistics, spectrum, cracks and design-code loads of one run.
  struct Summary {
    /// Ice load on the cone in the drift direction, N, after first contact (and the start-up
    /// ramp) plus a quarter of the rest: from steady_from to the end.
    analysis::LoadStatistics fx;
    double steady_from = 0;  ///< s
    /// The same over the window: those samples while the intact ice between the rearmost crack
    /// that spans the cone's diameter and the rear boundary is at least 3 Lc long (a sheet
    /// cracked far out is no longer level ice); empty (window_s = 0) when it never was, for at
    /// least 16 samples.
    analysis::LoadStatistics fx_window;
    double window_s = 0;    ///< length of the window, s (its samples need not be contiguous)
    double lc = 0;          ///< characteristic length of the ice, m
    double intact_min = 0;  ///< shortest intact length after first contact, m
    double intact_end = 0;  ///< intact length at the end, m
    /// Hz, Welch PSD of the longest contiguous part of the window, or of the load after
    /// steady_from when that part is shorter than a quarter of it (spectrum_of_window says which).
    double dominant_frequency = 0;
    bool spectrum_of_window = false;
    analysis::Psd psd;            ///< that spectrum (empty with fewer than 16 samples)
    std::size_t psd_segment = 0;  ///< its Welch segment, samples
    double psd_span_s = 0;        ///< the span of load it was taken over, s
    double breaking_length = 0;   ///< v / f, m
    /// Where the ice fails, from the break log: distances of the tensile bond breaks of the
    /// window from the waterline circle (the cone axis is z through the origin), m. A flexural
    /// crack opens in tension; NaN with fewer than 4 such breaks.
    std::size_t tensile_breaks = 0;
    double break_distance_p25 = std::numeric_limits<double>::quiet_NaN();
    double break_distance_median = std::numeric_limits<double>::quiet_NaN();
    double break_distance_p75 = std::numeric_limits<double>::quiet_NaN();
    /// Cracks of the whole run (analysis/break_log.hpp), those that reach a side or the rear.
    std::size_t cracks = 0, cracks_to_boundary = 0;
    double longest_crack = 0;  ///< m
    /// Load events of the window (after steady_from when there is none) with tensile breaks of
    /// their own, and the median of their breaking lengths (analysis::load_events: the far end
    /// of the event's breaks from the cone's waterline circle), m.
    std::size_t events = 0;
    double event_breaking_length = std::numeric_limits<double>::quiet_NaN();
    double iso = 0, ralston = 0;  ///< horizontal design loads, N
    std::size_t broken = 0, bonds = 0;
    double wall_s = 0;       ///< wall time of this run's steps (since the resume, when resumed), s
    double simulated_s = 0;  ///< simulated time those steps covered, s
    double stopped_at = 0;   ///< > 0: stopped by wall_limit at this time, a checkpoint saved
  };

  /// Keys a resumed run may change: how long and how it runs, not what it simulates.
  static bool run_control(const std::string& key) { return RunParams::run_control(key); }
  /// A resumed run must simulate what the run that wrote the checkpoint simulated (its
  /// params.cfg): the simulation's fingerprint cannot see the ramp, the drift speed or the
  /// sampling, which live in the scenario.
  static void check_resume_params(const Params& p, const std::filesystem::path& cfg) {
    probes::check_resume_params(p, cfg, run_control, RunParams::run_control_keys);
  }

  /// The frame of the break-log analysis: ice drifting as the drive, the cone, the domain's
  /// sides and rear (the feed line, or the front of the driven rows).
  static analysis::BreakLogFrame break_frame(const Params& p) {
    const Layout l = layout(p);
    analysis::BreakLogFrame f;
    f.drift = [p](double t) { return drift_distance(p, t); };
    f.link_distance = 3 * p.radius;  // neighbouring broken bonds along a crack lie about D apart
    f.link_time = 0.1 * nominal_breaking_period(p);
    f.structure_radius = p.diameter / 2;
    f.half_width = p.sheet_width / 2;
    const double rear0 = p.feed_length > 0 ? l.feed : l.feed + 4 * p.radius;
    const bool fed = p.feed_length > 0;
    f.rear = [p, rear0, fed](double t) { return fed ? rear0 : rear0 + drift_distance(p, t); };
    f.boundary_margin = 2 * p.radius;
    return f;
  }
  /// Whether a break at world x, time t, shortens the intact ice ahead of the cone: any break but
  /// one at the rear boundary (within the break log's boundary margin of the feed line or of the
  /// driven rows). There the flexible sheet meets the rigid reservoir or drive, which holds its
  /// edge like a clamp, and bonds across that junction break under the sheet's flexure (seen in
  /// the fed model-scale window case: 125 of 5323 breaks by t = 1.2 s, all within 0.02 m of the
  /// feed line, none elsewhere more than 1.5 m from the cone). A crack there leaves the domain's
  /// ice whole, pushed by the feed through contact: it does not make the sheet the cone meets any
  /// shorter.
  static bool shortens_intact_ice(const analysis::BreakLogFrame& frame, double t, double x) {
    return x > frame.rear(t) + frame.boundary_margin;
  }

  /// v / (K h) with K = 5, the middle of the design range: the time scale of the breaking cycles, s.
  static double nominal_breaking_period(const Params& p) { return 5 * p.thickness / p.drift_speed; }

  /// What a run records at each sample: time, ice load in the drift direction, intact length;
  /// and every bond break.
  struct Records {
    std::vector<double> t, fx, intact;  ///< s, N, m
    std::vector<analysis::BreakRecord> breaks;
  };

  /// The statistics of a run's records (samples sample_interval s apart): the post-contact and
  /// window loads, the spectrum, the break distances, cracks and load events, the design codes.
  static Summary summarise(const Records& r, const Params& p, double sample_interval) {
    Summary out;
    const auto frame = break_frame(p);
    out.lc = characteristic_length(p);
    const double lc = out.lc;
    // Window: from first contact (or the end of the ramp, if later) plus a quarter of the rest,
    // where the intact length is at least 3 Lc.
    std::size_t first = 0;
    while (first < r.fx.size() && (r.fx[first] <= 0 || r.t[first] < p.ramp_time)) ++first;
    const std::size_t start = first + (r.fx.size() - std::min(first, r.fx.size())) / 4;
    out.steady_from = start < r.t.size() ? r.t[start] : p.t_end;
    out.intact_min = std::numeric_limits<double>::infinity();
    for (std::size_t k = first; k < r.intact.size(); ++k) out.intact_min = std::min(out.intact_min, r.intact[k]);
    if (!(out.intact_min < std::numeric_limits<double>::infinity())) out.intact_min = 0;
    out.intact_end = r.intact.empty() ? 0.0 : r.intact.back();
    // The window's samples, and its longest contiguous stretch for the spectrum.
    std::vector<double> steady, steady_t, run_fx;
    std::size_t best_begin = 0, best_len = 0, run_begin = 0;
    bool in_run = false;
    for (std::size_t k = start; k <= r.fx.size(); ++k) {
      const bool valid = k < r.fx.size() && r.intact[k] >= 3 * lc;
      if (valid) {
        steady.push_back(r.fx[k]);
        steady_t.push_back(r.t[k]);
        if (!in_run) run_begin = k;
        in_run = true;
      } else if (in_run) {
        if (k - run_begin > best_len) {
          best_len = k - run_begin;
          best_begin = run_begin;
        }
        in_run = false;
      }
    }
    if (steady.size() < 16) steady.clear();
    out.window_s = double(steady.size()) * p.sample_every;
    const double fs_hz = 1.0 / sample_interval;
    if (!steady.empty()) out.fx_window = analysis::load_statistics(steady);
    const std::size_t after = r.fx.size() - std::min(start, r.fx.size());
    if (after >= 16) out.fx = analysis::load_statistics(std::vector<double>(r.fx.begin() + start, r.fx.end()));
    out.spectrum_of_window = best_len >= 16 && 4 * best_len >= after;
    if (!out.spectrum_of_window) {
      best_begin = start;
      best_len = after;
    }
    if (best_len >= 16) {
      run_fx.assign(r.fx.begin() + best_begin, r.fx.begin() + best_begin + best_len);
      std::size_t seg = 8;
      while (seg * 2 <= run_fx.size() / 2) seg *= 2;
      out.psd = analysis::welch_psd(run_fx, fs_hz, {seg, 0.5, analysis::Window::hann});
      out.psd_segment = seg;
      out.psd_span_s = double(run_fx.size()) * p.sample_every;
      out.dominant_frequency = analysis::dominant_frequency(out.psd, 1.0 / (double(run_fx.size()) * p.sample_every));
      out.breaking_length = out.dominant_frequency > 0 ? p.drift_speed / out.dominant_frequency : 0;
    }
    std::vector<double> dist;
    for (const auto& b : r.breaks)
      if (b.mode == int(bonds::BreakMode::tension) && b.t >= out.steady_from)
        dist.push_back(std::hypot(b.x, b.y) - p.diameter / 2);
    out.tensile_breaks = dist.size();
    if (dist.size() >= 4) {
      out.break_distance_p25 = analysis::quantile(dist, 0.25);
      out.break_distance_median = analysis::quantile(dist, 0.5);
      out.break_distance_p75 = analysis::quantile(dist, 0.75);
    }
    const auto cracks = analysis::crack_clusters(r.breaks, frame);
    out.cracks = cracks.size();
    for (const auto& c : cracks) {
      out.cracks_to_boundary += c.reaches_boundary;
      out.longest_crack = std::max(out.longest_crack, c.length);
    }
    {
      // Load events of the window, or after steady_from when there is none.
      std::vector<double> et = steady_t, ef = steady;
      if (ef.empty() && after >= 16) {
        et.assign(r.t.begin() + start, r.t.end());
        ef.assign(r.fx.begin() + start, r.fx.end());
      }
      std::vector<double> lengths;
      for (const auto& e : analysis::load_events(et, ef, r.breaks, frame, 1.0))
        if (e.found) lengths.push_back(e.breaking_length);
      out.events = lengths.size();
      if (!lengths.empty()) out.event_breaking_length = analysis::quantile(lengths, 0.5);
    }
    const DesignLoads codes = design_loads(p);
    out.iso = codes.iso;
    out.ralston = codes.ralston;

    return out;
  }

  /// Runs to t_end writing loads.csv, breaks.csv, psd.csv and VTK frames into output_dir
  /// (the programs draw them: examples/level_ice_cone).
  template <class Sim>
  static Summary run(Sim& sim, const Params& p, std::ostream& log = std::cout) {
    using T = typename Sim::T;
    namespace fs = std::filesystem;
    const fs::path dir = p.output_dir;
    const fs::path checkpoint = dir / "checkpoint.bin";
    const Layout l = layout(p);
    const double lc = characteristic_length(p);
    // A resumed run restores the simulation (refusing a checkpoint written with other physics
    // parameters, probes/checkpoints.hpp) and reads back the records up to the checkpoint, one
    // load row per sample and one break row per broken bond, before it writes anything: a wrong
    // checkpoint leaves the folder as it was. A fresh run removes an earlier run's checkpoint.
    std::vector<std::vector<double>> kept_loads, kept_breaks;
    probes::start_or_resume(sim, p, dir, p.resume, p.t_end, run_control, RunParams::run_control_keys, log);
    if (p.resume) {
      const auto samples = sim.step_count() / interval_steps(p.sample_every, double(sim.dt()));
      kept_loads = probes::records_until(dir / "loads.csv", double(sim.time()), samples);
      kept_breaks = probes::records_until(dir / "breaks.csv", double(sim.time()), sim.broken_bond_count());
    }
    probes::write_params(dir, p);
    log << "level ice on a cone: " << sim.size() << " spheres (" << sim.live_count()
        << " in the domain, the rest in its feed), " << sim.bond_count() << " bonds, " << p.packing.packing
        << " packing, h / D = " << p.thickness / (2 * p.radius) << ", Lc = " << lc << " m\n  dt = " << sim.dt()
        << " s (critical " << sim.critical_time_step() << " s, " << sim.time_step_limit() << ")\n";
    if (p.resume)
      log << "resumed from " << checkpoint.string() << " at t = " << sim.time() << " s (step " << sim.step_count()
          << ")\n";
    // The records start anew or from the rows kept, each file replaced whole (CsvWriter::rewrite).
    auto loads = io::CsvWriter::rewrite(
        dir / "loads.csv", {"t", "Fx", "Fy", "Fz", "Mx", "My", "Mz", "broken_bonds", "kinetic_energy", "intact_length"},
        kept_loads);
    auto breaks = io::CsvWriter::rewrite(dir / "breaks.csv", {"t", "x", "y", "z", "mode", "i", "j"}, kept_breaks);
    Records records;
    const auto frame = break_frame(p);
    // The cracks of the domain's ice as they grow (the break log's rule), and the breaks not yet
    // given to them. A crack cuts the sheet once it spans the structure's waterline diameter: a
    // shorter one cannot free a piece the structure must clear. Isolated breaks far out (flexural
    // waves: 23 of them 2-4.5 m from the cone in the model window case by t = 1.5 s) damage the
    // ice but leave it one sheet.
    analysis::CrackTracker cracks(frame, p.diameter);
    std::vector<analysis::BreakRecord> pending;
    auto note_break = [&](const std::vector<double>& row) {
      records.breaks.push_back({row[0], row[1], row[2], row[3], int(row[4])});
      if (shortens_intact_ice(frame, row[0], row[1])) pending.push_back(records.breaks.back());
    };
    // Intact length at time t: from the rear boundary (the break log's) to the rearmost crack
    // that cuts the sheet, or to the ice front.
    auto intact_length = [&](double t) {
      cracks.add(std::move(pending));
      pending.clear();
      const double d = drift_distance(p, t);
      const double front = std::min({l.front + d, -p.diameter / 2, cracks.rearmost() + d});
      return std::max(0.0, front - frame.rear(t));
    };
    auto note_load = [&](const std::vector<double>& row) {
      records.t.push_back(row[0]);
      records.fx.push_back(row[1]);  // the ice drifts in +x and pushes the cone in +x
      records.intact.push_back(row[9]);
    };
    auto record_break = [&](const std::vector<double>& row) {
      breaks.row(row);
      note_break(row);
    };
    auto record_load = [&](const std::vector<double>& row) {
      loads.row(row);
      note_load(row);
    };
    for (const auto& row : kept_breaks) note_break(row);
    for (const auto& row : kept_loads) note_load(row);
    const double dt = double(sim.dt());
    const T big = std::numeric_limits<T>::max();
    const bool viscous_feed = p.feed_length > 0 && p.drive == 2;
    const Band band = viscous_band(p, l);
    // The driven reservoir and the current follow the ramp; the ice between is pushed.
    probes::BeforeEachStep drive{[&](Sim& s) {
      if (p.ramp_time > 0 && double(s.time()) < p.ramp_time) {
        const double v = drift_speed_at(p, double(s.time()) + dt);
        if (!viscous_feed) s.set_prescribed_velocity({T(v), 0, 0});
        s.set_water_current({T(v), 0, 0});
        s.set_boundary_velocity({T(v), 0, 0});
      }
    }};
    // The reservoir's ice that has crossed the feed line joins the domain; ice that has drifted
    // past the sink leaves it.
    // With a viscous rear (drive = 2) the reservoir first takes the band's mean velocity, so the
    // ice it frees goes on as the domain's rear does; the band is then the first rows in front
    // of the feed line again.
    probes::Every feed{
        p.sample_every, [&](Sim& s, const RunClock&) {
          if (viscous_feed) {
            const auto vb = s.viscous_band_velocity();
            s.set_reservoir_velocity({vb.x, vb.y, T(0)});
          }
          if (p.feed_length > 0) s.release({T(l.feed), -big, -big}, {big, big, big});
          if (viscous_feed)
            s.set_viscous_band({T(band.lo), -big, -big}, {std::nextafter(T(band.hi), T(band.lo)), big, big});
          if (p.sink_distance > 0) s.retire_outside({-big, -big, -big}, {T(p.sink_distance), big, big});
        }};
    probes::BreakLog break_probe{p.sample_every, [&](const auto& b) {
                                   record_break({double(b.time), double(b.point.x), double(b.point.y),
                                                 double(b.point.z), double(int(b.mode)), double(b.i), double(b.j)});
                                 }};
    // Ice load on the structure, N and N m about the cone axis at the waterline.
    probes::Every load_probe{
        p.sample_every, [&](Sim& s, const RunClock&) {
          const auto load = s.wall_load(0);
          const auto e = s.energies();
          const double t = double(s.time());
          record_load({t, double(load.force.x), double(load.force.y), double(load.force.z), double(load.moment.x),
                       double(load.moment.y), double(load.moment.z), double(s.broken_bond_count()),
                       double(e.kinetic_translation + e.kinetic_rotation), intact_length(t)});
        }};
    probes::Progress progress(log, p.t_end);
    probes::Checkpoints checkpoints{.path = checkpoint,
                                    .seconds = p.sample_every,
                                    .checkpoint_every = p.checkpoint_every,
                                    .wall_limit = p.wall_limit,
                                    .flush =
                                        [&] {
                                          loads.flush();
                                          breaks.flush();
                                        },
                                    .run = probes::physics_parameters(p, run_control)};
    probes::Frames frames(dir / "vtk", p.frame_every);
    // First of the probes: a run going wrong stops before that step's records and checkpoint,
    // its kinetic energy held to 1e3 x that of the whole ice drifting at the drift speed.
    const double ice_mass = p.ice_density * p.thickness * (p.sheet_length + p.feed_length) * p.sheet_width;
    probes::Guard guard(p.sample_every, {.reference_energy = 0.5 * ice_mass * p.drift_speed * p.drift_speed});
    const RunOutcome run =
        run_until(sim, p.t_end, guard, drive, feed, break_probe, load_probe, progress, checkpoints, frames);
    loads.flush();
    breaks.flush();
    const auto sample_steps = interval_steps(p.sample_every, dt);

    Summary out = summarise(records, p, double(sample_steps) * dt);
    out.wall_s = run.wall_s;
    out.simulated_s = run.simulated_s;
    out.stopped_at = run.stopped ? double(sim.time()) : 0.0;
    out.broken = sim.broken_bond_count();
    out.bonds = sim.bond_count();
    if (!out.psd.frequency.empty()) {
      io::CsvWriter psd_csv(dir / "psd.csv", {"f", "psd"});
      for (std::size_t k = 0; k < out.psd.frequency.size(); ++k) psd_csv.row({out.psd.frequency[k], out.psd.psd[k]});
      psd_csv.flush();
      log << "PSD: Welch, " << out.psd.window << " window, " << out.psd_segment
          << " samples per segment, 50 % overlap, over " << out.psd_span_s << " s "
          << (out.spectrum_of_window ? std::string("of the window")
                                     : "after t = " + std::to_string(out.steady_from) + " s")
          << "\n";
    }

    return out;
  }

  /// The run's verdict for a program's exit status: 0 for a physical run (bonds broke, the mean
  /// horizontal load is positive) and for a part of a longer run (stopped by wall_limit: judged
  /// when it is complete), 1 otherwise.
  static int verdict(const Summary& s) {
    if (s.stopped_at > 0) return 0;
    return (s.broken > 0 && s.fx.mean > 0) ? 0 : 1;
  }
};

}  // namespace icedem::scenarios
