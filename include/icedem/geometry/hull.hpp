// SPDX-License-Identifier: MIT
// Generated ship hull (inclined icebreaker stem, parallel midbody, tapered stern with a transom) and
// exact hydrostatics (displaced volume, centre of buoyancy, waterplane area) of a closed triangle mesh.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/geometry/generators.hpp"
#include "icedem/geometry/mesh.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::geometry {

/// Main dimensions of a generated ship hull. Axes: x forward, y to port, z up; origin midship
/// (halfway along the waterline length) on the waterline, so z = 0 is the design waterline,
/// z = -draft the flat keel and z = depth - draft the flat deck. Angles are in degrees.
///
/// Defaults: the Xue Long-like hull of REFERENCE.md (L 167 m, B 22.6 m, T 9 m, 30 deg stem and
/// entrance angles, Lbow 35 m, Lpar 80 m, as in its Riska and Lindqvist worked examples). The
/// depth, the wall-sided flare, the stern and the transom are assumptions (plausible values, not
/// taken from the ship's lines plan), and so is the hull form between the stated angles; the
/// displacement is not fitted to the ship's (the form is fuller than the real one, block
/// coefficient about 0.84).
///
/// The form (see ship_hull for the formulas): the waterline at every height z is one and the same
/// plan shape, scaled to that height's stem position and breadth. The bow runs from the stem to
/// its aft end x = length/2 - bow_length (the shoulder), a straight entrance at entrance_angle
/// joined tangentially by a parabola that meets the full half-breadth with zero slope at the
/// shoulder; the parallel midbody follows; the stern tapers straight in plan to a vertical transom.
struct HullParams {
  double length = 167.0;         ///< Waterline length, transom to stem at z = 0, m (REFERENCE.md, Xue Long).
  double beam = 22.6;            ///< Breadth at the waterline, m (REFERENCE.md, Xue Long).
  double draft = 9.0;            ///< Keel below the waterline, m, < depth (REFERENCE.md, Xue Long).
  double depth = 15.0;           ///< Keel to deck, m, > draft (assumed: 6 m freeboard).
  double stem_angle = 30.0;      ///< Stem line from horizontal in the centre plane, deg, in (0, 90] (REFERENCE.md).
  double entrance_angle = 30.0;  ///< Waterline tangent at the stem from the centreline, deg, in (0, 90] (REFERENCE.md).
  /// Slope of the hull sides from horizontal in a transverse section through the parallel
  /// midbody, deg, in (0, 90]; 90 is wall-sided. Measured from horizontal like stem_angle, so that
  /// 90 deg is the vertical side of a box or prism. Every waterline is scaled to the half-breadth
  /// beam/2 + z / tan(flare_angle), so the stern flares with the midbody; along the bow the side
  /// slope at the waterline goes from flare_angle at the shoulder to atan(tan(stem_angle) /
  /// tan(entrance_angle)) at the stem (45 deg for the defaults), whatever flare_angle is.
  /// Default 90 (assumed: wall-sided midbody).
  double flare_angle = 90.0;
  double bow_length = 35.0;  ///< Stem to shoulder along the waterline, m, >= 0; 0 = flat vertical front (REFERENCE.md).
  double parallel_length = 80.0;  ///< Parallel midbody, m, >= 0, bow_length + parallel_length <= length (REFERENCE.md).
  /// Transom breadth over the breadth at the same height (dimensionless), in (0, 1] (assumed 0.6).
  /// The stern's length is length - bow_length - parallel_length; without a stern the midbody ends
  /// in a transom of the full breadth.
  double transom_fraction = 0.6;
  /// Stations along the bow from the stem to the shoulder (dimensionless), in [3, 1000]. The rest
  /// of the hull, the breadth of keel, deck and transom, and the height use stations and levels of about the same
  /// spacing h = bow_length / bow_segments (length / bow_segments without a bow).
  int bow_segments = 24;

