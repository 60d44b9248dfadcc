// SPDX-License-Identifier: MIT
// Optional PNG plots of CSV columns through gnuplot, with the .gp script kept beside the PNG.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

// Plots are a convenience on top of the CSV files, which hold the results: a missing gnuplot or a
// bad column name must not end a run that took hours. So plot_png never throws for such problems;
// it prints one line to stderr and returns false.

namespace icedem::io {

/// How a series is drawn.
enum class PlotStyle {
  lines,        ///< solid line (time histories, fitted curves)
  points,       ///< markers only (measurements, scatter)
  linespoints,  ///< line with markers
};

/// A shaded range of x drawn behind the curves, with a legend label (a design band, say).
struct XBand {
  double lo = 0, hi = 0;  ///< x range, in x's unit
  std::string label{};
};

/// Several columns of one CSV file against one x column (a load time history, say).
/// Fields are in declaration order for designated initialisers:
/// `io::PlotSpec{.csv = "out/loads.csv", .x = "t", .y = {"Fx", "Fy"}, .png = "out/loads.png"}`.
struct PlotSpec {
  std::filesystem::path csv{};         ///< CSV file with a header row (as CsvWriter writes)
  std::string x{};                     ///< header name of the x column
  std::vector<std::string> y{};        ///< header names of the y columns, one curve each
  std::vector<std::string> titles{};   ///< legend entry per y column; empty: the column names
  std::string title{};                 ///< plot title
  std::string x_label{};               ///< x axis label with unit, e.g. "time [s]"
  std::string y_label{};               ///< y axis label with unit, e.g. "force [N]"
  std::filesystem::path png{};         ///< output image; the script is written beside it as <stem>.gp
  bool log_x = false;                  ///< logarithmic x axis
  bool log_y = false;                  ///< logarithmic y axis
  PlotStyle style = PlotStyle::lines;  ///< style of every curve
  int width_px = 1200;                 ///< image width, pixels
  int height_px = 750;                 ///< image height, pixels
  std::string gnuplot = "gnuplot";     ///< gnuplot executable: a name looked up in PATH, or a path
  std::vector<XBand> bands{};          ///< shaded x ranges behind the curves
  double x_min = 0, x_max = 0;         ///< x range; both 0: gnuplot's own
};

/// One series of an XyPlotSpec: a y column against an x column of some CSV file.
struct PlotSeries {
  std::filesystem::path csv{};          ///< CSV file with a header row
  std::string x{};                      ///< header name of the x column
  std::string y{};                      ///< header name of the y column
  std::string title{};                  ///< legend entry; empty: the y column name
  PlotStyle style = PlotStyle::points;  ///< markers for data, lines for a fit
};

/// Series from different CSV files on shared axes, each with its own style: e.g. measured strengths
/// as points and a fitted size-effect law as a line.
struct XyPlotSpec {
  std::vector<PlotSeries> series{};  ///< drawn in order
  std::string title{};               ///< plot title
  std::string x_label{};             ///< x axis label with unit
  std::string y_label{};             ///< y axis label with unit
  std::filesystem::path png{};       ///< output image; the script is written beside it as <stem>.gp
  bool log_x = false;                ///< logarithmic x axis
  bool log_y = false;                ///< logarithmic y axis
  int width_px = 1200;               ///< image width, pixels
  int height_px = 750;               ///< image height, pixels
  std::string gnuplot = "gnuplot";   ///< gnuplot executable: a name looked up in PATH, or a path
  std::vector<XBand> bands{};        ///< shaded x ranges behind the curves
  double x_min = 0, x_max = 0;       ///< x range; both 0: gnuplot's own
};

/// The XyPlotSpec that draws a PlotSpec: one series per y column.
[[nodiscard]] inline XyPlotSpec to_xy_plot(const PlotSpec& s) {
  XyPlotSpec xy{{},         s.title,     s.x_label, s.y_label, s.png,   s.log_x, s.log_y,
                s.width_px, s.height_px, s.gnuplot, s.bands,   s.x_min, s.x_max};
  for (std::size_t i = 0; i < s.y.size(); ++i)
    xy.series.push_back({s.csv, s.x, s.y[i], i < s.titles.size() ? s.titles[i] : std::string(), s.style});
  return xy;
}

namespace detail {

/// gnuplot single-quoted string: no escapes inside, a quote is written twice.
inline std::string gp_quote(std::string_view s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("''") : std::string(1, c);
  return r + "'";
}

/// POSIX shell single-quoted word.
inline std::string sh_quote(std::string_view s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

/// 1-based column numbers of the named columns and the number of lines up to the header row,
/// read from the CSV's header; or the reason it failed.
struct CsvColumns {
  std::size_t header_line = 0;  ///< lines before and including the header (gnuplot's `skip`)
  std::size_t x = 0, y = 0;     ///< 1-based column numbers
};

inline std::optional<CsvColumns> find_columns(const std::filesystem::path& csv, std::string_view x, std::string_view y,
                                              std::string& why) {
  std::ifstream in(csv);
  if (!in) {
    why = "cannot read " + csv.string();
    return std::nullopt;
  }
  std::string line;
  CsvColumns c;
  while (std::getline(in, line)) {
    ++c.header_line;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> names;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      const auto a = cell.find_first_not_of(" \t\r");
      const auto b = cell.find_last_not_of(" \t\r");
      names.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == x && c.x == 0) c.x = i + 1;
      if (names[i] == y && c.y == 0) c.y = i + 1;
    }
    if (c.x == 0 || c.y == 0) {
      why = csv.string() + " has no column \"" + std::string(c.x == 0 ? x : y) + "\"";
      return std::nullopt;
    }
    return c;
  }
  why = csv.string() + " has no header row";
  return std::nullopt;
}

/// True if gnuplot (a name in PATH, or a path) can be executed.
inline bool executable_found(const std::string& program) {
  if (program.empty()) return false;
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream ss(path);
  for (std::string dir; std::getline(ss, dir, ':');) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return true;
  }
  return false;
}

