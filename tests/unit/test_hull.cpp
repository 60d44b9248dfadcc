// SPDX-License-Identifier: MIT
// Generated ship hull (closedness, main dimensions, stem and entrance angles measured on the mesh)
// and exact hydrostatics against hand-computed boxes, prisms and tilted cubes.
#include "support/doctest_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/geometry/generators.hpp"
#include "icedem/geometry/hull.hpp"
#include "icedem/geometry/mesh_tools.hpp"

namespace {

namespace geo = icedem::geometry;
using geo::HullParams;
using geo::TriangleMesh;
using V3 = icedem::math::Vec3<double>;
constexpr double pi = icedem::math::pi<double>;

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }
double deg(double rad) { return rad * 180.0 / pi; }

/// Largest x among the vertices at height z exactly (the stem, or the flat front), m.
V3 foremost_at(const TriangleMesh& m, double z) {
  V3 best{-1e300, 0.0, z};
  for (const auto& v : m.vertices) {
    if (v.z == z && v.x > best.x) best = v;
  }
  return best;
}

/// Area of the waterline polygon of a hull at height z, m^2, from the mesh's vertices alone: the
/// polygon is symmetric about y = 0 and x-monotone, so its area is 2 * integral of the port
/// half-breadth over x, exact for the piecewise-linear boundary by the trapezoid rule (at the
/// transom, where several vertices share one x, the boundary is the largest y).
double waterline_area_from_vertices(const TriangleMesh& m, double z) {
  std::map<double, double> port;  // x -> largest y >= 0 at that x
  for (const auto& v : m.vertices) {
    if (v.z != z || v.y < 0.0) continue;
    auto [it, fresh] = port.emplace(v.x, v.y);
    if (!fresh) it->second = std::max(it->second, v.y);
  }
  double area = 0.0;
  for (auto it = port.begin(); std::next(it) != port.end(); ++it) {
    const auto nx = std::next(it);
    area += (nx->first - it->first) * (it->second + nx->second);  // 2 * trapezoid
  }
  return area;
}

/// Outward closed box [lo, hi]: box_walls' lidded box (inward) with every triangle reversed.
TriangleMesh outward_box(const V3& lo, const V3& hi) {
  auto m = geo::box_walls(lo, hi, true);
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  m.name = "outward_box";
  return m;
}

/// Rotates every vertex about the x axis through `centre` by angle (rad).
void rotate_x_about(TriangleMesh& m, const V3& centre, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto& v : m.vertices) {
    const V3 r = v - centre;
    v = centre + V3{r.x, c * r.y - s * r.z, s * r.y + c * r.z};
  }
}

/// Mirror z -> 2 level - z with the triangles reversed (still closed and outward), so that the part
/// of the original above `level` is the part of the mirror below it.
TriangleMesh mirrored_about(TriangleMesh m, double level) {
  for (auto& v : m.vertices) v.z = 2.0 * level - v.z;
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

HullParams box_params(double L, double B, double T, double D) {
  HullParams p;
  p.length = L;
  p.beam = B;
  p.draft = T;
  p.depth = D;
  p.flare_angle = 90.0;
  p.bow_length = 0.0;
  p.parallel_length = L;
  return p;
}

}  // namespace

