// SPDX-License-Identifier: MIT
// The source paper's particle-size study: every Table 1 specimen at several D/L, one table, fits and plots.
// The program size_effect_study's own code, not installed; its tests are scenarios/uniaxial_compression.hpp
// and scenarios/three_point_bending.hpp, its fits analysis/fit.hpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "icedem/analysis/fit.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/params.hpp"
#include "icedem/io/plot.hpp"
#include "icedem/scenarios/three_point_bending.hpp"
#include "icedem/scenarios/uniaxial_compression.hpp"

namespace icedem::examples {

// The study is written in the names of the library's laboratory.
using scenarios::BondedIceParams;
using scenarios::hcp_specimen;
using scenarios::PackingParams;
using scenarios::predicted_size;
using scenarios::ThreePointBending;
using scenarios::UniaxialCompression;

/// Size-effect study (source paper sec. 2.1, Table 1, Figs. 3-5): uniaxial compression of
/// a x a x 2.5 a prisms and three-point bending of b x b x L0 beams, each specimen at several
/// relative particle sizes D/L (L = a, or L = h = b), with the same micro-parameters.
/// Geometrically similar runs are made equally quasi-static by one platen speed (compression,
/// strain rate = speed / H) and one loader speed (bending) for every size: the time to failure
/// and the lowest natural period then both grow in proportion to the specimen size.
struct SizeEffectStudy {
  struct Params {
    std::string compression_specimens =
        "70x70x175,100x100x250,150x150x375,200x200x500,1000x1000x2500,2000x2000x5000";       ///< a x a x H, mm
    std::string bending_specimens = "37.5x37.5x250,75x75x500,112.5x112.5x750,150x150x1000";  ///< b x h x L0, mm
    std::string compression_d_over_l = "0.2,0.1,0.05";                                       ///< D/a values
    std::string bending_d_over_l = "0.25,0.125,0.0833333333";                                ///< D/h values
    long max_particles = 0;  ///< skip runs with more spheres (0 = no limit)
    bool quick = false;      ///< CI subset: the smallest specimen of each test at coarse D/L
    PackingParams packing{};
    BondedIceParams ice{};
    double platen_speed = 0.0875;  ///< approach speed of the platens, m/s (0.5 1/s on the 175 mm prism)
    double loader_speed = 0.025;   ///< bending loader speed, m/s
    double local_damping = 0.7;    ///< -
    double dt_safety = 0.35;       ///< fraction of the critical step (as compression and bending)
    std::string output_dir = "out/size_effect";
    bool write_runs = false;  ///< keep every run's curves in output_dir/runs/
    std::string from_tables;  ///< no runs: fit and plot the rows of these table.csv files (comma separated)

    template <class V>
    void describe(V& v) {
      v("compression_specimens", compression_specimens, "mm", "compression prisms a x a x H, comma separated, or none");
      v("bending_specimens", bending_specimens, "mm", "bending beams b x h x L0, comma separated, or none");
      v("compression_d_over_l", compression_d_over_l, "-", "D/a values, comma separated");
      v("bending_d_over_l", bending_d_over_l, "-", "D/h values, comma separated");
      v("max_particles", max_particles, "-", io::range(0, 1e12), "skip runs with more spheres (0 = no limit)");
      v("quick", quick, "", "CI subset: smallest specimens, D/L 0.25/0.2/0.1667 (compression), 0.333/0.286/0.25");
      v.group("packing", packing);
      v.group("ice", ice);
      v("platen_speed", platen_speed, "m/s", io::above(0.0).upto(100.0), "platen approach speed");
      v("loader_speed", loader_speed, "m/s", io::above(0.0).upto(100.0), "bending loader speed");
      v("local_damping", local_damping, "-", io::at_least(0.0).below(1.0), "Cundall local damping");
      v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
      v("output_dir", output_dir, "", "output folder");
      v("write_runs", write_runs, "", "keep each run's curves under output_dir/runs");
      v("from_tables", from_tables, "", "no runs: merge these table.csv files (comma separated), fit and plot");
    }
  };

