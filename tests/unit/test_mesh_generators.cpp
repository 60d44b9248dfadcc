// SPDX-License-Identifier: MIT
// Generated meshes (plane, box, pile, ice cone) and mesh tools against exact polygon formulas;
// the HCP sphere packing against its lattice counts.
#include "support/doctest_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "icedem/geometry/generators.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/scenarios/ice_sheet.hpp"

namespace {

using icedem::geometry::TriangleMesh;
using V3 = icedem::math::Vec3<double>;
constexpr double pi = icedem::math::pi<double>;

/// Area of the regular n-gon inscribed in a circle of radius r, m^2.
double ngon_area(int n, double r) { return 0.5 * n * r * r * std::sin(2.0 * pi / n); }

/// Frustum of a regular n-gon pyramid between radii r1, r2 and height h, m^3 (similar sections).
double ngon_frustum(int n, double r1, double r2, double h) {
  const double a1 = ngon_area(n, r1), a2 = ngon_area(n, r2);
  return h / 3.0 * (a1 + a2 + std::sqrt(a1 * a2));
}

double rel_err(double got, double want) { return std::abs(got - want) / std::abs(want); }

V3 tri_centroid(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0;
}

/// Message of the std::invalid_argument thrown by f, or "" when none is thrown.
template <class F>
std::string invalid_argument_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("vertical_pile is a closed n-gon prism whose volume tends to pi r^2 H") {
  using icedem::geometry::PileParams;
  const PileParams p{1.2, -4.0, 6.0, 48};
  const auto m = icedem::geometry::vertical_pile(p);
  const double r = 0.6, h = 10.0;
  CHECK(icedem::geometry::is_closed(m));
  CHECK_NOTHROW(icedem::geometry::require_closed(m, "pile wall"));
  // 2 poles + 2 rings; 2 cap fans and 1 band of 2 triangles per sector.
  CHECK(m.vertices.size() == 2 + 2 * 48);
  CHECK(m.triangles.size() == 4 * 48);
  // Exact: the mesh is the prism over the inscribed 48-gon; only round-off (1e-16 per term) differs.
  CHECK(rel_err(icedem::geometry::signed_volume(m), ngon_area(48, r) * h) < 1e-12);
  // Symmetric solid: centroid on the axis at mid-height, to round-off.
  const auto c = icedem::geometry::centroid(m);
  CHECK(std::abs(c.x) < 1e-12);
  CHECK(std::abs(c.y) < 1e-12);
  CHECK(std::abs(c.z - 1.0) < 1e-12);
  // Longest edge: the diagonal of a side quad, sqrt(H^2 + chord^2), chord = 2 r sin(pi / n).
  const double chord = 2.0 * r * std::sin(pi / 48);
  CHECK(std::abs(icedem::geometry::max_edge_length(m) - std::sqrt(h * h + chord * chord)) < 1e-12);

  // Convergence to the cylinder: 1 - sin(x)/x = x^2/6 - x^4/120 + ..., x = 2 pi / n, so the
  // relative deficit matches x^2/6 within 1 % for n >= 48 and the polygon is always inside.
  const double cylinder = pi * r * r * h;
  for (int n : {48, 96, 1000}) {
    const double v = icedem::geometry::signed_volume(icedem::geometry::vertical_pile({1.2, -4.0, 6.0, n}));
    const double x = 2.0 * pi / n;
    CHECK(v < cylinder);
    CHECK(rel_err((cylinder - v) / cylinder, x * x / 6.0) < 0.01);
  }
}

TEST_CASE("ice_cone is closed, outward and has the exact volume of its polygonal frusta") {
  using icedem::geometry::IceConeParams;
  const IceConeParams p{};  // the documented (assumed) JZ20-2 MUQ-like defaults
  const int n = p.n_segments;
  // Derived dimensions, by hand: 3.2 + 2 * 1.5 / tan(60 deg) and 0 + 0.6 * tan(60 deg).
  CHECK(std::abs(p.cone_bottom_diameter() - (3.2 + 3.0 / std::sqrt(3.0))) < 1e-12);
  CHECK(std::abs(p.cone_top_z() - 0.6 * std::sqrt(3.0)) < 1e-12);

  const auto m = icedem::geometry::ice_cone(p);
  CHECK(icedem::geometry::is_closed(m));
  CHECK(m.vertices.size() == std::size_t(2 + 5 * n));  // 2 poles + 5 rings
  CHECK(m.triangles.size() == std::size_t(10 * n));    // 2 fans + 4 bands of 2n

  // Exact volume: pile prism + cone frustum + neck prism (the flat underside adds none).
  const double rp = 0.75, rb = 0.5 * p.cone_bottom_diameter(), rn = 1.0, zc = p.cone_top_z();
  const double want = ngon_area(n, rp) * (p.cone_bottom_z - p.z_bottom) +
                      ngon_frustum(n, rb, rn, zc - p.cone_bottom_z) + ngon_area(n, rn) * (p.z_top - zc);
  CHECK(icedem::geometry::signed_volume(m) > 0.0);  // outward orientation
  CHECK(rel_err(icedem::geometry::signed_volume(m), want) < 1e-12);

  // Extent: widest at the cone bottom (a ring vertex lies on the x axis), caps at z_bottom, z_top.
  const auto box = icedem::geometry::bounding_box(m);
  CHECK(std::abs(box.hi.x - rb) < 1e-12);
  CHECK(std::abs(box.lo.z - p.z_bottom) < 1e-12);
  CHECK(std::abs(box.hi.z - p.z_top) < 1e-12);

  // The face passes through D/2 at the waterline: interpolate between the k = 0 vertices of the
  // rings at the cone bottom and top (rings 3 and 4, vertex 1 + 2n and 1 + 3n).
  const auto& lo_v = m.vertices[1 + 2 * n];
  const auto& hi_v = m.vertices[1 + 3 * n];
  CHECK(std::abs(lo_v.x - rb) < 1e-12);
  CHECK(std::abs(hi_v.x - rn) < 1e-12);
  const double r_wl = lo_v.x + (hi_v.x - lo_v.x) * (p.waterline_z - lo_v.z) / (hi_v.z - lo_v.z);
  CHECK(std::abs(r_wl - 0.5 * p.waterline_diameter) < 1e-12);

  // Cone facets face up and out: each planar trapezoid's chord midpoints sit at r cos(pi/n), so
  // its slope is atan(tan(alpha) / cos(pi/n)) and its normal's z component the cosine of that.
  const double facet_slope = std::atan(std::tan(p.cone_angle) / std::cos(pi / n));
  int cone_facets = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto c = tri_centroid(m, t);
    const auto nrm = icedem::geometry::triangle_normal(m, t);
    // Every facet of a convex-per-band solid of revolution faces away from the axis or along z.
    CHECK(nrm.x * c.x + nrm.y * c.y >= -1e-12);
    if (c.z > p.cone_bottom_z + 1e-9 && c.z < zc - 1e-9) {
      ++cone_facets;
      CHECK(std::abs(nrm.z - std::cos(facet_slope)) < 1e-12);
    }
  }
  CHECK(cone_facets == 2 * n);
}