TEST_CASE("hull: the default and model hulls are closed, outward and have their main dimensions") {
  const HullParams full{};
  const HullParams model = HullParams::model();
  // The model is the default at 1:80 (documented dimensions).
  CHECK(model.length == doctest::Approx(2.0875).epsilon(1e-15));
  CHECK(model.beam == doctest::Approx(0.2825).epsilon(1e-15));
  CHECK(model.draft == doctest::Approx(0.1125).epsilon(1e-15));
  CHECK(model.depth == doctest::Approx(0.1875).epsilon(1e-15));
  CHECK(model.bow_length == doctest::Approx(0.4375).epsilon(1e-15));
  CHECK(model.parallel_length == doctest::Approx(1.0).epsilon(1e-15));

  double volumes[2] = {};
  int which = 0;
  for (const HullParams& p : {full, model}) {
    const auto m = geo::ship_hull(p);
    INFO("length = " << p.length);
    CHECK(m.name == "ship_hull");
    CHECK(geo::is_closed(m));
    CHECK_NOTHROW(geo::require_closed(m, "ship hull"));
    const double v = geo::signed_volume(m);
    CHECK(v > 0.0);  // outward
    volumes[which++] = v;
    // No degenerate triangle: every one has an area above 1e-9 of h^2 (h the station spacing).
    const double h = p.bow_length / p.bow_segments;
    double smallest = 1e300;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      const auto& a = m.vertices[tri[0]];
      smallest = std::min(
          smallest, 0.5 * icedem::math::norm(icedem::math::cross(m.vertices[tri[1]] - a, m.vertices[tri[2]] - a)));
    }
    CHECK(smallest > 1e-9 * h * h);
    // Edges stay near the station spacing (no 80 m midbody triangles): the longest is a twisted bow
    // quad's diagonal, under 3 h.
    CHECK(geo::max_edge_length(m) < 3.0 * h);

    // Extent, by construction: keel at -T, deck at D - T, waterline from -L/2 to the stem at L/2,
    // the deck's stem L/2 + (D - T) / tan(stem_angle) forward, half-breadth B/2 (wall-sided).
    const auto box = geo::bounding_box(m);
    const double L = p.length, tol = 1e-12 * L;
    CHECK(std::abs(box.lo.z + p.draft) < tol);
    CHECK(std::abs(box.hi.z - (p.depth - p.draft)) < tol);
    CHECK(std::abs(box.lo.x + 0.5 * L) < tol);
    CHECK(std::abs(box.hi.x - (0.5 * L + (p.depth - p.draft) / std::tan(pi / 6))) < tol);
    CHECK(std::abs(box.hi.y - 0.5 * p.beam) < tol);
    CHECK(std::abs(box.lo.y + 0.5 * p.beam) < tol);
    CHECK(std::abs(foremost_at(m, 0.0).x - 0.5 * L) < tol);
    CHECK(foremost_at(m, 0.0).y == 0.0);

    // Hydrostatics at the waterline: the displaced part is the hull below z = 0, the rest is the
    // mirror's part below it; together the whole solid (exact clipping, to round-off).
    const auto below = geo::hydrostatics(m, 0.0);
    const auto above = geo::hydrostatics(mirrored_about(m, 0.0), 0.0);
    CHECK(rel_err(below.volume + above.volume, v) < 1e-12);
    CHECK(rel_err(below.waterplane_area, above.waterplane_area) < 1e-12);
    CHECK(rel_err(below.waterplane_area, waterline_area_from_vertices(m, 0.0)) < 1e-12);
    CHECK(below.centre_of_buoyancy.z < 0.0);
    CHECK(below.centre_of_buoyancy.z > -p.draft);
    // Port-starboard mirror symmetry: every vertex has its mirror, and the centre of buoyancy lies
    // in the centre plane (the twisted bow quads are split along mirrored diagonals).
    std::vector<V3> sorted = m.vertices, mirrored = m.vertices;
    for (auto& q : mirrored) q.y = -q.y;
    const auto by_xyz = [](const V3& u, const V3& w) {
      return u.x != w.x ? u.x < w.x : (u.y != w.y ? u.y < w.y : u.z < w.z);
    };
    std::sort(sorted.begin(), sorted.end(), by_xyz);
    std::sort(mirrored.begin(), mirrored.end(), by_xyz);
    CHECK(sorted == mirrored);
    CHECK(std::abs(below.centre_of_buoyancy.y) < 1e-12 * L);
    // Block coefficient V / (L B T) of the displaced part: fuller than a real ship (documented),
    // but a ship, not a box.
    const double cb = below.volume / (L * p.beam * p.draft);
    CHECK(cb > 0.7);
    CHECK(cb < 0.9);
  }
  // Geometric similarity: the same stations and levels, every coordinate divided by 80.
  CHECK(rel_err(volumes[1] * 80.0 * 80.0 * 80.0, volumes[0]) < 1e-12);
}