  /// One run of the study.
  struct Row {
    std::string test;      ///< "compression" or "bending"
    std::string specimen;  ///< e.g. "70x70x175" (mm)
    double length = 0;     ///< L, m
    double diameter = 0;   ///< D, m
    double d_over_l = 0;   ///< -
    std::size_t particles = 0, bonds = 0;
    double youngs_modulus = 0;      ///< compression: platen strain; bending: beam deflection, Pa
    double youngs_modulus_alt = 0;  ///< compression: gauge strain; bending: loader travel, Pa
    double strength = 0;            ///< sigma_c or sigma_f, Pa
    double first_crack = 0;         ///< bending: sigma at the first bond break, Pa
    /// Part of the nominal section the spheres fill: compression A_packed / a^2; bending
    /// I_packed / I (for E) and b_p h_p^2 / (b h^2) (for sigma_f), with the spheres' extents.
    double fill_modulus = 1, fill_strength = 1;
    double run_time = 0;  ///< s
    std::uint64_t steps = 0;
    bool ok = false;
    std::string note;
  };

  /// A straight-line fit of one quantity against D/L over every specimen of a test.
  struct Fit {
    std::string quantity;
    analysis::LinearFit line;
    std::size_t points = 0;
  };

  struct Outcome {
    std::vector<Row> rows;
    std::vector<Fit> fits;
    double wall_s = 0;
  };

  /// Dimensions "AxBxC" (mm) as metres; throws io::ParameterError naming the key.
  static std::vector<std::array<double, 3>> parse_specimens(const std::string& list, const std::string& key) {
    std::vector<std::array<double, 3>> out;
    if (list == "none") return out;  // this test is not run (e.g. one test per GPU job)
    std::stringstream ss(list);
    for (std::string item; std::getline(ss, item, ',');) {
      std::array<double, 3> d{};
      std::stringstream is(item);
      std::string part;
      int k = 0;
      while (std::getline(is, part, 'x')) {
        if (k >= 3) break;
        try {
          std::size_t used = 0;
          d[k] = std::stod(part, &used) * 1e-3;
          if (part.find_first_not_of(" \t", used) != std::string::npos) throw std::invalid_argument(part);
        } catch (const std::exception&) {
          throw io::ParameterError(key + ": \"" + item + "\" is not A x B x C in mm, e.g. 70x70x175");
        }
        ++k;
      }
      if (k != 3 || !(d[0] > 0 && d[1] > 0 && d[2] > 0))
        throw io::ParameterError(key + ": \"" + item + "\" is not three positive sizes A x B x C in mm");
      out.push_back(d);
    }
    if (out.empty()) throw io::ParameterError(key + " lists no specimen");
    return out;
  }
  static std::vector<double> parse_values(const std::string& list, const std::string& key) {
    std::vector<double> out;
    std::stringstream ss(list);
    for (std::string item; std::getline(ss, item, ',');) {
      double v = 0;
      try {
        v = std::stod(item);
      } catch (const std::exception&) {
        throw io::ParameterError(key + ": \"" + item + "\" is not a number");
      }
      if (!(v > 0 && v <= 0.5)) throw io::ParameterError(key + ": D/L = " + item + " is outside (0, 0.5]");
      out.push_back(v);
    }
    if (out.empty()) throw io::ParameterError(key + " lists no D/L value");
    return out;
  }
  static std::string mm_name(const std::array<double, 3>& d) {
    std::ostringstream os;
    os << d[0] * 1e3 << "x" << d[1] * 1e3 << "x" << d[2] * 1e3;
    return os.str();
  }

  /// The study as run: quick mode replaces the lists and speeds still at their defaults.
  static Params effective(Params p) {
    if (!p.quick) return p;
    const Params d{};
    if (p.compression_specimens == d.compression_specimens)
      p.compression_specimens = p.compression_specimens.substr(0, p.compression_specimens.find(','));
    if (p.bending_specimens == d.bending_specimens)
      p.bending_specimens = p.bending_specimens.substr(0, p.bending_specimens.find(','));
    if (p.compression_d_over_l == d.compression_d_over_l) p.compression_d_over_l = "0.25,0.2,0.1666666667";
    if (p.bending_d_over_l == d.bending_d_over_l) p.bending_d_over_l = "0.3333333333,0.2857142857,0.25";
    if (p.loader_speed == d.loader_speed) p.loader_speed = 0.05;
    return p;
  }

