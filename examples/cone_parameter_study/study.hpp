// SPDX-License-Identifier: MIT
// Level ice on a cone over a grid of ice thicknesses and drift speeds, beside ISO 19906 and Ralston.
// The program cone_parameter_study's own code (runs, table, plots, summary), not installed; the
// case it runs is scenarios/level_ice_cone.hpp, its lists are read by io/lists.hpp.
#pragma once

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/analysis/design_codes.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/lists.hpp"
#include "icedem/io/params.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/scenarios/ice_sheet.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"

namespace icedem::examples {

// The study is written in the names of the library's cone case.
using scenarios::hcp_layers;
using scenarios::LevelIceCone;

/// Parameter study of level ice on a cone (issue 4, item 6): the LevelIceCone case run for every
/// ice thickness h x drift speed v, the mean and maximum horizontal load of each run tabulated and
/// plotted against the ISO 19906 (Croasdale) and Ralston cone loads for the same ice.
///
/// What stays similar from run to run:
/// - the discretisation: every sheet has `layers` HCP layers through its thickness, the sphere
///   radius following from h (radius_for);
/// - the ice seen by the cone: every run lasts until `travel` metres of ice have drifted past first
///   contact, t_end = (gap + travel) / v, so a slow and a fast run break the same length of sheet;
/// - optionally the sheet's size in units of its characteristic length Lc (sheet_length_lc).
struct ConeParameterStudy {
  /// The cone case the study starts from: LevelIceCone's defaults without VTK frames, which nine or
  /// more runs would fill a disk with and a parameter study does not look at.
  static LevelIceCone::Params cone_defaults() {
    LevelIceCone::Params c;
    c.frame_every = 0.0;
    return c;
  }

  /// Every parameter with default, unit and range (io/params.hpp); the cone group takes every
  /// LevelIceCone parameter the study does not set itself (cone.bond_modulus=..., cone.diameter=...).
  struct Params {
    std::string thicknesses = "0.1,0.15,0.2";  ///< ice thicknesses h, m, comma separated
    std::string speeds = "0.25,0.5,1.0";       ///< drift speeds v, m/s, comma separated
    int layers = 4;                            ///< HCP layers of spheres through each thickness
    /// Ice drift after first contact, m. At the end of the thickest default case (h = 0.2 m,
    /// 4 layers, radius 0.029 m) 0.8 m leaves 0.3 m of the default 1.2 m sheet between the cone
    /// face and the driven rear rows.
    double travel = 0.8;
    double sheet_length_lc = 0.0;                 ///< sheet length / Lc of each thickness, -; 0 = cone.sheet_length
    double sheet_width_lc = 0.0;                  ///< sheet width / Lc of each thickness, -; 0 = cone.sheet_width
    LevelIceCone::Params cone = cone_defaults();  ///< every other ice, cone, water and run parameter
    std::string output_dir = "out/cone_study";    ///< study table, design curves, plots, one folder per run
    std::string from_tables;  ///< no runs: merge these study.csv files (comma separated), redo curves and plots

    template <class V>
    void describe(V& v) {
      v("thicknesses", thicknesses, "m", "ice thicknesses h, comma separated, each in (0, 10] m");
      v("speeds", speeds, "m/s", "drift speeds v, comma separated, each in (0, 10] m/s");
      v("layers", layers, "-", io::range(3, 50), "HCP layers through every thickness (sets the sphere radius)");
      v("travel", travel, "m", io::above(0.0),
        "ice drift after first contact; t_end = (cone.gap + travel) / v + cone.ramp_time / 2");
      v("sheet_length_lc", sheet_length_lc, "-", io::at_least(0.0),
        "sheet length in characteristic lengths Lc of each h (0 = cone.sheet_length)");
      v("sheet_width_lc", sheet_width_lc, "-", io::at_least(0.0),
        "sheet width in characteristic lengths Lc of each h (0 = cone.sheet_width)");
      v.group("cone", cone);
      v("output_dir", output_dir, "", "output folder (one subfolder h<h>_v<v> per run)");
      v("from_tables", from_tables, "",
        "no runs: merge these study.csv files (comma separated), redo curves and plots");
    }
  };

