// SPDX-License-Identifier: MIT
// The ship of the ship scenarios (level ice, broken ice): its hull, its course at constant speed
// after a ramp from rest, where it lies against a field of ice, and its load probe's record.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/engine/walls.hpp"
#include "icedem/geometry/hull.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/geometry/stl.hpp"
#include "icedem/io/params.hpp"

namespace icedem::scenarios {

/// The ship that every ship scenario shares (level ice, broken ice): its hull, its prescribed
/// course at constant speed after a ramp from rest, where it lies against a field of ice, and
/// the load probe's record. Axes: x forward, z up, the hull's origin midship on the waterline.
namespace ship {

/// The hull: generated from its main dimensions (geometry::ship_hull), or read from `stl` (a
/// closed, outward mesh in the same axes), whose main dimensions are then those given here
/// for the design formulas.
struct Hull {
  geometry::HullParams form = model_form();
  std::string stl;

  /// The CPU default: a small icebreaker-like model hull (assumed, not a ship's lines),
  /// 2.4 m x 0.45 m x 0.2 m draft, with the Xue Long-like angles of REFERENCE.md (30 deg
  /// stem and entrance, wall sides) and a bow 0.45 m long, sized for the default sheet of
  /// model ice (h = 0.15 m) on 2 CPU cores.
  static geometry::HullParams model_form() {
    geometry::HullParams h;
    h.length = 2.4;
    h.beam = 0.45;
    h.draft = 0.2;
    h.depth = 0.35;
    h.bow_length = 0.45;
    h.parallel_length = 1.2;
    h.bow_segments = 12;
    return h;
  }