TEST_CASE("ice_cone with a pile as wide as the cone bottom merges the rings and stays closed") {
  icedem::geometry::IceConeParams p{};
  p.n_segments = 16;
  p.pile_diameter = p.cone_bottom_diameter();
  const auto m = icedem::geometry::ice_cone(p);
  CHECK(icedem::geometry::is_closed(m));
  CHECK(m.vertices.size() == std::size_t(2 + 4 * 16));  // the flat underside vanished
  const double rb = 0.5 * p.cone_bottom_diameter(), zc = p.cone_top_z();
  const double want = ngon_area(16, rb) * (p.cone_bottom_z - p.z_bottom) +
                      ngon_frustum(16, rb, 1.0, zc - p.cone_bottom_z) + ngon_area(16, 1.0) * (p.z_top - zc);
  CHECK(rel_err(icedem::geometry::signed_volume(m), want) < 1e-12);
}

TEST_CASE("box_walls face inward; the lidded box is closed with minus its volume") {
  const V3 lo{-1.0, -2.0, 0.0}, hi{3.0, 2.0, 5.0};
  const V3 mid = (lo + hi) * 0.5;
  const auto open = icedem::geometry::box_walls(lo, hi, false);
  CHECK(open.triangles.size() == 10);  // 5 faces x 2
  CHECK_FALSE(icedem::geometry::is_closed(open));
  for (std::size_t t = 0; t < open.triangles.size(); ++t) {
    const auto nrm = icedem::geometry::triangle_normal(open, t);
    // Inward: the normal points from the face toward the box centre, and is axis-aligned unit.
    CHECK(icedem::math::dot(nrm, mid - tri_centroid(open, t)) > 0.0);
    CHECK(std::abs(std::abs(nrm.x) + std::abs(nrm.y) + std::abs(nrm.z) - 1.0) < 1e-15);
    CHECK(nrm.z > -0.5);  // no lid: nothing faces down
  }
  const auto closed = icedem::geometry::box_walls(lo, hi, true);
  CHECK(closed.triangles.size() == 12);
  CHECK(icedem::geometry::is_closed(closed));
  // Inward orientation makes the divergence-theorem volume negative: -(4 * 4 * 5) m^3.
  CHECK(std::abs(icedem::geometry::signed_volume(closed) + 80.0) < 1e-12);
}