  /// The same hull at geometric scale `factor` (> 0): every length multiplied, angles, the
  /// transom fraction and the segment counts kept. Throws std::invalid_argument for a
  /// non-positive or non-finite factor.
  [[nodiscard]] HullParams scaled(double factor) const {
    detail::require_positive("HullParams::scaled: factor", factor, "(dimensionless)");
    HullParams p = *this;
    p.length *= factor;
    p.beam *= factor;
    p.draft *= factor;
    p.depth *= factor;
    p.bow_length *= factor;
    p.parallel_length *= factor;
    return p;
  }

  /// Small model of the default hull for CPU runs: the defaults at geometric scale 1:80
  /// (assumed; chosen to be about 2 m long): L 2.0875 m, B 0.2825 m, T 0.1125 m, D 0.1875 m,
  /// Lbow 0.4375 m, Lpar 1.0 m, the same angles and 24 bow stations (about 18 mm apart).
  [[nodiscard]] static HullParams model() { return HullParams{}.scaled(1.0 / 80.0); }
};

namespace detail {

inline std::string hull_num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

inline double hull_rad(double deg) { return deg * math::pi<double> / 180.0; }
inline double hull_deg(double rad) { return rad * 180.0 / math::pi<double>; }

/// 1 / tan of an angle in degrees, exactly 0 at 90 deg (where the double tan(pi/2) is finite), so
/// that a vertical stem or side gives exactly vertical faces.
inline double hull_cot_deg(double deg) { return deg == 90.0 ? 0.0 : 1.0 / std::tan(hull_rad(deg)); }

inline void require_hull_angle(const char* param, double deg) {
  if (!(deg > 0.0 && deg <= 90.0)) bad_parameter(param, deg, "(0, 90] deg (90 = vertical)");
}

inline void require_non_negative(const char* param, double value, const char* unit) {
  if (!(value >= 0.0) || !std::isfinite(value)) bad_parameter(param, value, std::string("finite and >= 0 ") + unit);
}

/// Normalised plan shape of the bow waterline: half-breadth over the full half-breadth,
/// eta = f(xi), with xi = (stem x - x) / (stem x - shoulder x) in [0, 1]. With the slope
/// m = f'(0) = bow_length tan(entrance_angle) / (beam / 2) in [1, 2]:
///     f = m xi                      for xi <= xi0 = 2/m - 1     (straight entrance)
///     f = 1 - c (1 - xi)^2          for xi >= xi0, c = m^2 / (4 (m - 1))   (parabola)
/// which is continuous with its slope at xi0, reaches f(1) = 1 with f'(1) = 0 (tangent to the
/// midbody), and is monotone and convex in plan. m = 1 is a straight wedge (xi0 = 1), m = 2 a
/// pure parabola (xi0 = 0); outside [1, 2] no such line-and-parabola waterline exists.
struct BowWaterline {
  double m = 1.0;
  double xi0 = 1.0;
  double c = 0.0;

  [[nodiscard]] double operator()(double xi) const { return xi <= xi0 ? m * xi : 1.0 - c * (1.0 - xi) * (1.0 - xi); }
};

/// The bow waterline of p (bow_length > 0), with m clamped into [1, 2] after check_hull_params
/// has allowed it 1e-12 of round-off beyond.
[[nodiscard]] inline BowWaterline bow_waterline(double bow_length, double beam, double entrance_angle) {
  BowWaterline w;
  w.m = std::clamp(bow_length * std::tan(hull_rad(entrance_angle)) / (0.5 * beam), 1.0, 2.0);
  if (w.m > 1.0) {
    w.xi0 = 2.0 / w.m - 1.0;
    w.c = w.m * w.m / (4.0 * (w.m - 1.0));
  }
  return w;
}

/// Upper bound on the vertices ship_hull makes (dimensionless); the mesh is refused above it.
inline constexpr double hull_max_vertices = 5e7;

}  // namespace detail