  template <class V>
  void describe(V& v) {
    v("length", form.length, "m", io::above(0.0), "waterline length, transom to stem");
    v("beam", form.beam, "m", io::above(0.0), "breadth at the waterline");
    v("draft", form.draft, "m", io::above(0.0), "keel below the waterline");
    v("depth", form.depth, "m", io::above(0.0), "keel to deck (above draft)");
    // Below 90 deg: Lindqvist's and Riska's formulas divide by tan of both.
    v("stem_angle", form.stem_angle, "deg", io::above(0.0).below(90.0), "stem line from the horizontal");
    v("entrance_angle", form.entrance_angle, "deg", io::above(0.0).below(90.0),
      "waterline angle at the stem from the centreline");
    v("flare_angle", form.flare_angle, "deg", io::above(0.0).upto(90.0),
      "side slope from the horizontal (90 = wall-sided)");
    v("bow_length", form.bow_length, "m", io::at_least(0.0), "stem to shoulder along the waterline");
    v("parallel_length", form.parallel_length, "m", io::at_least(0.0), "parallel midbody length");
    v("transom_fraction", form.transom_fraction, "-", io::above(0.0).upto(1.0), "transom breadth / breadth");
    v("bow_segments", form.bow_segments, "-", io::at_least(3).upto(1000), "stations along the bow");
    v("stl", stl, "", "hull mesh file (ASCII or binary STL, closed and outward) instead of the generated hull");
  }
};

/// The hull mesh in its own axes (x forward, origin midship on the waterline): generated, or
/// read from hull.stl and refused unless closed and outward.
inline geometry::TriangleMesh hull_mesh(const Hull& h) {
  if (h.stl.empty()) {
    try {
      return geometry::ship_hull(h.form);
    } catch (const std::invalid_argument& e) {
      // check_hull_params names "HullParams.<field>": here the key is hull.<field>.
      std::string m = e.what();
      for (std::size_t at; (at = m.find("HullParams.")) != std::string::npos;) m.replace(at, 11, "hull.");
      throw io::ParameterError(m);
    }
  }
  geometry::TriangleMesh mesh;
  try {
    mesh = geometry::read_stl(h.stl);
  } catch (const std::runtime_error& e) {
    // A file that is missing or not an STL: refused as a bad value of the key.
    throw io::ParameterError("hull.stl = " + h.stl + " cannot be read (" + e.what() +
                             "); allowed: an ASCII or binary STL file, closed and outward");
  }
  geometry::require_closed(mesh, "hull.stl = " + h.stl);
  if (!(geometry::signed_volume(mesh) > 0))
    throw io::ParameterError("hull.stl = " + h.stl +
                             " is oriented inward (signed volume <= 0); allowed: a closed mesh with outward normals");
  mesh.name = "hull";
  return mesh;
}

/// The largest x of the mesh between heights z0 <= z1 (each edge clipped to the slab): the
/// hull's foremost point there, m. -inf when no part of the mesh lies in the slab.
inline double foremost_x(const geometry::TriangleMesh& mesh, double z0, double z1) {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& tri : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      auto a = mesh.vertices[tri[e]], b = mesh.vertices[tri[(e + 1) % 3]];
      if (a.z > b.z) std::swap(a, b);
      if (b.z < z0 || a.z > z1) continue;
      auto at = [&](double z) { return b.z == a.z ? std::max(a.x, b.x) : a.x + (b.x - a.x) * (z - a.z) / (b.z - a.z); };
      best = std::max({best, at(std::max(a.z, z0)), at(std::min(b.z, z1))});
    }
  return best;
}

/// Where the hull lies relative to the ice at t = 0, and the travels that bound the steady
/// window, m.
struct Layout {
  double midship = 0;      ///< world x of the hull's origin at t = 0
  double bow_in_ice = 0;   ///< the hull's foremost x in the ice's thickness minus its shoulder x (hull axes)
  double steady_from = 0;  ///< travel at which the whole bow is in the ice (the shoulder at the edge)
  double steady_to = 0;    ///< travel at which the foremost point reaches the far edge
  double exit_end = 0;     ///< travel of the default end: steady_to + 0.3 bow lengths
};
/// The layout of `hull` (the mesh of `h`, whose form gives the bow length) against ice over
/// heights [bottom, top] (m) whose near edge is at x = 0 and far edge at x = field_length (m),
/// the hull's foremost point in that slab `gap` (m) before the near edge.
inline Layout layout(const Hull& h, const geometry::TriangleMesh& hull, double bottom, double top, double gap,
                     double field_length) {
  const double fore = foremost_x(hull, bottom, top);
  const double shoulder = foremost_x(hull, 0, 0) - h.form.bow_length;
  Layout l;
  l.midship = -gap - fore;
  l.bow_in_ice = fore - shoulder;
  l.steady_from = gap + l.bow_in_ice;
  l.steady_to = gap + field_length;
  l.exit_end = l.steady_to + 0.3 * h.form.bow_length;
  return l;
}

/// The hull's motion: +x at `speed` (m/s), reached from rest over `ramp_time` (s), moments
/// about the hull's origin at world x = midship (m).
template <class T>
WallMotion<T> motion(double speed, double ramp_time, double midship) {
  return WallMotion<T>{.velocity = {T(speed), 0, 0}, .pivot = {T(midship), 0, 0}, .ramp_time = T(ramp_time)};
}
/// Travel of the hull by time t (the ramp from rest), m, and the time it reaches travel d, s.
inline double travel(double speed, double ramp_time, double t) {
  WallMotion<double> m{.velocity = {speed, 0, 0}, .ramp_time = ramp_time};
  return speed * m.travel_time(t);
}
inline double time_of_travel(double speed, double ramp_time, double d) {
  const double ramp_travel = 0.5 * speed * ramp_time;
  return d <= ramp_travel ? std::sqrt(2 * d * ramp_time / speed) : d / speed + 0.5 * ramp_time;
}

/// The load probe's columns: time (s), travel (m), the ice's force on the hull (N) and its
/// moment about the hull's origin (N m), and the resistance -Fx (N).
inline const std::vector<std::string>& load_columns() {
  static const std::vector<std::string> c{"t", "distance", "Fx", "Fy", "Fz", "Mx", "My", "Mz", "resistance"};
  return c;
}
/// One row of load_columns for the hull, wall 0 of s, on its course.
template <class Sim>
std::vector<double> load_row(Sim& s, double speed, double ramp_time) {
  const auto load = s.wall_load(0);
  const double t = double(s.time());
  return {t,
          travel(speed, ramp_time, t),
          double(load.force.x),
          double(load.force.y),
          double(load.force.z),
          double(load.moment.x),
          double(load.moment.y),
          double(load.moment.z),
          -double(load.force.x)};
}

}  // namespace ship

}  // namespace icedem::scenarios