  /// One run of the study.
  struct Row {
    double thickness = 0;             ///< h, m
    double speed = 0;                 ///< v, m/s
    double radius = 0;                ///< sphere radius, m
    std::size_t spheres = 0;          ///< elements of the sheet
    std::size_t bonds = 0;            ///< parallel bonds at the start
    double dt = 0;                    ///< time step, s
    double t_end = 0;                 ///< simulated time, s
    double sheet_length = 0;          ///< m
    double sheet_width = 0;           ///< m
    LevelIceCone::Summary summary{};  ///< load statistics, spectrum and design-code loads of the run
    bool ran = false;                 ///< the run finished (false: note says why)
    std::string note;                 ///< why a run failed
  };

  /// Every run, in study order (thickness-major), and the study's wall time.
  struct Outcome {
    std::vector<Row> rows;
    double wall_s = 0;  ///< whole study, s
  };

  /// Sphere radius that packs exactly n HCP layers into thickness h, m. Layers are 2 r sqrt(2/3)
  /// apart and the outer spheres touch both faces (hcp_packing), so
  ///   h = 2 r + (n - 1) 2 r sqrt(2/3)   =>   r = h / (2 (1 + (n - 1) sqrt(2/3))),
  /// the inverse of hcp_layers; the packed sheet is then exactly h thick.
  static double radius_for(double thickness, int layers) {
    const double r = thickness / (2.0 * (1.0 + (layers - 1) * std::sqrt(2.0 / 3.0)));
    if (hcp_layers(thickness, r) != layers)
      throw std::logic_error("radius_for: " + std::to_string(r) + " m packs " +
                             std::to_string(hcp_layers(thickness, r)) + " layers into " + std::to_string(thickness) +
                             " m, not " + std::to_string(layers));
    return r;
  }

  /// A number as the shortest text that reads back to it (folder names, CSV cells).
  static std::string num(double x) {
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, res.ptr);
  }
  /// A number to 4 significant digits, for messages.
  static std::string short_num(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return buf;
  }

  /// The cone case of thickness h and speed v: radius from layers, t_end from travel, sheet size
  /// from Lc where asked, its own output folder. Does not check it; see plan.
  static LevelIceCone::Params case_params(const Params& p, double h, double v) {
    LevelIceCone::Params q = p.cone;
    q.thickness = h;
    q.drift_speed = v;
    q.radius = radius_for(h, p.layers);
    // Drifted distance v (t - ramp/2) once the start-up ramp is over (LevelIceCone::drift_distance).
    q.t_end = (q.gap + p.travel) / v + 0.5 * q.ramp_time;
    if (p.sheet_length_lc > 0 || p.sheet_width_lc > 0) {
      const double lc = analysis::characteristic_length(q.youngs_modulus, h, q.water_density);
      if (p.sheet_length_lc > 0) q.sheet_length = p.sheet_length_lc * lc;
      if (p.sheet_width_lc > 0) q.sheet_width = p.sheet_width_lc * lc;
    }
    q.output_dir = (std::filesystem::path(p.output_dir) / ("h" + num(h) + "_v" + num(v))).string();
    return q;
  }