/// Throws std::invalid_argument, naming the parameter and its allowed range, unless p describes a
/// hull that ship_hull can build: positive finite length, beam, draft, depth; draft < depth; stem,
/// entrance and flare angles in (0, 90] deg; bow_length, parallel_length >= 0 with
/// bow_length + parallel_length <= length; transom_fraction in (0, 1]; bow_segments in [3, 1000];
/// flared sides that stay apart at the keel (beam/2 - draft / tan(flare_angle) > 0); and with a bow,
/// a stem that meets the keel forward of the shoulder (draft / tan(stem_angle) < bow_length) and an
/// entrance angle the bow length can realise (beam / (2 bow_length) <= tan(entrance_angle) <=
/// beam / bow_length, see detail::BowWaterline).
inline void check_hull_params(const HullParams& p) {
  using detail::bad_parameter;
  using detail::hull_num;
  detail::require_positive("HullParams.length", p.length, "m");
  detail::require_positive("HullParams.beam", p.beam, "m");
  detail::require_positive("HullParams.draft", p.draft, "m");
  detail::require_positive("HullParams.depth", p.depth, "m");
  if (!(p.draft < p.depth)) {
    bad_parameter("HullParams.draft", p.draft,
                  "< depth = " + hull_num(p.depth) + " m, so that the deck lies above the waterline");
  }
  detail::require_hull_angle("HullParams.stem_angle", p.stem_angle);
  detail::require_hull_angle("HullParams.entrance_angle", p.entrance_angle);
  detail::require_hull_angle("HullParams.flare_angle", p.flare_angle);
  detail::require_non_negative("HullParams.bow_length", p.bow_length, "m");
  detail::require_non_negative("HullParams.parallel_length", p.parallel_length, "m");
  if (!(p.bow_length + p.parallel_length <= p.length)) {
    bad_parameter("HullParams.bow_length + HullParams.parallel_length", p.bow_length + p.parallel_length,
                  "<= length = " + hull_num(p.length) + " m (the stern is the length that remains)");
  }
  if (!(p.transom_fraction > 0.0 && p.transom_fraction <= 1.0)) {
    bad_parameter("HullParams.transom_fraction", p.transom_fraction, "(0, 1] (transom breadth over breadth)");
  }
  if (p.bow_segments < 3 || p.bow_segments > 1000) {
    bad_parameter("HullParams.bow_segments", p.bow_segments, "an integer in [3, 1000]");
  }
  const double half_b = 0.5 * p.beam;
  if (!(half_b - p.draft * detail::hull_cot_deg(p.flare_angle) > 0.0)) {
    bad_parameter("HullParams.flare_angle", p.flare_angle,
                  "(" + hull_num(detail::hull_deg(std::atan(p.draft / half_b))) +
                      ", 90] deg: atan(draft / (beam/2)) < flare_angle, so that the flared sides stay apart at "
                      "the keel (half-breadth there beam/2 - draft / tan(flare_angle) > 0)");
  }
  if (p.bow_length > 0.0) {
    if (!(p.draft * detail::hull_cot_deg(p.stem_angle) < p.bow_length)) {
      bad_parameter("HullParams.stem_angle", p.stem_angle,
                    "(" + hull_num(detail::hull_deg(std::atan(p.draft / p.bow_length))) +
                        ", 90] deg: atan(draft / bow_length) < stem_angle, so that the stem meets the keel "
                        "(draft / tan(stem_angle) aft of the waterline stem) forward of the bow's aft end");
    }
    const double m = p.bow_length * std::tan(detail::hull_rad(p.entrance_angle)) / half_b;
    if (!(m >= 1.0 - 1e-12 && m <= 2.0 + 1e-12)) {
      std::string allowed = "[" + hull_num(detail::hull_deg(std::atan(half_b / p.bow_length))) + ", " +
                            hull_num(detail::hull_deg(std::atan(p.beam / p.bow_length))) +
                            "] deg for bow_length = " + hull_num(p.bow_length) + " m and beam = " + hull_num(p.beam) +
                            " m: beam / (2 bow_length) <= tan(entrance_angle) <= beam / bow_length, so that a straight "
                            "entrance and a parabola reach the half-beam with zero slope at the bow's aft end";
      if (p.entrance_angle < 90.0) {
        const double t = std::tan(detail::hull_rad(p.entrance_angle));
        allowed +=
            "; or keep the angle with bow_length in [" + hull_num(half_b / t) + ", " + hull_num(p.beam / t) + "] m";
      } else {
        allowed += "; or bow_length = 0 for a flat front";
      }
      bad_parameter("HullParams.entrance_angle", p.entrance_angle, allowed);
    }
  }
  // Size of the mesh ship_hull would make (see there), refused before any allocation.
  const double h = (p.bow_length > 0.0 ? p.bow_length : p.length) / p.bow_segments;
  const double stations = p.length / h + 3.0 + p.bow_segments;
  const double across = p.beam / h + 2.0, levels = p.depth / h + 3.0;
  const double vertices = levels * (2.0 * stations + across) + 2.0 * stations * across;
  if (!(vertices <= detail::hull_max_vertices)) {
    bad_parameter("HullParams.bow_segments", p.bow_segments,
                  "a count whose station spacing bow_length / bow_segments = " + hull_num(h) +
                      " m keeps the mesh below " + hull_num(detail::hull_max_vertices) +
                      " vertices (it would have about " + hull_num(vertices) + "); use fewer bow_segments");
  }
}