  /// Runs every test, writes table.csv, fits.csv and the plots into output_dir. backend names
  /// the backend in the table.
  template <class Config>
  static Outcome run(const Params& params, const std::string& backend, std::ostream& log = std::cout) {
    namespace fs = std::filesystem;
    io::validate(params);
    const Params p = effective(params);
    const auto comp = parse_specimens(p.compression_specimens, "compression_specimens");
    const auto bend = parse_specimens(p.bending_specimens, "bending_specimens");
    if (comp.empty() && bend.empty())
      throw io::ParameterError("compression_specimens and bending_specimens are both none: nothing to run");
    const auto comp_dl = parse_values(p.compression_d_over_l, "compression_d_over_l");
    const auto bend_dl = parse_values(p.bending_d_over_l, "bending_d_over_l");
    const fs::path dir = p.output_dir;
    fs::create_directories(dir);
    io::write_file_atomically(dir / "params.cfg", [&](std::ostream& os) { io::write_config(os, params); });
    const auto t0 = std::chrono::steady_clock::now();
    Outcome out;
    if (!p.from_tables.empty()) {
      std::stringstream ss(p.from_tables);
      std::string backends;
      for (std::string file; std::getline(ss, file, ',');) {
        for (auto& r : read_table(file, backends)) out.rows.push_back(r);
      }
      write_table(dir / "table.csv", out.rows, backends);
      out.fits = fit_and_plot(dir, out.rows);
      for (const auto& r : out.rows) out.wall_s += r.run_time;
      return out;
    }
    const std::size_t total = comp.size() * comp_dl.size() + bend.size() * bend_dl.size();
    std::size_t index = 0;
    auto skipped = [&](std::size_t n) { return p.max_particles > 0 && n > std::size_t(p.max_particles); };
    auto report = [&](const Row& r) {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "[%zu/%zu] %-11s %-17s D/L = %.4g: %zu spheres, E = %.4g Pa, sigma = %.4g Pa, %.1f s%s%s\n", index,
                    total, r.test.c_str(), r.specimen.c_str(), r.d_over_l, r.particles, r.youngs_modulus, r.strength,
                    r.run_time, r.note.empty() ? "" : "  ", r.note.c_str());
      log << buf << std::flush;
    };
    for (const auto& d : comp)
      for (double dl : comp_dl) {
        ++index;
        UniaxialCompression::Params q;
        q.side = d[0];
        q.height = d[2];
        q.diameter = dl * d[0];
        q.packing = p.packing;
        q.ice = p.ice;
        q.strain_rate = p.platen_speed / d[2];
        q.local_damping = p.local_damping;
        q.dt_safety = p.dt_safety;
        q.rate_check = false;
        q.write_files = p.write_runs;
        q.output_dir = (dir / "runs" / ("compression_" + mm_name(d) + "_DL" + std::to_string(dl))).string();
        Row r;
        r.test = "compression";
        r.specimen = mm_name(d);
        r.length = d[0];
        r.diameter = q.diameter;
        r.d_over_l = dl;
        r.particles = predicted_size({d[0], d[0], d[2]}, q.diameter, p.packing);
        if (skipped(r.particles)) {
          r.note = "skipped (max_particles)";
        } else {
          try {
            auto sim = UniaxialCompression::build<Config>(q);
            std::ostringstream quiet;
            const auto res = UniaxialCompression::run(sim, q, quiet);
            r.particles = res.particles;
            r.bonds = res.bonds;
            r.youngs_modulus = res.youngs_modulus;
            r.youngs_modulus_alt = res.youngs_modulus_gauge;
            r.strength = res.strength;
            r.fill_modulus = r.fill_strength = res.packed_area / (q.side * q.side);
            r.run_time = res.wall_s;
            r.steps = res.steps;
            r.ok = res.failed;
            if (!res.failed) r.note = "did not fail";
          } catch (const std::exception& e) {
            r.note = std::string("failed: ") + e.what();
            std::replace(r.note.begin(), r.note.end(), ',', ';');
          }
        }
        report(r);
        out.rows.push_back(r);
      }
    for (const auto& d : bend)
      for (double dl : bend_dl) {
        ++index;
        ThreePointBending::Params q;
        q.width = d[0];
        q.depth = d[1];
        q.span = d[2];
        q.diameter = dl * d[1];
        q.packing = p.packing;
        q.ice = p.ice;
        q.loader_speed = p.loader_speed;
        q.local_damping = p.local_damping;
        q.dt_safety = p.dt_safety;
        q.rate_check = false;
        q.write_files = p.write_runs;
        q.output_dir = (dir / "runs" / ("bending_" + mm_name(d) + "_DL" + std::to_string(dl))).string();
        Row r;
        r.test = "bending";
        r.specimen = mm_name(d);
        r.length = d[1];
        r.diameter = q.diameter;
        r.d_over_l = dl;
        r.particles = predicted_size({ThreePointBending::length(q), q.width, q.depth}, q.diameter, p.packing);
        if (skipped(r.particles)) {
          r.note = "skipped (max_particles)";
        } else {
          try {
            auto sim = ThreePointBending::build<Config>(q);
            std::ostringstream quiet;
            const auto res = ThreePointBending::run(sim, q, quiet);
            r.particles = res.particles;
            r.bonds = res.bonds;
            r.youngs_modulus = res.youngs_modulus;
            r.youngs_modulus_alt = res.youngs_modulus_loader;
            r.strength = res.flexural_strength;
            r.first_crack = res.first_crack_strength;
            r.fill_modulus = res.packed_width * std::pow(res.packed_depth, 3) / (q.width * std::pow(q.depth, 3));
            r.fill_strength = res.packed_width * std::pow(res.packed_depth, 2) / (q.width * std::pow(q.depth, 2));
            r.run_time = res.wall_s;
            r.steps = res.steps;
            r.ok = res.failed;
            if (!res.failed) r.note = "did not fail";
          } catch (const std::exception& e) {
            r.note = std::string("failed: ") + e.what();
            std::replace(r.note.begin(), r.note.end(), ',', ';');
          }
        }
        report(r);
        out.rows.push_back(r);
      }
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_table(dir / "table.csv", out.rows, backend);
    out.fits = fit_and_plot(dir, out.rows);
    return out;
  }