  /// Every run of the study, thickness-major, each checked as LevelIceCone::build would check it
  /// and with its design-code loads computed, so bad input fails before the first run. Throws
  /// io::ParameterError naming the parameter (and the case, for a bad combination).
  static std::vector<LevelIceCone::Params> plan(const Params& p) {
    io::validate(p);
    const auto hs = io::parse_list(p.thicknesses, "thicknesses", io::above(0.0).upto(10.0), "m");
    const auto vs = io::parse_list(p.speeds, "speeds", io::above(0.0).upto(10.0), "m/s");
    // The study sets these per run; a value given for them would be silently ignored.
    const LevelIceCone::Params d = cone_defaults();
    auto owned = [&](bool changed, const std::string& key, const std::string& by) {
      if (changed)
        throw io::ParameterError("parameter cone." + key + " is set by the study from " + by + "; leave it out");
    };
    owned(p.cone.thickness != d.thickness, "thickness", "thicknesses");
    owned(p.cone.drift_speed != d.drift_speed, "drift_speed", "speeds");
    owned(p.cone.radius != d.radius, "radius", "thicknesses and layers");
    owned(p.cone.t_end != d.t_end, "t_end", "travel: t_end = (cone.gap + travel) / v + cone.ramp_time / 2");
    owned(p.cone.output_dir != d.output_dir, "output_dir", "output_dir");
    owned(p.sheet_length_lc > 0 && p.cone.sheet_length != d.sheet_length, "sheet_length", "sheet_length_lc");
    owned(p.sheet_width_lc > 0 && p.cone.sheet_width != d.sheet_width, "sheet_width", "sheet_width_lc");
    std::vector<LevelIceCone::Params> cases;
    for (double h : hs)
      for (double v : vs) {
        const auto q = case_params(p, h, v);
        try {
          io::validate(q);
          LevelIceCone::check(q);
          (void)LevelIceCone::design_loads(q);      // the design codes' own range checks
        } catch (const std::invalid_argument& e) {  // io::ParameterError and the design codes' range errors
          throw io::ParameterError("case h = " + num(h) + " m, v = " + num(v) + " m/s (radius " + short_num(q.radius) +
                                   " m, sheet " + short_num(q.sheet_length) + " m x " + short_num(q.sheet_width) +
                                   " m): " + e.what());
        }
        cases.push_back(q);
      }
    return cases;
  }

  /// Runs every case into output_dir/h<h>_v<v>/, then writes study.csv, design_curves.csv and the
  /// plots loads_vs_thickness.png and loads_vs_speed.png into output_dir. backend names the backend
  /// in the table. A run that throws is recorded (note) and the study goes on.
  template <class Config>
  static Outcome run(const Params& p, const std::string& backend, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    const auto cases = plan(p);
    // A given time step is checked against the critical one only when a case is built; build
    // every case once now, so a step too large for the smallest spheres fails before any run.
    if (p.cone.dt > 0)
      for (const auto& q : cases) (void)LevelIceCone::build<Config>(q);
    const fs::path dir = p.output_dir;
    fs::create_directories(dir);
    io::write_file_atomically(dir / "params.cfg", [&](std::ostream& os) { io::write_config(os, p); });
    write_design_curves(dir / "design_curves.csv", p, cases);
    const auto t0 = std::chrono::steady_clock::now();
    Outcome out;
    if (!p.from_tables.empty()) {
      // A study run in parts (one GPU job each): the same table, curves and plots as one run.
      std::stringstream ss(p.from_tables);
      std::string backends;
      for (std::string file; std::getline(ss, file, ',');)
        for (auto& r : read_table(file, backends)) {
          out.wall_s += r.summary.wall_s;
          out.rows.push_back(std::move(r));
        }
      std::stable_sort(out.rows.begin(), out.rows.end(), [](const Row& a, const Row& b) {
        return a.thickness < b.thickness || (a.thickness == b.thickness && a.speed < b.speed);
      });
      write_table(dir / "study.csv", out.rows, backends);
      plot(dir, out.rows);
      return out;
    }
    for (std::size_t k = 0; k < cases.size(); ++k) {
      const auto& q = cases[k];
      log << "\n[" << k + 1 << "/" << cases.size() << "] h = " << q.thickness << " m, v = " << q.drift_speed
          << " m/s: radius " << q.radius << " m, t_end " << q.t_end << " s -> " << q.output_dir << "\n";
      Row r;
      r.thickness = q.thickness;
      r.speed = q.drift_speed;
      r.radius = q.radius;
      r.t_end = q.t_end;
      r.sheet_length = q.sheet_length;
      r.sheet_width = q.sheet_width;
      try {
        auto sim = LevelIceCone::build<Config>(q);
        r.spheres = sim.size();
        r.dt = double(sim.dt());
        r.summary = LevelIceCone::run(sim, q, log);
        r.bonds = r.summary.bonds;
        r.ran = true;
      } catch (const std::exception& e) {
        r.note = std::string("failed: ") + e.what();
        log << r.note << "\n";
      }
      out.rows.push_back(r);
      // Rewritten after every run: a study stopped half-way keeps the runs it finished.
      write_table(dir / "study.csv", out.rows, backend);
    }
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    plot(dir, out.rows);
    return out;
  }