TEST_CASE("hull: a box hull has volume L B D, displacement L B T and waterplane area L B") {
  // Reference: the box [-L/2, L/2] x [-B/2, B/2] x [-T, D - T], by hand.
  const double L = 100.0, B = 20.0, T = 8.0, D = 14.0;
  const auto m = geo::ship_hull(box_params(L, B, T, D));
  CHECK(geo::is_closed(m));
  CHECK(rel_err(geo::signed_volume(m), L * B * D) < 1e-12);
  const auto wl = geo::hydrostatics(m, 0.0);
  CHECK(rel_err(wl.volume, L * B * T) < 1e-12);
  CHECK(rel_err(wl.waterplane_area, L * B) < 1e-12);
  CHECK(std::abs(wl.centre_of_buoyancy.x) < 1e-12 * L);
  CHECK(std::abs(wl.centre_of_buoyancy.y) < 1e-12 * L);
  CHECK(rel_err(wl.centre_of_buoyancy.z, -0.5 * T) < 1e-12);
  // A level between mesh levels (the box's levels are h = 100/24 m apart): 5.3 m immersion.
  const auto mid = geo::hydrostatics(m, -2.7);
  CHECK(rel_err(mid.volume, L * B * 5.3) < 1e-12);
  CHECK(rel_err(mid.waterplane_area, L * B) < 1e-12);
  CHECK(rel_err(mid.centre_of_buoyancy.z, -T + 0.5 * 5.3) < 1e-12);
  // Above the deck: the whole box, no section; below the keel: nothing.
  const auto over = geo::hydrostatics(m, D);
  CHECK(rel_err(over.volume, L * B * D) < 1e-12);
  CHECK(std::abs(over.waterplane_area) < 1e-12 * L * B);
  const auto under = geo::hydrostatics(m, -T - 1.0);
  CHECK(under.volume == 0.0);
  CHECK(under.waterplane_area == 0.0);
  CHECK(under.centre_of_buoyancy == V3{});

  // Flared box (sides 60 deg from horizontal): half-breadth b + z cot(beta), so by hand
  // V(z < 0) = L (B T - T^2 cot beta), waterplane L B, z_B = -(b T^2 - 2 cot(beta) T^3 / 3) / (B T - T^2 cot beta).
  auto flared = box_params(L, B, T, D);
  flared.flare_angle = 60.0;
  const auto fm = geo::ship_hull(flared);
  CHECK(geo::is_closed(fm));
  const double c = 1.0 / std::tan(pi / 3), b = 0.5 * B;
  CHECK(rel_err(geo::signed_volume(fm), L * (B * D + c * ((D - T) * (D - T) - T * T))) < 1e-12);
  const auto fw = geo::hydrostatics(fm, 0.0);
  CHECK(rel_err(fw.volume, L * (B * T - T * T * c)) < 1e-12);
  CHECK(rel_err(fw.waterplane_area, L * B) < 1e-12);
  CHECK(rel_err(fw.centre_of_buoyancy.z, -(b * T * T - 2.0 * c * T * T * T / 3.0) / (B * T - T * T * c)) < 1e-12);
}

TEST_CASE("hull: with a vertical stem and vertical sides the hull is a prism, D times its waterline area") {
  // Reference: a prism's volume is its height times its section; the section is computed from the
  // mesh's own waterline vertices (trapezoid rule on the x-monotone polygon), not by hydrostatics.
  HullParams p{};
  p.stem_angle = 90.0;
  p.flare_angle = 90.0;
  for (const double transom : {0.6, 1.0}) {
    p.transom_fraction = transom;
    const auto m = geo::ship_hull(p);
    CHECK(geo::is_closed(m));
    const double area = waterline_area_from_vertices(m, 0.0);
    CHECK(rel_err(geo::signed_volume(m), p.depth * area) < 1e-12);
    // Every level has the same polygon: keel and deck areas equal the waterline's.
    CHECK(rel_err(waterline_area_from_vertices(m, -p.draft), area) < 1e-12);
    CHECK(rel_err(waterline_area_from_vertices(m, p.depth - p.draft), area) < 1e-12);
    for (const double level : {0.0, -4.4, 3.1}) {
      const auto hs = geo::hydrostatics(m, level);
      CHECK(rel_err(hs.waterplane_area, area) < 1e-12);
      CHECK(rel_err(hs.volume, (level + p.draft) * area) < 1e-12);
      CHECK(rel_err(hs.centre_of_buoyancy.z, 0.5 * (level - p.draft)) < 1e-12);
    }
  }
}