/// Closed, outward-oriented, edge-manifold triangle mesh of the hull p (axes and form in
/// HullParams), named "ship_hull". Refuses bad parameters first (check_hull_params).
///
/// Construction, with b = beam/2, T = draft, D = depth, L = length, phi = stem_angle,
/// beta = flare_angle, h = bow_length / bow_segments (length / bow_segments without a bow):
/// - Levels z_j from -T to D - T, about h apart, with one at z = 0 (the design waterline).
/// - At each level the half-breadth scale is b(z) = b + z / tan(beta), the stem (centre plane,
///   y = 0) is at x_stem(z) = L/2 + z / tan(phi) and the shoulder at x_b = L/2 - bow_length, so the
///   stem line rises at phi exactly and every bow waterline spans x_b to x_stem(z).
/// - Bow stations xi_k (uniform k / n, n = bow_segments, plus the entrance-parabola joint xi0):
///   vertices (x_stem(z) - xi_k (x_stem(z) - x_b), +-b(z) f(xi_k), z) with f of
///   detail::BowWaterline, m = bow_length tan(entrance_angle) / b. The first station lies on the
///   straight entrance, so the waterline's first edge at z = 0 leaves the stem at entrance_angle
///   exactly, unless xi0 < 1/(4n) (m above 2 / (1 + 1/(4n)), 1.98 for n = 24, the top of the
///   allowed range): then that edge's tangent is up to about 1/(2n) relative below
///   tan(entrance_angle). Stations of equal xi are straight lines in z.
/// - Parallel midbody x in [x_p, x_b], x_p = -L/2 + L_s, L_s = L - bow_length - parallel_length
///   (taken as 0 below 1e-9 L): half-breadth b(z). Stern x in [-L/2, x_p]: half-breadth
///   b(z) (1 - (1 - transom_fraction) (x_p - x) / L_s). Transom at x = -L/2, vertical.
///   Without a bow the hull ends forward in a vertical flat front at x = L/2 (stem_angle and
///   entrance_angle then play no part), so bow_length 0, parallel_length L and beta 90 is a box.
/// - Sides: between consecutive levels, the quads of corresponding ring vertices, two triangles
///   each; with phi = beta = 90 every level has the same polygon and the hull is a prism.
/// - Keel (z = -T) and deck (z = D - T): flat caps gridded by the stations and an even number of
///   strips across, about h wide (the centreline is a grid line).
/// The mesh is piecewise linear: the waterline polygon at every level interpolates f linearly
/// between stations, and volumes and areas of the mesh (hydrostatics) are those of that polygon.
[[nodiscard]] inline TriangleMesh ship_hull(const HullParams& p) {
  check_hull_params(p);
  const double half_b = 0.5 * p.beam;
  const double cot_stem = detail::hull_cot_deg(p.stem_angle);
  const double cot_flare = detail::hull_cot_deg(p.flare_angle);
  const bool has_bow = p.bow_length > 0.0;
  const double x_stem0 = 0.5 * p.length;
  const double x_transom = -0.5 * p.length;
  const double x_shoulder = x_stem0 - p.bow_length;
  double stern_length = p.length - p.bow_length - p.parallel_length;
  if (stern_length <= 1e-9 * p.length) stern_length = 0.0;
  // Aft end of the midbody; the shoulder itself without a midbody, so that no station repeats.
  const double x_stern =
      p.parallel_length > 0.0 ? (stern_length > 0.0 ? x_transom + stern_length : x_transom) : x_shoulder;
  const double h = (has_bow ? p.bow_length : p.length) / p.bow_segments;
  // Pieces of about h in a length; the 1e-9 keeps an exact multiple of h from gaining a piece.
  const auto pieces = [h](double len) { return len > 0.0 ? std::max(1, int(std::ceil(len / h - 1e-9))) : 0; };
  const auto lerp = [](double a, double b, double t) { return t == 1.0 ? b : a + (b - a) * t; };

  // Bow stations in xi: k / n, with the joint xi0 put in place of the uniform stations within
  // 1/(4n) of it, so that the first station lies on the straight part; a joint within 1/(4n) of
  // either end is left out (a station there would make a sliver of triangles).
  std::vector<double> xi;
  detail::BowWaterline shape;
  if (has_bow) {
    shape = detail::bow_waterline(p.bow_length, p.beam, p.entrance_angle);
    const int n = p.bow_segments;
    const double gap = 0.25 / n;
    const bool joint = shape.xi0 >= gap && shape.xi0 <= 1.0 - gap;
    for (int k = 0; k <= n; ++k) {
      const double v = double(k) / n;
      if (k == 0 || k == n || !joint || std::abs(v - shape.xi0) >= gap) xi.push_back(v);
    }
    if (joint) xi.push_back(shape.xi0);
    std::sort(xi.begin(), xi.end());
  }
  const int n_par = pieces(p.parallel_length);
  const int n_stern = pieces(stern_length);
  const std::size_t stations = (has_bow ? xi.size() : 1) + std::size_t(n_par) + std::size_t(n_stern);
  const Index across = static_cast<Index>(2 * pieces(half_b));  // strips across a cap or the transom

  struct Station {
    double x, y;  // station x and half-breadth at one level, m
  };
  const auto stations_at = [&](double z) {
    std::vector<Station> s;
    s.reserve(stations);
    const double half = half_b + z * cot_flare;
    if (has_bow) {
      const double xs = x_stem0 + z * cot_stem;
      for (const double v : xi) s.push_back({lerp(xs, x_shoulder, v), half * shape(v)});
      s.front().y = 0.0;
      s.back().y = half;
    } else {
      s.push_back({x_stem0, half});
    }
    for (int k = 1; k <= n_par; ++k) s.push_back({lerp(x_shoulder, x_stern, double(k) / n_par), half});
    for (int k = 1; k <= n_stern; ++k) {
      const double t = double(k) / n_stern;
      s.push_back({lerp(x_stern, x_transom, t), half * (1.0 - (1.0 - p.transom_fraction) * t)});
    }
    return s;
  };

  std::vector<double> z_levels;
  const int n_below = pieces(p.draft), n_above = pieces(p.depth - p.draft);
  for (int j = 0; j < n_below; ++j) z_levels.push_back(-p.draft + p.draft * double(j) / n_below);
  z_levels.push_back(0.0);
  for (int j = 1; j <= n_above; ++j) z_levels.push_back(lerp(0.0, p.depth - p.draft, double(j) / n_above));

  // Ring of one level, counter-clockwise seen from above: the stem (or the flat front from
  // starboard to port), the port side aft, the transom from port to starboard, the starboard side
  // forward. Its size is the same at every level.
  const auto last = static_cast<Index>(stations - 1);
  const Index front = has_bow ? 1 : across + 1;
  const Index ring = front + 2 * (last - 1) + across + 1;
  const Index back0 = front + (last - 1);  // first transom vertex in the ring (port end)
  const Index stbd0 = back0 + across + 1;  // first starboard vertex in the ring (aft end)
  const auto across_y = [across](double half, Index k) {
    return half * (2.0 * double(k) - double(across)) / double(across);
  };

  TriangleMesh mesh;
  mesh.name = "ship_hull";
  const auto levels = static_cast<Index>(z_levels.size());
  mesh.vertices.reserve(std::size_t(levels) * ring + 2 * std::size_t(last) * across);
  std::vector<std::vector<Station>> level_stations;
  for (const double z : z_levels) {
    const auto s = stations_at(z);
    if (has_bow) {
      mesh.vertices.push_back({s[0].x, 0.0, z});
    } else {
      for (Index k = 0; k <= across; ++k) mesh.vertices.push_back({s[0].x, across_y(s[0].y, k), z});
    }
    for (Index i = 1; i < last; ++i) mesh.vertices.push_back({s[i].x, s[i].y, z});
    for (Index k = 0; k <= across; ++k) mesh.vertices.push_back({s[last].x, -across_y(s[last].y, k), z});
    for (Index i = last - 1; i >= 1; --i) mesh.vertices.push_back({s[i].x, -s[i].y, z});
    level_stations.push_back(s);
  }
  const auto at = [ring](Index level, Index r) { return level * ring + r % ring; };

  // Sides: quad (r, r+1) between levels j and j+1, both triangles turning about the outward normal.
  // The bow and stern quads are twisted, so the diagonal changes the solid: it always joins the
  // lower forward corner to the upper aft one, which mirrors the port side onto the starboard side
  // (the ring runs aft on port, forward on starboard from the transom's starboard end on).
  for (Index j = 0; j + 1 < levels; ++j) {
    for (Index r = 0; r < ring; ++r) {
      const Index a = at(j, r), b = at(j, r + 1), c = at(j + 1, r + 1), d = at(j + 1, r);
      if (r < back0 + across) {
        mesh.triangles.push_back({a, b, c});
        mesh.triangles.push_back({a, c, d});
      } else {
        mesh.triangles.push_back({a, b, d});
        mesh.triangles.push_back({b, c, d});
      }
    }
  }

  // Caps: grid point (station i, strip line k) with y = half-breadth (2k / across - 1); boundary
  // points are ring vertices, inner ones new vertices of the cap's level.
  const auto cap = [&](Index level, bool up) {
    const auto& s = level_stations[level];
    const double z = z_levels[level];
    std::vector<Index> inner((std::size_t(last) + 1) * (across + 1), no_index);
    for (Index i = 1; i < last; ++i) {
      for (Index k = 1; k < across; ++k) {
        inner[std::size_t(i) * (across + 1) + k] = static_cast<Index>(mesh.vertices.size());
        mesh.vertices.push_back({s[i].x, across_y(s[i].y, k), z});
      }
    }
    const auto grid = [&](Index i, Index k) -> Index {
      if (i == 0) return at(level, has_bow ? 0 : k);
      if (i == last) return at(level, back0 + (across - k));
      if (k == across) return at(level, front + i - 1);
      if (k == 0) return at(level, stbd0 + (last - 1 - i));
      return inner[std::size_t(i) * (across + 1) + k];
    };
    const auto put = [&](Index a, Index b, Index c) {
      if (a == b || b == c || c == a) return;  // the stem's collapsed grid points
      if (up) {
        mesh.triangles.push_back({a, b, c});
      } else {
        mesh.triangles.push_back({a, c, b});
      }
    };
    // (i, k) -> (i, k+1) -> (i+1, k+1) -> (i+1, k) turns counter-clockwise seen from above.
    for (Index i = 0; i < last; ++i) {
      for (Index k = 0; k < across; ++k) {
        const Index a = grid(i, k), b = grid(i, k + 1), c = grid(i + 1, k + 1), d = grid(i + 1, k);
        put(a, b, c);
        put(a, c, d);
      }
    }
  };
  cap(0, false);
  cap(levels - 1, true);
  return mesh;
}