  /// Rows of a table.csv written by write_table; the backend of the last row read goes to
  /// backend. Throws std::runtime_error for a file that is not such a table.
  static std::vector<Row> read_table(const std::filesystem::path& file, std::string& backend) {
    const io::TextTable table = io::read_text_table(file, "test,specimen_mm,", "study table.csv");
    const auto& col = table.column;
    std::vector<Row> rows;
    for (const char* need : {"test", "specimen_mm", "L_m", "D_m", "D_over_L", "particles", "bonds", "E_Pa", "E_alt_Pa",
                             "sigma_c_Pa", "sigma_f_Pa", "run_time_s", "steps", "backend"})
      if (!col.count(need)) throw std::runtime_error(file.string() + " has no column " + need);
    for (const auto& c : table.rows) {
      auto num = [&](const char* name) { return std::stod(c[col.at(name)]); };
      Row r;
      r.test = c[col.at("test")];
      r.specimen = c[col.at("specimen_mm")];
      r.length = num("L_m");
      r.diameter = num("D_m");
      r.d_over_l = num("D_over_L");
      r.particles = std::size_t(num("particles"));
      r.bonds = std::size_t(num("bonds"));
      r.youngs_modulus = num("E_Pa");
      r.youngs_modulus_alt = num("E_alt_Pa");
      r.strength = num(r.test == "compression" ? "sigma_c_Pa" : "sigma_f_Pa");
      r.first_crack = col.count("sigma_f_first_crack_Pa") ? num("sigma_f_first_crack_Pa") : std::nan("");
      r.run_time = num("run_time_s");
      r.steps = std::uint64_t(num("steps"));
      backend = c[col.at("backend")];
      r.note = col.count("note") ? c[col.at("note")] : "";
      if (col.count("fill_modulus")) {
        r.fill_modulus = num("fill_modulus");
        r.fill_strength = num("fill_strength");
      } else {
        // Older tables: the fill of an HCP specimen follows from its geometry alone.
        const auto d = parse_specimens(r.specimen, "specimen_mm").front();
        if (r.test == "compression") {
          const auto [lo, hi] = hcp_specimen({}, {d[0], d[1], d[2]}, r.diameter).extent();
          r.fill_modulus = r.fill_strength = (hi.x - lo.x) * (hi.y - lo.y) / (d[0] * d[1]);
        } else {
          const double len = d[2] + 2 * ThreePointBending::Params{}.overhang * d[1];
          const auto [lo, hi] = hcp_specimen({}, {len, d[0], d[1]}, r.diameter).extent();
          const double bp = hi.y - lo.y, hp = hi.z - lo.z;
          r.fill_modulus = bp * hp * hp * hp / (d[0] * d[1] * d[1] * d[1]);
          r.fill_strength = bp * hp * hp / (d[0] * d[1] * d[1]);
        }
      }
      r.ok = std::isfinite(r.strength) && std::isfinite(r.youngs_modulus);
      rows.push_back(r);
    }
    return rows;
  }