inline void plot_warning(const std::filesystem::path& png, const std::string& why) {
  std::cerr << "icedem: plot " << png.string() << " skipped: " << why << '\n';
}

}  // namespace detail

/// The gnuplot script that draws spec, with file paths relative to the PNG's folder (where the script
/// lives and gnuplot runs); or nothing, with the reason in why, if a file or column is missing.
[[nodiscard]] inline std::optional<std::string> gnuplot_script(const XyPlotSpec& spec, std::string& why) {
  if (spec.series.empty()) {
    why = "no series to plot";
    return std::nullopt;
  }
  if (spec.png.empty()) {
    why = "no output file given";
    return std::nullopt;
  }
  const std::filesystem::path dir = spec.png.has_parent_path() ? spec.png.parent_path() : std::filesystem::path(".");
  std::ostringstream gp;
  gp << "# Written by icedem. Re-run (or edit, then re-run) in this folder:  gnuplot " << spec.png.stem().string()
     << ".gp\n";
  // noenhanced: labels such as "F_x [N]" are printed as written, not with a subscript.
  gp << "set terminal pngcairo noenhanced size " << spec.width_px << "," << spec.height_px << " font 'Sans,11'\n";
  gp << "set output " << detail::gp_quote(spec.png.filename().string()) << "\n";
  gp << "set datafile separator comma\n";
  if (!spec.title.empty()) gp << "set title " << detail::gp_quote(spec.title) << "\n";
  gp << "set xlabel " << detail::gp_quote(spec.x_label) << "\n";
  gp << "set ylabel " << detail::gp_quote(spec.y_label) << "\n";
  gp << "set grid\nset key top left\n";
  if (spec.log_x) gp << "set logscale x\n";
  if (spec.log_y) gp << "set logscale y\n";
  if (spec.x_min != 0 || spec.x_max != 0) gp << "set xrange [" << spec.x_min << ":" << spec.x_max << "]\n";
  for (std::size_t b = 0; b < spec.bands.size(); ++b) {
    const auto& band = spec.bands[b];
    gp << "set object " << b + 1 << " rect from " << band.lo << ", graph 0 to " << band.hi
       << ", graph 1 behind fillcolor rgb '#d0d8f0' fillstyle solid 0.6 noborder\n";
    if (!band.label.empty())
      gp << "set label " << b + 1 << " " << detail::gp_quote(band.label) << " at " << std::sqrt(band.lo * band.hi)
         << ", graph 0.95 center\n";
  }
  gp << "plot ";
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const auto& s = spec.series[i];
    const auto cols = detail::find_columns(s.csv, s.x, s.y, why);
    if (!cols) return std::nullopt;
    std::error_code ec;
    std::filesystem::path rel = std::filesystem::relative(s.csv, dir, ec);
    if (ec || rel.empty()) rel = std::filesystem::absolute(s.csv);
    const char* with = s.style == PlotStyle::lines    ? "lines lw 2"
                       : s.style == PlotStyle::points ? "points pt 7 ps 1.2"
                                                      : "linespoints lw 2 pt 7 ps 1.2";
    if (i > 0) gp << ", \\\n     ";
    gp << detail::gp_quote(rel.generic_string()) << " skip " << cols->header_line << " using " << cols->x << ":"
       << cols->y << " with " << with << " title " << detail::gp_quote(s.title.empty() ? s.y : s.title);
  }
  gp << "\n";
  return gp.str();
}

