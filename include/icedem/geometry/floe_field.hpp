// SPDX-License-Identifier: MIT
// Voronoi floe field for broken ice (host only): seeds on an integer grid, Boost.Polygon's Voronoi diagram cut to
// the field, Lloyd iterations, each cell shrunk to a convex core whose dilated footprint gives the ice concentration,
// and the cores extruded to prisms.
#pragma once

#include <algorithm>
#include <cmath>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <boost/polygon/voronoi.hpp>

#include "icedem/core/types.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::geometry {

/// A point of the horizontal plane, m.
struct Point2 {
  double x{};  ///< m
  double y{};  ///< m
  // Written out, not defaulted: nvcc 13's front end drops a defaulted comparison's body from the
  // host code it hands on, so a CUDA program calling it fails to link.
  friend constexpr bool operator==(const Point2& a, const Point2& b) { return a.x == b.x && a.y == b.y; }
};

/// A Voronoi seed on the integer grid of a floe field, in grid units (FloeField::grid_x, grid_y metres each);
/// ordered by x, then y.
struct GridPoint {
  std::int32_t x{};  ///< grid units, in [0, FloeField::nx]
  std::int32_t y{};  ///< grid units, in [0, FloeField::ny]
  // Written out, not defaulted (see Point2).
  friend constexpr bool operator==(const GridPoint& a, const GridPoint& b) { return a.x == b.x && a.y == b.y; }
  friend constexpr std::strong_ordering operator<=>(const GridPoint& a, const GridPoint& b) {
    return a.x != b.x ? a.x <=> b.x : a.y <=> b.y;
  }
};

/// Parameters of a Voronoi floe field. The field is the rectangle x in [0, length], y in [-width/2, width/2] (the
/// ship scenarios' convention: x along the course, y across it).
///
/// The seeds lie on an integer grid whose corners are the rectangle's corners: the longer side has grid_units units,
/// the shorter side round(grid_units * shorter / longer), and each axis has its own spacing (length / nx and
/// width / ny), so the corners are grid points exactly (Boost.Polygon takes integer sites only; issue 13). The two
/// spacings differ by at most 0.5 / ny relative (none for a square field), which makes the cells Voronoi cells of a
/// metric stretched by that much: at most 6e-7 at the default grid_units for a field no narrower than 1:10. The
/// cells tile the field all the same.
struct FloeFieldParams {
  double length = 100.0;       ///< Field along x, m, finite and > 0.
  double width = 100.0;        ///< Field along y, m, finite and > 0.
  double thickness = 1.0;      ///< Floe thickness h (the dilated floe's: core h - 2 r plus r above and below), m, > 0.
  double concentration = 0.8;  ///< Concentration C: dilated footprints over field area (dimensionless), (0, 1].
  /// Mean cell area, m^2, > 0: the field has round(length * width / floe_area) seeds, in [3, max_seeds], and
  /// concentration * floe_area must exceed pi dilation^2 (the footprint of a floe with a vanishing core).
  double floe_area = 100.0;
  double dilation = 0.1;  ///< Radius r of the sphere swept over each core, m, in [0, thickness / 2).
  int lloyd = 0;          ///< Lloyd iterations (dimensionless), in [0, max_lloyd]; 0 = Poisson-Voronoi cells.
  /// Seed of the std::mt19937_64 that places the seeds; one seed gives one field on every platform.
  std::uint64_t seed = 1;
  /// Grid units along the longer side (dimensionless), in [min_grid_units, max_grid_units], and the shorter side must
  /// get at least min_grid_units too. 2^23 keeps every coordinate, the sentinels' included, below 2^28, well inside
  /// the int32 of boost::polygon::construct_voronoi.
  std::int32_t grid_units = 1 << 23;

  static constexpr std::int64_t max_seeds = 1000000;  ///< Cap on the seed count (about 0.2 GB of Voronoi diagram).
  static constexpr int max_lloyd = 1000;              ///< Cap on the Lloyd iterations.
  static constexpr std::int32_t min_grid_units = 16;  ///< Fewest grid units on either side.
  /// Most grid units on the longer side: with the sentinels at 4 (nx + ny) from the centre, coordinates stay below
  /// 2^28 + 2^23 < 2^31.
  static constexpr std::int32_t max_grid_units = 1 << 24;
};