TEST_CASE("hull: stem and entrance angles measured on the mesh's vertices match the parameters") {
  // stem: the line through the foremost vertices of the keel and deck levels, from horizontal;
  // entrance: the first waterline edge, from the stem vertex to the foremost port vertex at z = 0.
  struct Case {
    double stem, entrance, flare;
  };
  for (const Case c : {Case{30.0, 30.0, 90.0}, Case{20.0, 20.0, 90.0}, Case{60.0, 32.0, 80.0}, Case{90.0, 18.0, 90.0},
                       Case{15.0, 25.0, 70.0}}) {
    for (const double scale : {1.0, 1.0 / 80.0}) {
      HullParams p = HullParams{}.scaled(scale);
      p.stem_angle = c.stem;
      p.entrance_angle = c.entrance;
      p.flare_angle = c.flare;
      INFO("stem " << c.stem << ", entrance " << c.entrance << ", flare " << c.flare << ", scale " << scale);
      const auto m = geo::ship_hull(p);
      REQUIRE(geo::is_closed(m));
      CHECK(geo::signed_volume(m) > 0.0);

      const V3 keel = foremost_at(m, -p.draft), deck = foremost_at(m, p.depth - p.draft), wl = foremost_at(m, 0.0);
      CHECK(keel.y == 0.0);
      CHECK(deck.y == 0.0);
      const double stem = deg(std::atan2(deck.z - keel.z, deck.x - keel.x));
      CHECK(std::abs(stem - c.stem) < 0.5);   // issue: 0.5 deg
      CHECK(std::abs(stem - c.stem) < 1e-9);  // by construction the stem line is exact
      // The waterline stem lies on that line, at x = L/2.
      CHECK(std::abs(wl.x - 0.5 * p.length) < 1e-12 * p.length);
      CHECK(std::abs((wl.x - keel.x) * (deck.z - keel.z) - (wl.z - keel.z) * (deck.x - keel.x)) <
            1e-12 * p.length * p.length);

      V3 next{-1e300, 0.0, 0.0};
      for (const auto& v : m.vertices) {
        if (v.z == 0.0 && v.y > 0.0 && v.x > next.x) next = v;
      }
      const double entrance = deg(std::atan2(next.y, wl.x - next.x));
      CHECK(std::abs(entrance - c.entrance) < 0.5);   // issue: 0.5 deg
      CHECK(std::abs(entrance - c.entrance) < 1e-9);  // the first edge lies on the straight entrance

      // The waterline reaches the half-beam at the shoulder L/2 - bow_length and keeps it over
      // the parallel midbody.
      double shoulder = -1e300, midbody_end = 1e300;
      for (const auto& v : m.vertices) {
        if (v.z == 0.0 && std::abs(v.y - 0.5 * p.beam) < 1e-12 * p.beam) {
          shoulder = std::max(shoulder, v.x);
          midbody_end = std::min(midbody_end, v.x);
        }
      }
      CHECK(std::abs(shoulder - (0.5 * p.length - p.bow_length)) < 1e-12 * p.length);
      CHECK(std::abs(shoulder - midbody_end - p.parallel_length) < 1e-12 * p.length);
    }
  }
}