  /// study.csv: one row per run; loads in N, the DEM statistics over each run's steady window.
  static void write_table(const std::filesystem::path& file, const std::vector<Row>& rows, const std::string& backend) {
    io::write_file_atomically(file, [&](std::ostream& os) {
      os << "h_m,v_m_per_s,radius_m,spheres,bonds,dt_s,t_end_s,sheet_length_m,sheet_width_m,steady_from_s,"
            "mean_N,std_N,max_N,peak_mean_N,peak_count,dominant_frequency_Hz,breaking_length_over_h,"
            "iso19906_N,ralston_N,mean_over_iso,broken_bonds,tensile_breaks,break_distance_median_over_h,wall_s,"
            "backend,"
            "note\n";
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (const auto& r : rows) {
        const auto& s = r.summary;
        auto val = [&](double x) { return num(r.ran ? x : nan); };
        std::string note = r.note;
        std::replace(note.begin(), note.end(), ',', ';');
        std::replace(note.begin(), note.end(), '\n', ' ');
        os << num(r.thickness) << ',' << num(r.speed) << ',' << num(r.radius) << ',' << r.spheres << ',' << r.bonds
           << ',' << num(r.dt) << ',' << num(r.t_end) << ',' << num(r.sheet_length) << ',' << num(r.sheet_width) << ','
           << val(s.steady_from) << ',' << val(s.fx.mean) << ',' << val(s.fx.std_dev) << ',' << val(s.fx.max) << ','
           << val(s.fx.peak_mean) << ',' << (r.ran ? std::to_string(s.fx.peak_count) : "nan") << ','
           << val(s.dominant_frequency) << ',' << val(s.breaking_length / r.thickness) << ',' << val(s.iso) << ','
           << val(s.ralston) << ',' << val(s.fx.mean / s.iso) << ',' << (r.ran ? std::to_string(s.broken) : "nan")
           << ',' << (r.ran ? std::to_string(s.tensile_breaks) : "nan") << ','
           << val(s.break_distance_median / r.thickness) << ',' << val(s.wall_s) << ',' << backend << ',' << note
           << '\n';
      }
    });
  }

  /// The rows of a study.csv that write_table wrote (from_tables); `backend` collects the
  /// backends named in them. Throws std::runtime_error naming the file for anything else.
  static std::vector<Row> read_table(const std::filesystem::path& file, std::string& backend) {
    const io::TextTable table = io::read_text_table(file, "h_m,v_m_per_s,", "study.csv");
    const auto& col = table.column;
    std::vector<Row> rows;
    for (const auto& c : table.rows) {
      auto num = [&](const char* name) {
        const auto it = col.find(name);
        if (it == col.end()) throw std::runtime_error(file.string() + " has no column " + name);
        try {
          return std::stod(c[it->second]);
        } catch (const std::exception&) {
          throw std::runtime_error(file.string() + ": \"" + c[it->second] + "\" in column " + name +
                                   " is not a number");
        }
      };
      Row r;
      r.thickness = num("h_m");
      r.speed = num("v_m_per_s");
      r.radius = num("radius_m");
      r.spheres = std::size_t(num("spheres"));
      r.bonds = std::size_t(num("bonds"));
      r.dt = num("dt_s");
      r.t_end = num("t_end_s");
      r.sheet_length = num("sheet_length_m");
      r.sheet_width = num("sheet_width_m");
      r.note = c[col.at("note")];
      r.ran = std::isfinite(num("mean_N"));
      auto& s = r.summary;
      s.steady_from = num("steady_from_s");
      s.fx.mean = num("mean_N");
      s.fx.std_dev = num("std_N");
      s.fx.max = num("max_N");
      s.fx.peak_mean = num("peak_mean_N");
      s.fx.peak_count = r.ran ? std::size_t(num("peak_count")) : 0;
      s.dominant_frequency = num("dominant_frequency_Hz");
      s.breaking_length = num("breaking_length_over_h") * r.thickness;
      s.iso = num("iso19906_N");
      s.ralston = num("ralston_N");
      s.broken = r.ran ? std::size_t(num("broken_bonds")) : 0;
      // Columns added later: tables written before them read as NaN / 0.
      if (col.count("break_distance_median_over_h")) {
        s.break_distance_median = num("break_distance_median_over_h") * r.thickness;
        s.tensile_breaks = r.ran ? std::size_t(num("tensile_breaks")) : 0;
      }
      s.bonds = r.bonds;
      s.wall_s = num("wall_s");
      const std::string b = c[col.at("backend")];
      if (backend.find(b) == std::string::npos) backend += (backend.empty() ? "" : "+") + b;
      rows.push_back(r);
    }
    return rows;
  }