TEST_CASE("rectangle_plane faces its normal, spans size_u x size_v, and v is up on walls") {
  const V3 c{1.0, 2.0, 3.0};
  const auto m = icedem::geometry::rectangle_plane(c, {-2.0, 0.0, 0.0}, 4.0, 1.5);
  REQUIRE(m.triangles.size() == 2);
  double area = 0.0;
  for (std::size_t t = 0; t < 2; ++t) {
    const auto nrm = icedem::geometry::triangle_normal(m, t);
    CHECK(std::abs(nrm.x + 1.0) < 1e-15);  // the given normal, normalized
    const auto& tri = m.triangles[t];
    area += 0.5 * icedem::math::norm(icedem::math::cross(m.vertices[tri[1]] - m.vertices[tri[0]],
                                                         m.vertices[tri[2]] - m.vertices[tri[0]]));
  }
  CHECK(std::abs(area - 6.0) < 1e-12);  // 4 m x 1.5 m
  const auto box = icedem::geometry::bounding_box(m);
  CHECK(std::abs(box.hi.z - box.lo.z - 1.5) < 1e-12);  // a vertical wall: v (size_v) is vertical
  CHECK(std::abs(box.hi.y - box.lo.y - 4.0) < 1e-12);
  CHECK(std::abs(icedem::math::norm(box.center() - c)) < 1e-12);
  // Horizontal plane facing up (a sea floor under the elements): u = e_x, normal +z.
  const auto floor = icedem::geometry::rectangle_plane({}, {0.0, 0.0, 1.0}, 2.0, 3.0);
  CHECK(std::abs(icedem::geometry::triangle_normal(floor, 0).z - 1.0) < 1e-15);
  CHECK(std::abs(icedem::geometry::bounding_box(floor).hi.x - 1.0) < 1e-15);
}