TEST_CASE("hull: hydrostatics of cubes, upright and tilted, against hand-computed values") {
  const double a = 2.0;
  const V3 centre{1.0, -2.0, 3.0};
  const V3 half{0.5 * a, 0.5 * a, 0.5 * a};
  const auto cube = outward_box(centre - half, centre + half);
  REQUIRE(geo::is_closed(cube));
  REQUIRE(geo::signed_volume(cube) == doctest::Approx(a * a * a).epsilon(1e-14));

  // Upright, cut at mid height: half the cube, centroid a/4 below the centre, section a^2.
  const auto mid = geo::hydrostatics(cube, centre.z);
  CHECK(mid.volume == doctest::Approx(0.5 * a * a * a).epsilon(1e-14));
  CHECK(mid.waterplane_area == doctest::Approx(a * a).epsilon(1e-14));
  CHECK(mid.centre_of_buoyancy.x == doctest::Approx(centre.x).epsilon(1e-14));
  CHECK(mid.centre_of_buoyancy.y == doctest::Approx(centre.y).epsilon(1e-14));
  CHECK(mid.centre_of_buoyancy.z == doctest::Approx(centre.z - 0.25 * a).epsilon(1e-14));
  // Cut 0.3 above the bottom: a^2 0.3, centroid 0.15 above the bottom.
  const auto low = geo::hydrostatics(cube, centre.z - 0.5 * a + 0.3);
  CHECK(low.volume == doctest::Approx(a * a * 0.3).epsilon(1e-13));
  CHECK(low.centre_of_buoyancy.z == doctest::Approx(centre.z - 0.5 * a + 0.15).epsilon(1e-13));

  // Tilted 45 deg about x (a diamond section in y-z, corners a/sqrt(2) from the centre).
  auto diamond = cube;
  rotate_x_about(diamond, centre, pi / 4);
  REQUIRE(geo::is_closed(diamond));
  const double r = a / std::sqrt(2.0);
  // Through the centre: half the cube; section a x 2r; the lower half-diamond is a triangle of
  // height r, so the centroid is r/3 below the centre.
  const auto d_mid = geo::hydrostatics(diamond, centre.z);
  CHECK(d_mid.volume == doctest::Approx(0.5 * a * a * a).epsilon(1e-13));
  CHECK(d_mid.waterplane_area == doctest::Approx(a * 2.0 * r).epsilon(1e-13));
  CHECK(d_mid.centre_of_buoyancy.x == doctest::Approx(centre.x).epsilon(1e-13));
  CHECK(std::abs(d_mid.centre_of_buoyancy.y - centre.y) < 1e-13);
  CHECK(d_mid.centre_of_buoyancy.z == doctest::Approx(centre.z - r / 3.0).epsilon(1e-13));
  // d = 0.4 above the bottom corner (a right angle with 45 deg sides): section width 2d, so the
  // displaced part is a prism of the triangle of area d^2: V = a d^2, waterplane a 2d, centroid
  // at 2d/3 above the corner.
  const double d = 0.4, bottom = centre.z - r;
  const auto d_low = geo::hydrostatics(diamond, bottom + d);
  CHECK(d_low.volume == doctest::Approx(a * d * d).epsilon(1e-12));
  CHECK(d_low.waterplane_area == doctest::Approx(a * 2.0 * d).epsilon(1e-12));
  CHECK(d_low.centre_of_buoyancy.z == doctest::Approx(bottom + 2.0 * d / 3.0).epsilon(1e-12));

  // Tilted 30 deg, cut through the centre: any plane through the centre halves a centrally
  // symmetric solid; the chord through the centre of the rotated square is a / cos(30 deg); the
  // centroid of the lower half is that of its section, the quadrilateral (crossing, corner at 255 deg,
  // corner at 345 deg, crossing) of the square whose corners are r from the centre at 75 + 90 k deg,
  // by the shoelace formula.
  auto tilted = cube;
  rotate_x_about(tilted, centre, pi / 6);
  const auto t_mid = geo::hydrostatics(tilted, centre.z);
  CHECK(t_mid.volume == doctest::Approx(0.5 * a * a * a).epsilon(1e-13));
  CHECK(t_mid.waterplane_area == doctest::Approx(a * a / std::cos(pi / 6)).epsilon(1e-13));
  const double w = 0.5 * a / std::cos(pi / 6);
  const double q[4][2] = {{-w, 0.0},
                          {r * std::cos(255.0 * pi / 180), r * std::sin(255.0 * pi / 180)},
                          {r * std::cos(345.0 * pi / 180), r * std::sin(345.0 * pi / 180)},
                          {w, 0.0}};
  double area2 = 0.0, my = 0.0, mz = 0.0;
  for (int k = 0; k < 4; ++k) {
    const auto& u = q[k];
    const auto& v = q[(k + 1) % 4];
    const double cr = u[0] * v[1] - v[0] * u[1];
    area2 += cr;
    my += (u[0] + v[0]) * cr;
    mz += (u[1] + v[1]) * cr;
  }
  CHECK(0.5 * area2 == doctest::Approx(0.5 * a * a).epsilon(1e-13));  // the section is half the square
  CHECK(t_mid.centre_of_buoyancy.y == doctest::Approx(centre.y + my / (3.0 * area2)).epsilon(1e-13));
  CHECK(t_mid.centre_of_buoyancy.z == doctest::Approx(centre.z + mz / (3.0 * area2)).epsilon(1e-13));
  CHECK(t_mid.centre_of_buoyancy.x == doctest::Approx(centre.x).epsilon(1e-13));

  // Far from the origin, the same numbers (apex at the bounding-box centre, no lost digits).
  auto far = tilted;
  geo::translate(far, {1e5, -3e4, 0.0});
  const auto f_mid = geo::hydrostatics(far, centre.z);
  CHECK(f_mid.volume == doctest::Approx(t_mid.volume).epsilon(1e-10));
  CHECK(f_mid.waterplane_area == doctest::Approx(t_mid.waterplane_area).epsilon(1e-10));
  CHECK(f_mid.centre_of_buoyancy.z == doctest::Approx(t_mid.centre_of_buoyancy.z).epsilon(1e-10));
}