  static void write_table(const std::filesystem::path& file, const std::vector<Row>& rows, const std::string& backend) {
    io::write_file_atomically(file, [&](std::ostream& os) {
      os << "test,specimen_mm,L_m,D_m,D_over_L,particles,bonds,E_Pa,E_alt_Pa,sigma_c_Pa,sigma_f_Pa,"
            "sigma_f_first_crack_Pa,fill_modulus,fill_strength,run_time_s,steps,backend,note\n";
      os << std::setprecision(10);
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (const auto& r : rows) {
        const bool c = r.test == "compression";
        auto num = [&](double v) { return r.ok ? v : nan; };
        os << r.test << ',' << r.specimen << ',' << r.length << ',' << r.diameter << ',' << r.d_over_l << ','
           << r.particles << ',' << r.bonds << ',' << num(r.youngs_modulus) << ',' << num(r.youngs_modulus_alt) << ','
           << (c ? num(r.strength) : nan) << ',' << (c ? nan : num(r.strength)) << ',' << (c ? nan : num(r.first_crack))
           << ',' << r.fill_modulus << ',' << r.fill_strength << ',' << r.run_time << ',' << r.steps << ',' << backend
           << ',' << r.note << '\n';
      }
    });
  }

  /// One straight-line fit per quantity over all specimens, points CSVs per specimen, a fit
  /// line CSV, fits.csv and one PNG per quantity (all specimen sizes on one plot, Figs. 3-5).
  static std::vector<Fit> fit_and_plot(const std::filesystem::path& dir, const std::vector<Row>& rows) {
    namespace fs = std::filesystem;
    struct Quantity {
      std::string name, test, label, title;
      std::function<double(const Row&)> value;
    };
    const std::vector<Quantity> qs = {
        {"E_compression", "compression", "E [Pa]", "Young's modulus from uniaxial compression (platen strain)",
         [](const Row& r) { return r.youngs_modulus; }},
        {"E_compression_gauge", "compression", "E [Pa]", "Young's modulus from uniaxial compression (gauge strain)",
         [](const Row& r) { return r.youngs_modulus_alt; }},
        {"E_bending", "bending", "E [Pa]", "Young's modulus from three-point bending (beam deflection)",
         [](const Row& r) { return r.youngs_modulus; }},
        {"sigma_c", "compression", "sigma_c [Pa]", "uniaxial compressive strength",
         [](const Row& r) { return r.strength; }},
        {"sigma_f", "bending", "sigma_f [Pa]", "flexural strength", [](const Row& r) { return r.strength; }},
        {"sigma_f_first_crack", "bending", "sigma_f [Pa]", "flexural stress at the first bond break",
         [](const Row& r) { return r.first_crack; }},
        {"E_compression_gauge_packed", "compression", "E [Pa]",
         "compression E (gauge strain) on the area the spheres fill",
         [](const Row& r) { return r.youngs_modulus_alt / r.fill_modulus; }},
        {"E_bending_packed", "bending", "E [Pa]", "bending E on the I of the section the spheres fill",
         [](const Row& r) { return r.youngs_modulus / r.fill_modulus; }},
        {"sigma_c_packed", "compression", "sigma_c [Pa]", "sigma_c on the area the spheres fill",
         [](const Row& r) { return r.strength / r.fill_strength; }},
        {"sigma_f_packed", "bending", "sigma_f [Pa]", "sigma_f on the section the spheres fill",
         [](const Row& r) { return r.strength / r.fill_strength; }},
    };
    const fs::path data = dir / "plot_data";
    fs::create_directories(data);
    std::vector<Fit> fits;
    // fits.csv whole or not at all, after the loop (io::write_file_atomically).
    std::ostringstream fcsv;
    fcsv << "quantity,slope_Pa,intercept_Pa,r2,points,slope_over_intercept\n" << std::setprecision(10);
    for (const auto& q : qs) {
      std::vector<double> x, y;
      std::map<std::string, std::vector<std::pair<double, double>>> by_specimen;
      std::vector<std::string> order;
      for (const auto& r : rows) {
        if (r.test != q.test || !r.ok || !std::isfinite(q.value(r))) continue;
        x.push_back(r.d_over_l);
        y.push_back(q.value(r));
        if (!by_specimen.count(r.specimen)) order.push_back(r.specimen);
        by_specimen[r.specimen].push_back({r.d_over_l, q.value(r)});
      }
      if (x.size() < 2 || *std::min_element(x.begin(), x.end()) == *std::max_element(x.begin(), x.end())) continue;
      Fit f{q.name, analysis::linear_fit(x, y), x.size()};
      fits.push_back(f);
      fcsv << q.name << ',' << f.line.slope << ',' << f.line.intercept << ',' << f.line.r2 << ',' << f.points << ','
           << f.line.slope / f.line.intercept << '\n';
      char buf[256];
      io::XyPlotSpec plot;
      plot.title = q.title + " against D/L";
      plot.x_label = "relative particle size D/L [-]";
      plot.y_label = q.label;
      plot.png = dir / (q.name + "_vs_DL.png");
      for (const auto& s : order) {
        const fs::path file = data / (q.name + "_" + s + ".csv");
        io::CsvWriter c(file, {"D_over_L", "value"});
        for (const auto& [a, b] : by_specimen[s]) c.row({a, b});
        c.flush();
        plot.series.push_back({file, "D_over_L", "value", s + " mm", io::PlotStyle::points});
      }
      const fs::path line = data / (q.name + "_fit.csv");
      {
        io::CsvWriter c(line, {"D_over_L", "value"});
        const double xmax = *std::max_element(x.begin(), x.end()) * 1.05;
        c.row({0.0, f.line.intercept});
        c.row({xmax, f.line.intercept + f.line.slope * xmax});
      }
      std::snprintf(buf, sizeof buf, "fit: %.3g %+.3g D/L, R^2 = %.3f", f.line.intercept, f.line.slope, f.line.r2);
      plot.series.push_back({line, "D_over_L", "value", buf, io::PlotStyle::lines});
      io::plot_png(plot);
    }
    io::write_text_file(dir / "fits.csv", fcsv.str());
    return fits;
  }

  /// Prints the fits; returns 0 when every run that was not skipped failed its specimen and
  /// each test has a fit.
  static int print_summary(std::ostream& os, const Outcome& o, const Params& p) {
    std::size_t ran = 0, bad = 0, skipped = 0;
    for (const auto& r : o.rows) {
      if (r.note.starts_with("skipped")) {
        ++skipped;
        continue;
      }
      ++ran;
      if (!r.ok) ++bad;
    }
    os << "size-effect study: " << ran << " runs (" << skipped << " skipped, " << bad << " without failure) in "
       << o.wall_s << " s; table " << (std::filesystem::path(p.output_dir) / "table.csv").string() << "\n";
    for (const auto& f : o.fits) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "  %-26s = %.4g + (%.4g) D/L   R^2 = %.4f  (%zu points, slope/intercept %.3f)\n",
                    f.quantity.c_str(), f.line.intercept, f.line.slope, f.line.r2, f.points,
                    f.line.slope / f.line.intercept);
      os << buf;
    }
    return (bad == 0 && ran > 0 && o.fits.size() >= 2) ? 0 : 1;
  }
};

}  // namespace icedem::examples