/// A closed convex prism: vertices and faces, each face a loop of vertex indices counter-clockwise seen from outside.
struct ConvexPrism {
  std::vector<math::Vec3<double>> vertices;  ///< m
  std::vector<std::vector<Index>> faces;     ///< Bottom, top, then side i from polygon edge (i, i + 1).
};

/// One floe of a field: its Voronoi cell cut to the field and the convex core inside it.
struct FloeCell {
  GridPoint grid_seed;          ///< The seed that generates the cell (after the last Lloyd move), grid units.
  Point2 seed;                  ///< The same seed, m.
  std::vector<Point2> polygon;  ///< The cell cut to the field, counter-clockwise, without a closing repeat, m.
  double area = 0.0;            ///< Area A of the cut cell, m^2.
  double perimeter = 0.0;       ///< Perimeter P of the cut cell, m.
  Point2 centroid;              ///< Centroid of the cut cell, m.
  /// Shrink factor s (dimensionless), in (0, 1]: s^2 A + s P r + pi r^2 = C A, the dilated core's footprint.
  double scale = 1.0;
  std::vector<Point2> core;  ///< The polygon shrunk about the centroid by scale, counter-clockwise, m.
  /// Smallest gap between the dilated core and the lines of the cell's edges, m: (1 - s) d_e - r for the distance
  /// d_e of edge e from the centroid. Where it is >= 0 the dilated floe lies inside its cell, so it overlaps no
  /// other floe and stays in the field.
  double clearance = 0.0;
};

/// A Voronoi floe field (see make_floe_field).
struct FloeField {
  FloeFieldParams params;  ///< The parameters it was made from.
  /// The floes, ordered by their final grid seeds (x, then y).
  std::vector<FloeCell> cells;
  std::size_t seeds_drawn = 0;  ///< Seeds drawn: round(length * width / floe_area).
  /// Seeds removed because they fell on an occupied grid point, at the draw and after each Lloyd move (Boost.Polygon
  /// would drop them silently); cells.size() == seeds_drawn - duplicates_removed.
  std::size_t duplicates_removed = 0;
  std::int64_t nx = 0;         ///< Grid units along x (dimensionless).
  std::int64_t ny = 0;         ///< Grid units along y (dimensionless).
  double grid_x = 0.0;         ///< Grid spacing along x, m: length / nx.
  double grid_y = 0.0;         ///< Grid spacing along y, m: width / ny.
  double core_z_lo = 0.0;      ///< Bottom of the extruded cores, m: -(h - 2 r) / 2.
  double core_z_hi = 0.0;      ///< Top of the extruded cores, m: (h - 2 r) / 2; dilated, the floe spans [-h/2, h/2].
  double min_clearance = 0.0;  ///< Smallest FloeCell::clearance, m; >= 0: no two dilated floes overlap.
};

namespace detail::floe_field {

[[noreturn]] inline void refuse(const char* param, double value, const std::string& allowed) {
  std::ostringstream msg;
  msg.precision(9);
  msg << "FloeFieldParams." << param << " = " << value << " is outside the allowed range: " << allowed;
  throw std::invalid_argument(msg.str());
}

inline std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

inline void require_positive(const char* param, double value, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) refuse(param, value, std::string("finite and > 0 ") + unit);
}

/// Grid units along the field's shorter side, the longer having p.grid_units (dimensionless).
inline std::int64_t short_units(const FloeFieldParams& p) {
  const double ratio = std::min(p.length, p.width) / std::max(p.length, p.width);
  return std::llround(ratio * static_cast<double>(p.grid_units));
}

/// Area, perimeter and centroid of a counter-clockwise polygon (shoelace about its first vertex, which keeps the
/// cross products small where the coordinates are large).
struct Measures {
  double area = 0.0;       ///< m^2 (or grid units^2)
  double perimeter = 0.0;  ///< m (or grid units)
  Point2 centroid;         ///< m (or grid units)
};