  /// design_curves.csv: ISO 19906 and Ralston loads (N) on 50 thicknesses from 0.5 min(h) to
  /// 1.5 max(h), for the cone and ice of the study (cone parameters, h replaced).
  static void write_design_curves(const std::filesystem::path& file, const Params& p,
                                  const std::vector<LevelIceCone::Params>& cases) {
    double lo = cases.front().thickness, hi = lo;
    for (const auto& q : cases) {
      lo = std::min(lo, q.thickness);
      hi = std::max(hi, q.thickness);
    }
    lo *= 0.5;
    hi = std::min(1.5 * hi, 10.0);
    constexpr int n = 50;
    io::CsvWriter c(file, {"h_m", "iso19906_N", "ralston_N", "characteristic_length_m"});
    LevelIceCone::Params q = p.cone;
    for (int k = 0; k < n; ++k) {
      q.thickness = lo + (hi - lo) * k / (n - 1);
      const auto d = LevelIceCone::design_loads(q);
      c.row({q.thickness, d.iso, d.ralston, d.characteristic_length});
    }
    c.flush();
  }

  /// loads_vs_thickness.png (DEM mean and max per speed as points, the design curves as lines) and
  /// loads_vs_speed.png (DEM mean and max per thickness, joined along v; the design loads of each
  /// thickness in the legend). Data files under output_dir/plot_data. The y axis
  /// is logarithmic: DEM and design loads may lie orders of magnitude apart. Never throws for a
  /// missing gnuplot (io::plot_png).
  static void plot(const std::filesystem::path& dir, const std::vector<Row>& rows) {
    namespace fs = std::filesystem;
    const fs::path data = dir / "plot_data";
    fs::create_directories(data);
    std::vector<double> hs, vs;
    for (const auto& r : rows) {
      if (!r.ran) continue;
      if (std::find(hs.begin(), hs.end(), r.thickness) == hs.end()) hs.push_back(r.thickness);
      if (std::find(vs.begin(), vs.end(), r.speed) == vs.end()) vs.push_back(r.speed);
    }
    if (hs.empty()) return;

    io::XyPlotSpec by_h{.title = "horizontal ice load on the cone against ice thickness",
                        .x_label = "ice thickness h [m]",
                        .y_label = "horizontal load [N] (log scale)",
                        .png = dir / "loads_vs_thickness.png",
                        .log_y = true};
    for (double v : vs) {
      const fs::path file = data / ("dem_v" + num(v) + ".csv");
      io::CsvWriter c(file, {"h_m", "mean_N", "max_N"});
      for (const auto& r : rows)
        if (r.ran && r.speed == v) c.row({r.thickness, r.summary.fx.mean, r.summary.fx.max});
      c.flush();
      by_h.series.push_back({file, "h_m", "mean_N", "DEM mean, v = " + num(v) + " m/s", io::PlotStyle::points});
      by_h.series.push_back({file, "h_m", "max_N", "DEM max, v = " + num(v) + " m/s", io::PlotStyle::points});
    }
    by_h.series.push_back({dir / "design_curves.csv", "h_m", "iso19906_N", "ISO 19906", io::PlotStyle::lines});
    by_h.series.push_back({dir / "design_curves.csv", "h_m", "ralston_N", "Ralston", io::PlotStyle::lines});
    io::plot_png(by_h);

    // ISO 19906 and Ralston do not depend on v; their value for each h goes into the legend rather
    // than as horizontal lines, which would need more colours than gnuplot's cycle has.
    io::XyPlotSpec by_v{.title = "horizontal ice load against drift speed (ISO 19906 and Ralston do not depend on v)",
                        .x_label = "drift speed v [m/s]",
                        .y_label = "horizontal load [N] (log scale)",
                        .png = dir / "loads_vs_speed.png",
                        .log_y = true};
    for (double h : hs) {
      const fs::path file = data / ("dem_h" + num(h) + ".csv");
      std::vector<const Row*> at_h;
      for (const auto& r : rows)
        if (r.ran && r.thickness == h) at_h.push_back(&r);
      // Joined by lines, so in order of speed whatever the order of the speeds list.
      std::sort(at_h.begin(), at_h.end(), [](const Row* a, const Row* b) { return a->speed < b->speed; });
      io::CsvWriter c(file, {"v_m_per_s", "mean_N", "max_N"});
      for (const Row* r : at_h) c.row({r->speed, r->summary.fx.mean, r->summary.fx.max});
      c.flush();
      const auto& s = at_h.front()->summary;
      const std::string at = ", h = " + num(h) + " m";
      const std::string codes = " (ISO 19906 " + short_num(s.iso) + " N, Ralston " + short_num(s.ralston) + " N)";
      by_v.series.push_back({file, "v_m_per_s", "mean_N", "DEM mean" + at + codes, io::PlotStyle::linespoints});
      by_v.series.push_back({file, "v_m_per_s", "max_N", "DEM max" + at, io::PlotStyle::linespoints});
    }
    io::plot_png(by_v);
  }