TEST_CASE("mesh tools: transforms keep the volume, append adds it, open edges are reported") {
  auto m = icedem::geometry::vertical_pile({1.0, 0.0, 2.0, 12});
  const double v0 = icedem::geometry::signed_volume(m);
  icedem::geometry::translate(m, {100.0, -50.0, 7.0});
  icedem::geometry::rotate_z(m, 0.3);
  // Rigid motions keep the volume to round-off; the centroid follows the rotated offset.
  CHECK(rel_err(icedem::geometry::signed_volume(m), v0) < 1e-12);
  const auto c = icedem::geometry::centroid(m);
  CHECK(std::abs(c.x - (100.0 * std::cos(0.3) + 50.0 * std::sin(0.3))) < 1e-9);
  CHECK(std::abs(c.y - (100.0 * std::sin(0.3) - 50.0 * std::cos(0.3))) < 1e-9);
  CHECK(std::abs(c.z - 8.0) < 1e-12);

  auto two = icedem::geometry::vertical_pile({1.0, 0.0, 2.0, 12});
  icedem::geometry::append(two, icedem::geometry::vertical_pile({1.0, 5.0, 7.0, 12}));
  CHECK(icedem::geometry::is_closed(two));  // two disjoint closed piles
  CHECK(rel_err(icedem::geometry::signed_volume(two), 2.0 * v0) < 1e-12);

  // Flipping one triangle makes its 3 edges run the same way as their neighbours' edges.
  auto bad = icedem::geometry::vertical_pile({1.0, 0.0, 2.0, 12});
  std::swap(bad.triangles[0][1], bad.triangles[0][2]);
  CHECK_FALSE(icedem::geometry::is_closed(bad));
  std::string msg;
  try {
    icedem::geometry::require_closed(bad, "pile wall");
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  CHECK(msg.find("pile wall") != std::string::npos);
  CHECK(msg.find("3 of ") != std::string::npos);        // 3 mis-oriented edges
  CHECK(msg.find("(0, 0, 0) m") != std::string::npos);  // the bottom pole is on one of them
  CHECK(msg.find("expected 1 and 1") != std::string::npos);

  // Removing a triangle leaves 3 boundary edges.
  auto holed = icedem::geometry::vertical_pile({1.0, 0.0, 2.0, 12});
  holed.triangles.pop_back();
  CHECK_FALSE(icedem::geometry::is_closed(holed));
  CHECK_THROWS_WITH_AS(icedem::geometry::require_closed(holed, "cone wall"), doctest::Contains("3 of "),
                       std::runtime_error);
  CHECK_FALSE(icedem::geometry::is_closed(TriangleMesh{}));  // no triangles: no solid
}

TEST_CASE("generator parameters out of range are refused with the parameter's name") {
  using icedem::geometry::IceConeParams;
  const auto cone_error = [](auto edit) {
    IceConeParams p{};
    edit(p);
    return invalid_argument_of([&] { (void)icedem::geometry::ice_cone(p); });
  };
  // Each message names the parameter and states the allowed range.
  CHECK(cone_error([](IceConeParams& p) { p.cone_angle = 0.0; }).find("cone_angle") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.cone_angle = 0.5 * pi; }).find("(0, pi/2)") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.waterline_diameter = -1.0; }).find("waterline_diameter") !=
        std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.neck_diameter = 3.2; }).find("neck_diameter") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.pile_diameter = 5.0; }).find("pile_diameter") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.pile_diameter = 0.0; }).find("> 0") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.cone_bottom_z = 0.1; }).find("cone_bottom_z") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.z_bottom = -1.5; }).find("z_bottom") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.z_top = 1.0; }).find("cone_top_z()") != std::string::npos);
  CHECK(cone_error([](IceConeParams& p) { p.n_segments = 2; }).find("n_segments") != std::string::npos);
  CHECK(cone_error([](IceConeParams&) {}).empty());  // the defaults are valid

  CHECK_THROWS_WITH_AS((void)icedem::geometry::vertical_pile({1.0, 2.0, 2.0, 12}),
                       doctest::Contains("PileParams.z_top"), std::invalid_argument);
  CHECK_THROWS_WITH_AS((void)icedem::geometry::vertical_pile({-1.0, 0.0, 2.0, 12}),
                       doctest::Contains("PileParams.diameter"), std::invalid_argument);
  CHECK_THROWS_WITH_AS((void)icedem::geometry::box_walls({0.0, 0.0, 0.0}, {1.0, -1.0, 1.0}, false),
                       doctest::Contains("hi.y"), std::invalid_argument);
  CHECK_THROWS_WITH_AS((void)icedem::geometry::rectangle_plane({}, {}, 1.0, 1.0), doctest::Contains("normal"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS((void)icedem::geometry::rectangle_plane({}, {0.0, 0.0, 1.0}, 0.0, 1.0),
                       doctest::Contains("size_u"), std::invalid_argument);
}

TEST_CASE("hcp_packing: a side of exactly n diameters holds n spheres at any scale") {
  // Reference: the HCP lattice itself (in-plane spacing 2r, rows sqrt(3) r apart, layers
  // 2 r sqrt(2/3) apart). A box of 10 diameters x (1 + 4 sqrt(3)/2) diameters x one diameter
  // holds one layer of 5 rows; rows alternate 10 and 9 spheres (odd rows are shifted by r).
  // The scales span 1e-4 m (lab specimens) to 1e3 m, where an absolute fit allowance fails.
  for (const double r : {1e-4, 0.02, 0.35, 1e3}) {
    const double width = 2 * r + 4 * std::sqrt(3.0) * r;
    const auto x = icedem::scenarios::hcp_packing({20 * r, width, 2 * r, r});
    CHECK_MESSAGE(x.size() == 3 * 10 + 2 * 9, "r = " << r);
    CHECK(icedem::scenarios::hcp_layers(2 * r + 2 * r * std::sqrt(2.0 / 3.0), r) == 2);
  }
}