inline Measures measure(const std::vector<Point2>& poly) {
  Measures m;
  const Point2 o = poly.front();
  double a2 = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2& p = poly[i];
    const Point2& q = poly[(i + 1) % poly.size()];
    const double px = p.x - o.x, py = p.y - o.y, qx = q.x - o.x, qy = q.y - o.y;
    const double c = px * qy - qx * py;
    a2 += c;
    cx += (px + qx) * c;
    cy += (py + qy) * c;
    const double dx = q.x - p.x, dy = q.y - p.y;
    // sqrt is correctly rounded on every IEEE platform, std::hypot is not required to be.
    m.perimeter += std::sqrt(dx * dx + dy * dy);
  }
  m.area = 0.5 * a2;
  m.centroid = {o.x + cx / (3.0 * a2), o.y + cy / (3.0 * a2)};
  return m;
}

/// One grid coordinate in [0, n], uniform: 53 random bits make an exact double in [0, 1), so every platform draws
/// the same (std::uniform_real_distribution's algorithm is left to the standard library and differs between them).
inline std::int32_t draw(std::mt19937_64& rng, std::int64_t n) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  // u * (n + 1) may round up to n + 1 for u just below 1.
  return static_cast<std::int32_t>(
      std::min<std::int64_t>(static_cast<std::int64_t>(u * static_cast<double>(n + 1)), n));
}

/// The part of the convex polygon `poly` (counter-clockwise) where coordinate `axis` (0: x, 1: y) is <= bound
/// (keep_below) or >= bound: one pass of Sutherland and Hodgman 1974 (Comm. ACM 17(1) 32-42). A crossing lies on
/// the side exactly (its coordinate is set to bound, not computed), and is computed from the edge's end points in
/// lexicographic order, so the two cells that share an edge get the same crossing bit for bit.
inline std::vector<Point2> clip(const std::vector<Point2>& poly, int axis, double bound, bool keep_below) {
  const auto coord = [axis](const Point2& p) { return axis == 0 ? p.x : p.y; };
  const auto inside = [&](const Point2& p) { return keep_below ? coord(p) <= bound : coord(p) >= bound; };
  std::vector<Point2> out;
  out.reserve(poly.size() + 1);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2& p = poly[i];
    const Point2& q = poly[(i + 1) % poly.size()];
    const bool in_p = inside(p);
    if (in_p) out.push_back(p);
    if (in_p != inside(q)) {
      const bool swap = q.x < p.x || (q.x == p.x && q.y < p.y);
      const Point2& a = swap ? q : p;
      const Point2& b = swap ? p : q;
      const double t = (bound - coord(a)) / (coord(b) - coord(a));
      out.push_back(axis == 0 ? Point2{bound, a.y + t * (b.y - a.y)} : Point2{a.x + t * (b.x - a.x), bound});
    }
  }
  return out;
}