  /// One line per run: loads beside the design codes; returns 0 when every run finished, broke
  /// bonds and loaded the cone along the drift (positive mean horizontal load).
  static int print_summary(std::ostream& os, const Outcome& o, const Params& p) {
    char buf[512];
    os << "\ncone parameter study: " << o.rows.size() << " runs in " << o.wall_s << " s; table "
       << (std::filesystem::path(p.output_dir) / "study.csv").string() << "\n";
    std::snprintf(buf, sizeof buf, "%7s %6s %11s %11s %11s %11s %11s %8s %7s %7s %8s\n", "h [m]", "v[m/s]", "mean [N]",
                  "max [N]", "peaks [N]", "ISO [N]", "Ralston [N]", "mean/ISO", "L_b/h", "L_t/h", "wall [s]");
    os << buf;
    bool all_good = !o.rows.empty();
    for (const auto& r : o.rows) {
      const auto& s = r.summary;
      const bool good = r.ran && s.broken > 0 && s.fx.mean > 0;
      all_good = all_good && good;
      if (!r.ran) {
        std::snprintf(buf, sizeof buf, "%7.4g %6.3g  %s\n", r.thickness, r.speed, r.note.c_str());
      } else {
        std::snprintf(buf, sizeof buf, "%7.4g %6.3g %11.4g %11.4g %11.4g %11.4g %11.4g %8.3g %7.3g %7.3g %8.1f%s\n",
                      r.thickness, r.speed, s.fx.mean, s.fx.max, s.fx.peak_mean, s.iso, s.ralston, s.fx.mean / s.iso,
                      s.breaking_length / r.thickness, s.break_distance_median / r.thickness, s.wall_s,
                      good ? "" : (s.broken == 0 ? "  no bond broke" : "  mean load not positive"));
      }
      os << buf;
    }
    os << "(mean, max and mean of peaks of -Fx over each run's steady window; ISO 19906 and Ralston with sigma_f = "
       << p.cone.flexural_strength << " Pa, E = " << p.cone.youngs_modulus
       << " Pa; L_b = v / f_dominant; L_t = median distance of the tensile breaks from the waterline circle)\n";
    return all_good ? 0 : 1;
  }
};

}  // namespace icedem::examples