/// Writes <png stem>.gp beside spec.png and runs gnuplot on it. Returns true if the PNG was made;
/// otherwise prints one line to stderr (gnuplot missing, gnuplot failed, a file or column missing)
/// and returns false. Never throws for these: plots are optional. The script is written even when
/// gnuplot is missing, so the plot can be made later on another machine.
inline bool plot_png(const XyPlotSpec& spec) {
  std::string why;
  const auto script = gnuplot_script(spec, why);
  if (!script) {
    detail::plot_warning(spec.png, why);
    return false;
  }
  const std::filesystem::path dir = spec.png.has_parent_path() ? spec.png.parent_path() : std::filesystem::path(".");
  std::filesystem::path gp_file = dir / spec.png.stem();
  gp_file += ".gp";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  {
    std::ofstream out(gp_file);
    out << *script;
    if (!out) {
      detail::plot_warning(spec.png, "cannot write " + gp_file.string());
      return false;
    }
  }
  if (!detail::executable_found(spec.gnuplot)) {
    detail::plot_warning(
        spec.png,
        "\"" + spec.gnuplot + "\" not found (Debian: apt-get install gnuplot-nox); script kept at " + gp_file.string());
    return false;
  }
  std::filesystem::remove(spec.png, ec);  // so a stale image is not mistaken for a new one
  const std::string command = "cd " + detail::sh_quote(dir.string()) + " && " + detail::sh_quote(spec.gnuplot) + " " +
                              detail::sh_quote(gp_file.filename().string());
  const int status = std::system(command.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    detail::plot_warning(spec.png, "gnuplot failed on " + gp_file.string());
    return false;
  }
  if (!std::filesystem::exists(spec.png, ec) || std::filesystem::file_size(spec.png, ec) == 0) {
    detail::plot_warning(spec.png, "gnuplot ran but wrote no image");
    return false;
  }
  return true;
}

/// Plots the y columns of one CSV against its x column; see plot_png(const XyPlotSpec&).
inline bool plot_png(const PlotSpec& spec) {
  if (spec.y.empty()) {
    detail::plot_warning(spec.png, "no y columns given");
    return false;
  }
  return plot_png(to_xy_plot(spec));
}

}  // namespace icedem::io