/// The Voronoi cells of `seeds` (distinct grid points in [0, nx] x [0, ny]) cut to that rectangle, in grid units,
/// counter-clockwise, one per seed in the seeds' order.
///
/// The cut is this file's own (clip), not boost::geometry::intersection: Boost 1.74's intersection rescales floating
/// coordinates to an integer grid of 1e7 over the inputs' envelope (BOOST_GEOMETRY_USE_RESCALING, its default), which
/// moves the crossings on the field's sides and shrank a 600-cell field by 8e-8 relative (4.5e-16 with rescaling
/// off); later Boost turns rescaling off by default, so its cut also differs between Boost versions. A convex cell
/// cut by an axis-aligned rectangle needs no more than four half-plane clips.
inline std::vector<std::vector<Point2>> cut_cells(const std::vector<GridPoint>& seeds, std::int64_t nx,
                                                  std::int64_t ny) {
  namespace bp = boost::polygon;
  std::vector<bp::point_data<std::int32_t>> sites;
  sites.reserve(seeds.size() + 4);
  for (const auto& s : seeds) sites.emplace_back(s.x, s.y);
  // Four sentinels at the corners of a square of half-side 4 (nx + ny) about the field's centre. The real seeds lie
  // strictly inside the sentinels' hull, so none is on the hull of all sites and every real cell is bounded (a cell
  // is unbounded iff its seed is on the convex hull of the seeds: Okabe et al. 2000, "Spatial Tessellations", ch. 2).
  // And no sentinel claims a point of the field: a field point is within the diagonal (<= nx + ny) of a real seed
  // but more than 3.5 (nx + ny) from every sentinel, so the cut cells are those of the real seeds alone.
  const std::int64_t cx = nx / 2, cy = ny / 2, reach = 4 * (nx + ny);
  for (const std::int64_t sx : {-1, 1}) {
    for (const std::int64_t sy : {-1, 1}) {
      sites.emplace_back(static_cast<std::int32_t>(cx + sx * reach), static_cast<std::int32_t>(cy + sy * reach));
    }
  }
  bp::voronoi_diagram<double> vd;
  bp::construct_voronoi(sites.begin(), sites.end(), &vd);

  const double fx = static_cast<double>(nx), fy = static_cast<double>(ny);
  // Vertices of a cut cell closer than this to their predecessor are one vertex (a Voronoi vertex within rounding of
  // the field's side, or on it), grid units; 1e-12 of the field, far below any real edge.
  const double merge = 1e-12 * std::max(fx, fy);
  const auto same = [merge](const Point2& a, const Point2& b) {
    return std::abs(a.x - b.x) <= merge && std::abs(a.y - b.y) <= merge;
  };

  std::vector<std::vector<Point2>> cut(seeds.size());
  std::vector<Point2> raw;
  for (const auto& cell : vd.cells()) {
    const std::size_t k = cell.source_index();
    if (k >= seeds.size()) continue;  // a sentinel's cell
    raw.clear();
    const auto* e = cell.incident_edge();
    do {
      if (!e->is_finite()) throw std::logic_error("make_floe_field: a seed's Voronoi cell is unbounded");
      raw.push_back({e->vertex0()->x(), e->vertex0()->y()});
      e = e->next();  // the next edge of the cell, counter-clockwise (Boost.Polygon's voronoi_edge::next)
    } while (e != cell.incident_edge());
    auto poly = clip(clip(clip(clip(raw, 0, 0.0, false), 0, fx, true), 1, 0.0, false), 1, fy, true);
    auto& out = cut[k];
    for (const auto& p : poly) {
      if (out.empty() || !same(p, out.back())) out.push_back(p);
    }
    while (out.size() > 1 && same(out.back(), out.front())) out.pop_back();
  }
  for (const auto& c : cut) {
    // A cell contains its seed, a point of the field, and a neighbourhood of it within the field.
    if (c.size() < 3) throw std::logic_error("make_floe_field: a seed has no cut cell");
  }
  return cut;
}

}  // namespace detail::floe_field