/// Hydrostatic properties of the part of a closed solid below a horizontal water plane.
struct Hydrostatics {
  double volume = 0.0;                      ///< Displaced volume below the plane, m^3.
  math::Vec3<double> centre_of_buoyancy{};  ///< Centroid of that volume, m (zero vector when volume = 0).
  double waterplane_area = 0.0;             ///< Area of the section(s) of the solid by the plane, m^2.
};

/// Displaced volume, centre of buoyancy and waterplane area of the closed, outward-oriented mesh
/// cut by the plane z = level (m), exact for the triangle mesh up to round-off. Each triangle is
/// clipped to z <= level (a triangle or a quadrilateral, fanned into triangles); the crossing
/// points of an edge are computed from its lower end, so both triangles of the edge get the same
/// point, with z set to level exactly. By the divergence theorem with the tetrahedra's common
/// apex on the plane (above the bounding-box centre), the section cap contributes no volume and
/// no moment, so volume = sum a . (b x c) / 6 and centroid = apex + sum (a + b + c) a . (b x c) /
/// (4 sum a . (b x c)) over the clipped triangles (corners relative to the apex). The cap is the
/// only other part of the clipped solid's closed surface, and that surface's integral of n_z dA
/// is zero, so the waterplane area is minus the sum of the clipped triangles' z-projected areas
/// (several sections, and holes, included). Faces lying in the plane count as below it, so at
/// a level at or above the deck the area is 0 (to round-off) and the volume the whole solid's.
/// Throws std::runtime_error (require_closed) for an open mesh, std::invalid_argument for a
/// non-finite level or an inward-oriented mesh (signed_volume <= 0).
[[nodiscard]] inline Hydrostatics hydrostatics(const TriangleMesh& mesh, double level) {
  detail::require_finite("hydrostatics: level", level, "m");
  require_closed(mesh, "hydrostatics");
  const double total = signed_volume(mesh);
  if (!(total > 0.0)) {
    throw std::invalid_argument("hydrostatics: mesh '" + mesh.name + "' encloses a signed volume of " +
                                detail::hull_num(total) +
                                " m^3 <= 0: its triangles must turn counter-clockwise seen from outside");
  }
  const auto centre = bounding_box(mesh).center();
  const math::Vec3<double> apex{centre.x, centre.y, level};
  double six_v = 0.0, two_area_z = 0.0;
  math::Vec3<double> moment{};
  const auto add = [&](const math::Vec3<double>& a, const math::Vec3<double>& b, const math::Vec3<double>& c) {
    const double w = math::dot(a, math::cross(b, c));
    six_v += w;
    moment += (a + b + c) * w;
    two_area_z += math::cross(b - a, c - a).z;
  };
  // Crossing of the plane on the edge from lo (z <= 0) to hi (z > 0), apex-relative coordinates.
  const auto crossing = [](const math::Vec3<double>& lo, const math::Vec3<double>& hi) {
    const double t = -lo.z / (hi.z - lo.z);
    return math::Vec3<double>{lo.x + (hi.x - lo.x) * t, lo.y + (hi.y - lo.y) * t, 0.0};
  };
  for (const auto& tri : mesh.triangles) {
    const math::Vec3<double> q[3] = {mesh.vertices[tri[0]] - apex, mesh.vertices[tri[1]] - apex,
                                     mesh.vertices[tri[2]] - apex};
    // z - level is <= 0 exactly when z <= level: a rounded difference keeps its sign.
    const bool below[3] = {q[0].z <= 0.0, q[1].z <= 0.0, q[2].z <= 0.0};
    const int n_below = int(below[0]) + int(below[1]) + int(below[2]);
    if (n_below == 0) continue;
    if (n_below == 3) {
      add(q[0], q[1], q[2]);
      continue;
    }
    math::Vec3<double> poly[4];
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      if (below[k]) poly[n++] = q[k];
      if (below[k] != below[l]) poly[n++] = below[k] ? crossing(q[k], q[l]) : crossing(q[l], q[k]);
    }
    for (int k = 1; k + 1 < n; ++k) add(poly[0], poly[k], poly[k + 1]);
  }
  Hydrostatics out;
  out.volume = six_v / 6.0;
  if (six_v != 0.0) out.centre_of_buoyancy = apex + moment / (4.0 * six_v);
  out.waterplane_area = -0.5 * two_area_z;
  return out;
}

}  // namespace icedem::geometry