TEST_CASE("hull: the waterplane area is the derivative of the displaced volume with the level") {
  // dV/dz = A(z) (a slice of thickness dz has volume A dz): central differences over +-1e-4 m on
  // the default hull, whose sections are piecewise quadratic in z, agree to O(dz^2).
  const HullParams p{};
  const auto m = geo::ship_hull(p);
  for (const double level : {-7.3, -0.6, 0.0, 2.9}) {
    const double dz = 1e-4;
    const double dv = geo::hydrostatics(m, level + dz).volume - geo::hydrostatics(m, level - dz).volume;
    CHECK(dv / (2.0 * dz) == doctest::Approx(geo::hydrostatics(m, level).waterplane_area).epsilon(1e-6));
  }
}

TEST_CASE("hull: bad parameters and meshes are refused with the parameter's name and range") {
  const auto refuses = [](auto edit, const char* text) {
    HullParams p{};
    edit(p);
    CHECK_THROWS_WITH_AS((void)geo::ship_hull(p), doctest::Contains(text), std::invalid_argument);
    CHECK_THROWS_WITH_AS(geo::check_hull_params(p), doctest::Contains(text), std::invalid_argument);
  };
  refuses([](HullParams& p) { p.length = 0.0; }, "HullParams.length");
  refuses([](HullParams& p) { p.beam = -1.0; }, "HullParams.beam");
  refuses([](HullParams& p) { p.draft = 0.0; }, "HullParams.draft");
  refuses([](HullParams& p) { p.depth = std::nan(""); }, "HullParams.depth");
  refuses([](HullParams& p) { p.draft = p.depth; }, "HullParams.draft = 15 is outside the allowed range: < depth");
  refuses([](HullParams& p) { p.stem_angle = 0.0; }, "HullParams.stem_angle");
  refuses([](HullParams& p) { p.stem_angle = 90.5; }, "(0, 90] deg");
  refuses([](HullParams& p) { p.entrance_angle = -5.0; }, "HullParams.entrance_angle");
  refuses([](HullParams& p) { p.flare_angle = 0.0; }, "HullParams.flare_angle");
  refuses([](HullParams& p) { p.flare_angle = 120.0; }, "(0, 90] deg");
  refuses([](HullParams& p) { p.bow_length = -1.0; }, "HullParams.bow_length");
  refuses([](HullParams& p) { p.parallel_length = -1.0; }, "HullParams.parallel_length");
  refuses([](HullParams& p) { p.parallel_length = 140.0; }, "HullParams.bow_length + HullParams.parallel_length");
  refuses([](HullParams& p) { p.parallel_length = 140.0; }, "<= length = 167 m");
  refuses([](HullParams& p) { p.transom_fraction = 0.0; }, "HullParams.transom_fraction");
  refuses([](HullParams& p) { p.transom_fraction = 1.5; }, "(0, 1]");
  refuses([](HullParams& p) { p.bow_segments = 2; }, "HullParams.bow_segments");
  refuses([](HullParams& p) { p.bow_segments = 1001; }, "[3, 1000]");
  // Relations between parameters: atan(9 / 11.3) = 38.5 deg of flare makes the sides meet at the
  // keel; atan(9 / 35) = 14.4 deg of stem puts the forefoot aft of the shoulder; the entrance
  // angle must lie in [atan(11.3 / 35), atan(22.6 / 35)] = [17.89, 32.85] deg.
  refuses([](HullParams& p) { p.flare_angle = 30.0; },
          "HullParams.flare_angle = 30 is outside the allowed range: (38.");
  refuses([](HullParams& p) { p.stem_angle = 10.0; }, "HullParams.stem_angle = 10 is outside the allowed range: (14.");
  refuses([](HullParams& p) { p.entrance_angle = 45.0; }, "HullParams.entrance_angle = 45 is outside");
  refuses([](HullParams& p) { p.entrance_angle = 45.0; }, "[17.89");
  refuses([](HullParams& p) { p.entrance_angle = 45.0; }, "bow_length in [11.3, 22.6] m");
  refuses([](HullParams& p) { p.entrance_angle = 10.0; }, "HullParams.entrance_angle = 10");
  refuses([](HullParams& p) { p.entrance_angle = 90.0; }, "bow_length = 0 for a flat front");
  refuses([](HullParams& p) { p.length = 1e7; }, "HullParams.bow_segments");  // a 4e8-vertex mesh
  CHECK_THROWS_WITH_AS((void)HullParams{}.scaled(0.0), doctest::Contains("factor"), std::invalid_argument);

  // Valid edge cases: the defaults, the model, a straight-wedge bow (tan = B / (2 Lbow)) and a bow
  // without midbody or stern; a flat front ignores stem and entrance angles.
  CHECK_NOTHROW(geo::check_hull_params(HullParams{}));
  CHECK_NOTHROW(geo::check_hull_params(HullParams::model()));
  HullParams wedge{};
  wedge.entrance_angle = std::atan(11.3 / 35.0) * 180.0 / pi;
  CHECK(geo::is_closed(geo::ship_hull(wedge)));
  HullParams all_bow{};
  all_bow.bow_length = 30.0;
  all_bow.length = 30.0;
  all_bow.parallel_length = 0.0;
  CHECK(geo::is_closed(geo::ship_hull(all_bow)));
  HullParams flat = box_params(50.0, 10.0, 4.0, 6.0);
  flat.parallel_length = 20.0;
  flat.stem_angle = 1.0;
  CHECK(geo::is_closed(geo::ship_hull(flat)));

  // hydrostatics needs a closed, outward mesh and a finite level.
  auto open = outward_box({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0});
  open.triangles.pop_back();
  CHECK_THROWS_WITH_AS((void)geo::hydrostatics(open, 0.5), doctest::Contains("not closed"), std::runtime_error);
  const auto inward = geo::box_walls({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, true);
  CHECK_THROWS_WITH_AS((void)geo::hydrostatics(inward, 0.5), doctest::Contains("signed volume of -1"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS((void)geo::hydrostatics(geo::ship_hull(HullParams::model()), std::nan("")),
                       doctest::Contains("hydrostatics: level"), std::invalid_argument);
}