/// Throws std::invalid_argument, naming the parameter and its allowed range, for parameters make_floe_field refuses:
/// a non-positive or non-finite length, width, thickness or floe_area; a concentration outside (0, 1]; a dilation
/// outside [0, thickness / 2); concentration * floe_area <= pi dilation^2 (a floe too small for its dilation, named
/// floe_area); fewer than 3 or more than max_seeds seeds (named floe_area); lloyd outside [0, max_lloyd]; grid_units
/// outside [min_grid_units, max_grid_units] or too few units on the shorter side.
inline void check(const FloeFieldParams& p) {
  using detail::floe_field::num;
  using detail::floe_field::refuse;
  detail::floe_field::require_positive("length", p.length, "m");
  detail::floe_field::require_positive("width", p.width, "m");
  detail::floe_field::require_positive("thickness", p.thickness, "m");
  detail::floe_field::require_positive("floe_area", p.floe_area, "m^2");
  if (!(p.concentration > 0.0 && p.concentration <= 1.0)) refuse("concentration", p.concentration, "(0, 1]");
  if (!(p.dilation >= 0.0 && p.dilation < 0.5 * p.thickness)) {
    refuse("dilation", p.dilation, "[0, thickness / 2) = [0, " + num(0.5 * p.thickness) + ") m");
  }
  const double disc = math::pi<double> * p.dilation * p.dilation;
  if (!(p.concentration * p.floe_area > disc)) {
    refuse("floe_area", p.floe_area,
           "> pi dilation^2 / concentration = " + num(disc / p.concentration) +
               " m^2 (a floe too small for its dilation: its share of the ice, concentration * floe_area, must exceed "
               "the disc pi dilation^2 that even a point core covers)");
  }
  const double seeds = p.length * p.width / p.floe_area;
  if (!(seeds >= 2.5)) {
    refuse("floe_area", p.floe_area,
           "<= length * width / 2.5 = " + num(p.length * p.width / 2.5) +
               " m^2, so that round(length * width / floe_area) gives at least 3 seeds");
  }
  if (!(seeds < static_cast<double>(FloeFieldParams::max_seeds) + 0.5)) {
    refuse("floe_area", p.floe_area,
           ">= length * width / max_seeds = " + num(p.length * p.width / FloeFieldParams::max_seeds) +
               " m^2, so that round(length * width / floe_area) gives at most " +
               std::to_string(FloeFieldParams::max_seeds) + " seeds");
  }
  if (p.lloyd < 0 || p.lloyd > FloeFieldParams::max_lloyd) {
    refuse("lloyd", p.lloyd, "an integer in [0, " + std::to_string(FloeFieldParams::max_lloyd) + "]");
  }
  if (p.grid_units < FloeFieldParams::min_grid_units || p.grid_units > FloeFieldParams::max_grid_units) {
    refuse("grid_units", p.grid_units,
           "an integer in [" + std::to_string(FloeFieldParams::min_grid_units) + ", " +
               std::to_string(FloeFieldParams::max_grid_units) + "]");
  }
  if (detail::floe_field::short_units(p) < FloeFieldParams::min_grid_units) {
    refuse("grid_units", p.grid_units,
           ">= " + std::to_string(FloeFieldParams::min_grid_units) + " * longer side / shorter side = " +
               num(FloeFieldParams::min_grid_units * std::max(p.length, p.width) / std::min(p.length, p.width)) +
               ", so that the shorter side gets " + std::to_string(FloeFieldParams::min_grid_units) + " units");
  }
}

/// Footprint of a convex polygon of area `area` (m^2) and perimeter `perimeter` (m) dilated by a disc of radius
/// `dilation` (m), m^2: A + P r + pi r^2 (Steiner's formula for the parallel set of a convex body; Schneider 2014,
/// "Convex Bodies: The Brunn-Minkowski Theory"). It is the horizontal section through the middle of the dilated
/// polyhedron, its largest.
[[nodiscard]] inline double dilated_footprint(double area, double perimeter, double dilation) {
  return area + perimeter * dilation + math::pi<double> * dilation * dilation;
}

/// Removes repeated grid points from `seeds`, leaving them sorted (x, then y); returns how many were removed.
/// boost::polygon::construct_voronoi drops repeated sites silently, which would leave a seed without a cell.
inline std::size_t remove_duplicate_seeds(std::vector<GridPoint>& seeds) {
  const std::size_t before = seeds.size();
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  return before - seeds.size();
}

/// The prism of the counter-clockwise convex polygon `polygon` (m, at least 3 vertices) between heights z_lo < z_hi
/// (m): vertices 0..n-1 the polygon at z_lo, n..2n-1 at z_hi; faces bottom, top, then one quadrilateral per edge,
/// each counter-clockwise seen from outside. Throws std::invalid_argument for fewer than 3 vertices, a polygon that
/// is not counter-clockwise, or z_hi <= z_lo.
[[nodiscard]] inline ConvexPrism extrude(const std::vector<Point2>& polygon, double z_lo, double z_hi) {
  if (polygon.size() < 3) throw std::invalid_argument("extrude: polygon needs at least 3 vertices");
  if (!(detail::floe_field::measure(polygon).area > 0.0)) {
    throw std::invalid_argument("extrude: polygon must be counter-clockwise with a positive area");
  }
  if (!(z_hi > z_lo) || !std::isfinite(z_lo) || !std::isfinite(z_hi)) {
    throw std::invalid_argument("extrude: need finite z_lo < z_hi, got z_lo = " + detail::floe_field::num(z_lo) +
                                " m, z_hi = " + detail::floe_field::num(z_hi) + " m");
  }
  const auto n = static_cast<Index>(polygon.size());
  ConvexPrism prism;
  prism.vertices.reserve(2 * polygon.size());
  for (const auto& p : polygon) prism.vertices.push_back({p.x, p.y, z_lo});
  for (const auto& p : polygon) prism.vertices.push_back({p.x, p.y, z_hi});
  // Seen from below the counter-clockwise polygon turns clockwise, so the bottom runs backwards.
  std::vector<Index> bottom(n), top(n);
  for (Index i = 0; i < n; ++i) {
    bottom[i] = n - 1 - i;
    top[i] = n + i;
  }
  prism.faces.push_back(std::move(bottom));
  prism.faces.push_back(std::move(top));
  // Side i: along edge (i, i + 1) at the bottom, then up: (p_{i+1} - p_i) x e_z is the edge's outward normal.
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    prism.faces.push_back({i, j, n + j, n + i});
  }
  return prism;
}

/// The core of floe `i` of `field` as a closed prism from core_z_lo to core_z_hi (m); dilated by the field's
/// dilation it is the floe, of thickness params.thickness. Throws std::out_of_range for i >= field.cells.size().
[[nodiscard]] inline ConvexPrism core_prism(const FloeField& field, std::size_t i) {
  return extrude(field.cells.at(i).core, field.core_z_lo, field.core_z_hi);
}

/// Generates a Voronoi floe field of broken ice (host only). Refuses bad parameters (see check) before any work.
///
/// 1. round(length * width / floe_area) seeds are drawn uniformly on the integer grid (FloeFieldParams) by
///    std::mt19937_64 from `seed`; repeated grid points are removed and counted.
/// 2. The Voronoi diagram of the seeds (boost::polygon::construct_voronoi, exact predicates on int32 sites) is closed
///    by four distant sentinel seeds, and each seed's cell is cut to the field (by four half-plane clips, exact on
///    the field's sides; see detail::floe_field::cut_cells for why not boost::geometry::intersection).
/// 3. `lloyd` times, every seed moves to its cut cell's centroid rounded to the grid, and the cells are rebuilt
///    (Lloyd 1982, IEEE Trans. Inf. Theory 28(2) 129-137, "method I"). Each move lowers the tessellation's
///    quantisation energy, sum over cells of the integral of |x - seed|^2, towards a centroidal Voronoi tessellation
///    whose interior cells tend to equal hexagons (Du, Faber and Gunzburger 1999, SIAM Review 41(4) 637-676): the
///    area spread narrows, from the coefficient of variation 0.53 of the Poisson-Voronoi cell (variance 0.280 times
///    the squared mean area: Weaire, Kermode and Wejchert 1986, Phil. Mag. B 53(5) L101; Okabe et al. 2000,
///    "Spatial Tessellations", ch. 5) to 0.24 after 5 iterations in a field of 600 cells, whose cells cut by the
///    field's sides keep part of the spread (tests/unit/test_floe_field.cpp).
/// 4. Each cut cell (area A, perimeter P) is shrunk about its centroid by the s in (0, 1] that solves
///    s^2 A + s P r + pi r^2 = C A (dilated_footprint of the core), so the dilated floes cover the fraction C of the
///    field; the cores are extruded to thickness h - 2 r (core_prism).
///
/// The seeds are integers drawn by bit arithmetic from a generator the standard fixes bit for bit, and the rest is
/// IEEE double arithmetic with correctly rounded square roots, so a seed gives the same field on every platform
/// whose compiler does not contract a * b + c into fused multiply-adds (x86-64 without FMA in its -march, the
/// default; on AArch64, or with -march=native, build with -ffp-contract=off for bit-identical fields).
///
/// Throws std::runtime_error when a cell is so small that even a point core's dilation covers more than C times
/// its area (C A <= pi r^2; rare: a sliver at the field's edge, a tiny Poisson-Voronoi cell); more Lloyd
/// iterations, another seed, a larger floe_area or a smaller dilation avoid it.
[[nodiscard]] inline FloeField make_floe_field(const FloeFieldParams& p) {
  check(p);
  namespace ff = detail::floe_field;
  FloeField field;
  field.params = p;
  const std::int64_t longer = p.grid_units, shorter = ff::short_units(p);
  field.nx = p.length >= p.width ? longer : shorter;
  field.ny = p.length >= p.width ? shorter : longer;
  field.grid_x = p.length / static_cast<double>(field.nx);
  field.grid_y = p.width / static_cast<double>(field.ny);
  field.core_z_hi = 0.5 * (p.thickness - 2.0 * p.dilation);
  field.core_z_lo = -field.core_z_hi;

  const auto n = static_cast<std::size_t>(std::llround(p.length * p.width / p.floe_area));
  std::mt19937_64 rng(p.seed);
  std::vector<GridPoint> seeds(n);
  for (auto& s : seeds) {
    s.x = ff::draw(rng, field.nx);  // x before y, in two statements: the order of the draws is fixed
    s.y = ff::draw(rng, field.ny);
  }
  field.seeds_drawn = n;
  field.duplicates_removed = remove_duplicate_seeds(seeds);
  auto cut = ff::cut_cells(seeds, field.nx, field.ny);
  for (int it = 0; it < p.lloyd; ++it) {
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      // The centroid of a convex cell inside the field is inside the field, so the rounded seed is a grid point of it.
      const Point2 c = ff::measure(cut[k]).centroid;
      seeds[k] = {static_cast<std::int32_t>(std::clamp<std::int64_t>(std::llround(c.x), 0, field.nx)),
                  static_cast<std::int32_t>(std::clamp<std::int64_t>(std::llround(c.y), 0, field.ny))};
    }
    field.duplicates_removed += remove_duplicate_seeds(seeds);
    cut = ff::cut_cells(seeds, field.nx, field.ny);
  }

  // Grid units to metres; y from [0, ny] to [-width/2, width/2]. The clamps take the rounding of the last bit off the
  // sides, so that every vertex is in the field.
  const double half_ny = 0.5 * static_cast<double>(field.ny), half_w = 0.5 * p.width;
  const auto to_m = [&](const Point2& u) {
    return Point2{std::clamp(u.x * field.grid_x, 0.0, p.length),
                  std::clamp((u.y - half_ny) * field.grid_y, -half_w, half_w)};
  };
  const double r = p.dilation, disc = math::pi<double> * r * r;
  field.cells.resize(seeds.size());
  field.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    FloeCell& cell = field.cells[k];
    cell.grid_seed = seeds[k];
    cell.seed = to_m({static_cast<double>(seeds[k].x), static_cast<double>(seeds[k].y)});
    cell.polygon.reserve(cut[k].size());
    for (const auto& u : cut[k]) cell.polygon.push_back(to_m(u));
    const auto m = ff::measure(cell.polygon);
    cell.area = m.area;
    cell.perimeter = m.perimeter;
    cell.centroid = m.centroid;
    // s^2 A + s P r - (C A - pi r^2) = 0, positive root in the form without cancellation for small P r.
    const double share = p.concentration * cell.area - disc;
    if (!(share > 0.0)) {
      throw std::runtime_error("make_floe_field: cell " + std::to_string(k) + " has area " + ff::num(cell.area) +
                               " m^2, at most pi dilation^2 / concentration = " + ff::num(disc / p.concentration) +
                               " m^2, so no core gives its footprint; use more lloyd iterations, another seed, a "
                               "larger floe_area or a smaller dilation");
    }
    const double pr = cell.perimeter * r;
    cell.scale = std::min(1.0, 2.0 * share / (pr + std::sqrt(pr * pr + 4.0 * cell.area * share)));
    const double s = cell.scale;
    cell.core.reserve(cell.polygon.size());
    for (const auto& q : cell.polygon) {
      cell.core.push_back(
          {cell.centroid.x + s * (q.x - cell.centroid.x), cell.centroid.y + s * (q.y - cell.centroid.y)});
    }
    // The core's edge e lies on the line at s d_e from the centroid, parallel to the cell's edge at d_e, and the
    // dilation reaches r beyond it.
    cell.clearance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < cell.polygon.size(); ++i) {
      const Point2& a = cell.polygon[i];
      const Point2& b = cell.polygon[(i + 1) % cell.polygon.size()];
      const double dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
      const double d = (dy * (a.x - cell.centroid.x) - dx * (a.y - cell.centroid.y)) / len;
      cell.clearance = std::min(cell.clearance, (1.0 - s) * d - r);
    }
    field.min_clearance = std::min(field.min_clearance, cell.clearance);
  }
  return field;
}

}  // namespace icedem::geometry
