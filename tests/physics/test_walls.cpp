// SPDX-License-Identifier: MIT
// Sphere-wall contacts: one contact across triangle edges and vertices, two in a concave corner,
// and the load a moving wall reports (Newton's third law, moment about the pivot).
#include "support/doctest_config.hpp"

#include "icedem/geometry/hull.hpp"
#include "icedem/icedem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

namespace {

using T = double;
using V3 = icedem::math::Vec3<T>;
using P = icedem::Policies<icedem::shapes::Sphere<T>, icedem::contact::HertzMindlin<T>, icedem::bonds::NoBond<T>,
                           icedem::integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;
using icedem::geometry::TriangleMesh;
constexpr T pi = 3.14159265358979323846;
constexpr T radius = 0.05;            // m
constexpr T overlap = 0.01 * radius;  // m, prescribed indentation into the floor z = 0
constexpr T dt = 5e-5;                // s, below the Rayleigh step of a 5 cm ice sphere

T norm(const V3& a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

/// Hertz force of a sphere of radius r pressed d into a flat rigid-elastic wall of the same
/// material at rest: Fn = 4/3 E* sqrt(r) d^(3/2), N (Johnson 1985, Contact Mechanics, eq. 4.22;
/// effective radius r, the wall's curvature being zero).
T hertz_on_plane(T r, T d) {
  const auto ice = icedem::contact::sea_ice();
  const T e_star = icedem::contact::effective_modulus(ice, ice);
  return 4.0 / 3.0 * e_star * std::sqrt(r) * d * std::sqrt(d);
}

/// Square cells of side `cell` covering [x0, x0 + nx cell] x [y0, y0 + ny cell] on z = 0, each
/// split into two counter-clockwise (+z) triangles. With the same diagonal in every cell an
/// interior vertex is shared by 6 triangles; with alternating diagonals by 4 or 8.
TriangleMesh grid_floor(int nx, int ny, T cell, T x0, T y0, bool alternate) {
  TriangleMesh m{alternate ? "grid-alternating" : "grid", {}, {}};
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.vertices.push_back({x0 + i * cell, y0 + j * cell, 0.0});
  auto id = [&](int i, int j) { return static_cast<icedem::Index>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const auto a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (alternate && (i + j) % 2 == 1) {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      } else {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      }
    }
  return m;
}

/// Regular hexagon of circumradius R on z = 0 as a fan of 6 triangles around the origin: the
/// centre vertex is shared by all 6, every spoke by 2.
TriangleMesh hexagon_fan(T R) {
  TriangleMesh m{"hexagon", {{0, 0, 0}}, {}};
  for (int k = 0; k < 6; ++k) m.vertices.push_back({R * std::cos(k * pi / 3), R * std::sin(k * pi / 3), 0.0});
  for (icedem::Index k = 0; k < 6; ++k) m.triangles.push_back({0, 1 + k, 1 + (k + 1) % 6});
  return m;
}

/// One triangle much larger than the path: the single-plane reference with no edge in reach.
TriangleMesh single_triangle() { return {"plane", {{-10, -10, 0}, {10, -10, 0}, {0, 10, 0}}, {{0, 1, 2}}}; }

icedem::Settings<T> dry(bool with_gravity, T step = dt) {
  icedem::Settings<T> s;
  s.dt = step;
  s.gravity = with_gravity ? V3{0, 0, -9.81} : V3{};
  return s;
}

/// Force of the floor on one sphere held at rest at (x, y, r - overlap), N.
V3 resting_force(const TriangleMesh& floor, T x, T y) {
  icedem::Simulation<P> sim(dry(false));
  const auto ice = sim.add_material(icedem::contact::sea_ice());
  sim.add_element({x, y, radius - overlap}, radius, ice);
  sim.prescribe(0, true, true);
  sim.add_wall(floor, ice);
  sim.initialize();
  sim.step();
  return sim.force(0);
}

/// Forces of the floor on spheres held at rest at (p.x, p.y, r - overlap), N; the points must lie
/// more than 2 r apart so that the spheres do not touch each other.
std::vector<V3> resting_forces(const TriangleMesh& floor, const std::vector<V3>& points) {
  icedem::Simulation<P> sim(dry(false));
  const auto ice = sim.add_material(icedem::contact::sea_ice());
  for (const V3& p : points) {
    const auto i = sim.add_element({p.x, p.y, radius - overlap}, radius, ice);
    sim.prescribe(i, true, true);
  }
  sim.add_wall(floor, ice);
  sim.initialize();
  sim.step();
  std::vector<V3> f(points.size());
  for (icedem::Index i = 0; i < points.size(); ++i) f[i] = sim.force(i);
  return f;
}

/// Uniform deviate in [0, 1) from a counter (splitmix64): the same points on every platform.
T uniform(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<T>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

/// Largest relative deviation of the floor's normal load from `reference` while a sphere held
/// at depth `overlap` slides (or rolls) at velocity v from (x, y); steps of the whole path.
T worst_normal_jump(const TriangleMesh& floor, T x, T y, const V3& v, bool rolling, int steps, T reference) {
  // Gravity presses, but the prescribed motion holds the depth; the step only sets the sampling
  // of the path (1e-4 m at 1 m/s).
  icedem::Simulation<P> sim(dry(true, 1e-4));
  const auto ice = sim.add_material(icedem::contact::sea_ice());
  const V3 spin = rolling ? V3{-v.y / radius, v.x / radius, 0} : V3{};  // no slip at the contact point
  sim.add_element({x, y, radius - overlap}, radius, ice, v, spin);
  sim.prescribe(0, true, true);
  sim.add_wall(floor, ice);
  sim.initialize();
  T worst = 0;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    const T fn = -sim.wall_load(0).force.z;
    worst = std::max(worst, std::abs(fn - reference) / reference);
  }
  return worst;
}

}  // namespace

TEST_CASE("a sphere held on a flat mesh feels one contact at every edge and vertex") {
  const T fn = hertz_on_plane(radius, overlap);
  // Offsets from an edge or vertex, m: exactly on it, round-off, around the engine's 1e-6 r
  // merging distance, and up to 1 % of r either side.
  std::vector<T> offsets{0.0};
  for (T s : {1e-12, 1e-9, 1e-7, 5e-7, 1e-6, 2e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 1e-2}) {
    offsets.push_back(s * radius);
    offsets.push_back(-s * radius);
  }
  struct Site {
    std::string what;
    V3 base, dir;  // the sphere sits at base + offset * dir
  };
  const T cell = 0.05;
  const std::vector<Site> grid_sites{
      {"6-triangle vertex, along x", {0, 0, 0}, {1, 0, 0}},
      {"6-triangle vertex, along the diagonal", {0, 0, 0}, {std::sqrt(0.5), std::sqrt(0.5), 0}},
      {"6-triangle vertex, across the diagonal", {0, 0, 0}, {std::sqrt(0.5), -std::sqrt(0.5), 0}},
      {"vertex at (cell, 0), along x", {cell, 0, 0}, {1, 0, 0}},
      {"vertex at (cell, 0), oblique", {cell, 0, 0}, {0.6, 0.8, 0}},
      {"edge along x", {0.3 * cell, 0, 0}, {0, 1, 0}},
      {"edge along y", {0, 0.6 * cell, 0}, {1, 0, 0}},
      {"diagonal edge", {0.4 * cell, 0.4 * cell, 0}, {std::sqrt(0.5), -std::sqrt(0.5), 0}},
  };
  const TriangleMesh grid = grid_floor(8, 8, cell, -4 * cell, -4 * cell, false);
  const TriangleMesh alternating = grid_floor(8, 8, cell, -4 * cell, -4 * cell, true);
  const TriangleMesh hexagon = hexagon_fan(0.2);
  const std::vector<Site> hexagon_sites{
      {"hexagon centre, along a spoke", {0, 0, 0}, {1, 0, 0}},
      {"hexagon centre, across a spoke", {0, 0, 0}, {0, 1, 0}},
      {"hexagon spoke at 60 deg", {0.05, 0.05 * std::sqrt(3.0), 0}, {-std::sqrt(0.75), 0.5, 0}},
  };
  struct Mesh {
    const TriangleMesh* mesh;
    const std::vector<Site>* sites;
  };
  for (const Mesh m : {Mesh{&grid, &grid_sites}, Mesh{&alternating, &grid_sites}, Mesh{&hexagon, &hexagon_sites}}) {
    for (const Site& site : *m.sites)
      for (T s : offsets) {
        const V3 p = site.base + site.dir * s;
        const V3 f = resting_force(*m.mesh, p.x, p.y);
        CAPTURE(m.mesh->name);
        CAPTURE(site.what);
        CAPTURE(s / radius);
        CHECK(std::abs(f.z - fn) <= 1e-9 * fn);
        // Points closer than 1e-6 r count as one (engine/wall_pass.hpp, shadowed), so the normal may
        // tilt by up to about 1e-6 r / (r - overlap): a lateral force of 1e-6 Fn at most.
        CHECK(std::abs(f.x) <= 1e-5 * fn);
        CHECK(std::abs(f.y) <= 1e-5 * fn);
      }
  }
}

TEST_CASE("spheres held at random points near the edges and vertices of a mesh feel one contact each") {
  const T fn = hertz_on_plane(radius, overlap);
  const T cell = 0.05;
  const int n = 20;  // n x n spheres, one per 3 x 3 cells (0.15 m apart, more than 2 r)
  for (bool alternate : {false, true}) {
    CAPTURE(alternate);
    const TriangleMesh floor = grid_floor(3 * n, 3 * n, cell, 0.0, 0.0, alternate);
    std::uint64_t seed = alternate ? 2 : 1;
    std::vector<V3> points;
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        // Near the vertex (3a + 1, 3b + 1) or the middle of one of its x, y or diagonal edges,
        // at a distance from 1e-13 r to 3 % of r (log-uniform) in a random direction.
        const int kind = static_cast<int>(4 * uniform(seed));
        const T half = kind == 0 ? 0.0 : 0.5 * cell;
        const V3 along = kind == 1 ? V3{1, 0, 0} : kind == 2 ? V3{0, 1, 0} : V3{1, 1, 0};
        const T dist = radius * std::pow(10.0, -13.0 + 11.5 * uniform(seed));
        const T angle = 2 * pi * uniform(seed);
        points.push_back(V3{(3 * a + 1) * cell, (3 * b + 1) * cell, 0} + along * half +
                         V3{std::cos(angle), std::sin(angle), 0} * dist);
      }
    const auto forces = resting_forces(floor, points);
    int bad = 0;
    T worst = 0;
    for (std::size_t k = 0; k < forces.size(); ++k) {
      const T dev = std::abs(forces[k].z - fn) / fn;
      worst = std::max(worst, dev);
      if (dev > 1e-9) ++bad;
    }
    MESSAGE(std::string(alternate ? "alternating grid" : "grid")
            << ": " << bad << " of " << forces.size() << " spheres off the single-plane force; largest "
            << "deviation " << worst);
    CHECK(bad == 0);
  }
}

TEST_CASE("a sphere sliding or rolling across a mesh of many triangles feels no normal force jump") {
  const T fn = hertz_on_plane(radius, overlap);
  const int steps = 2000;  // 0.2 s
  // The single-plane value: the same path on one large triangle.
  const T plane_dev = worst_normal_jump(single_triangle(), -0.1, -0.05, {1.0, 0.4, 0}, false, steps, fn);
  MESSAGE("single triangle: largest |Fn - Hertz| / Hertz = " << plane_dev);
  CHECK(plane_dev < 1e-12);

  const T cell = 0.05;
  const TriangleMesh grid = grid_floor(12, 12, cell, -6 * cell, -6 * cell, false);
  const TriangleMesh alternating = grid_floor(12, 12, cell, -6 * cell, -6 * cell, true);
  const TriangleMesh hexagon = hexagon_fan(0.3);
  struct Path {
    std::string what;
    const TriangleMesh* mesh;
    V3 start, velocity;
  };
  const std::vector<Path> paths{
      // oblique: crosses x, y and diagonal edges and passes near vertices
      {"grid, oblique", &grid, {-0.1, -0.05, 0}, {1.0, 0.4, 0}},
      {"alternating grid, oblique", &alternating, {-0.1, -0.05, 0}, {1.0, 0.4, 0}},
      // exactly along a row of edges (y stays 0) through 6-triangle vertices
      {"grid, along an edge line", &grid, {-0.1, 0, 0}, {1.0, 0, 0}},
      // exactly along the diagonals (x = y) through the vertices
      {"grid, along the diagonal", &grid, {-0.1, -0.1, 0}, {0.7, 0.7, 0}},
      {"alternating grid, along the diagonal", &alternating, {-0.1, -0.1, 0}, {0.7, 0.7, 0}},
      // across the 6-triangle vertex of the hexagon, along a spoke and between spokes
      {"hexagon, along a spoke", &hexagon, {-0.1, 0, 0}, {1.0, 0, 0}},
      {"hexagon, between spokes", &hexagon, {0, -0.1, 0}, {0, 1.0, 0}},
      {"hexagon, oblique", &hexagon, {-0.1, -0.03, 0}, {1.0, 0.3, 0}},
  };
  for (const Path& path : paths)
    for (bool rolling : {false, true}) {
      CAPTURE(path.what);
      CAPTURE(rolling);
      const T dev = worst_normal_jump(*path.mesh, path.start.x, path.start.y, path.velocity, rolling, steps, fn);
      MESSAGE(path.what << (rolling ? ", rolling" : ", sliding") << ": largest |Fn - Fn_plane| / Fn_plane = " << dev);
      CHECK(dev <= 1e-9);
    }
}

TEST_CASE("a sphere in a concave corner feels two contacts, one per face") {
  const T fn = hertz_on_plane(radius, overlap);
  const T c = radius - overlap;  // centre distance from both the floor z = 0 and the wall x = 0
  // Floor z = 0 (x >= 0, normal +z) and wall x = 0 (z >= 0, normal +x) sharing the corner edge.
  const TriangleMesh floor{"floor", {{0, -1, 0}, {1, -1, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}};
  const TriangleMesh wall{"wall", {{0, -1, 0}, {0, 1, 0}, {0, 1, 1}, {0, -1, 1}}, {{0, 1, 2}, {0, 2, 3}}};
  TriangleMesh corner{"corner", floor.vertices, floor.triangles};
  corner.vertices.push_back({0, 1, 1});
  corner.vertices.push_back({0, -1, 1});
  corner.triangles.push_back({0, 3, 4});
  corner.triangles.push_back({0, 4, 5});

  SUBCASE("two walls") {
    icedem::Simulation<P> sim(dry(false));
    const auto ice = sim.add_material(icedem::contact::sea_ice());
    sim.add_element({c, 0.1, c}, radius, ice);
    sim.prescribe(0, true, true);
    sim.add_wall(floor, ice);
    sim.add_wall(wall, ice);
    sim.initialize();
    sim.step();
    const V3 f = sim.force(0);
    CHECK(std::abs(f.x - fn) <= 1e-9 * fn);
    CHECK(std::abs(f.z - fn) <= 1e-9 * fn);
    CHECK(std::abs(f.y) <= 1e-9 * fn);
    CHECK(std::abs(sim.wall_load(0).force.z + fn) <= 1e-9 * fn);
    CHECK(std::abs(sim.wall_load(1).force.x + fn) <= 1e-9 * fn);
  }
  SUBCASE("one mesh folded along the corner edge") {
    // Above the floor's diagonal and at its shared corner vertex row: edges of both faces in reach.
    for (T y : {0.1, 0.0, -1.0 + c}) {
      CAPTURE(y);
      icedem::Simulation<P> one(dry(false));
      const auto m = one.add_material(icedem::contact::sea_ice());
      one.add_element({c, y, c}, radius, m);
      one.prescribe(0, true, true);
      one.add_wall(corner, m);
      one.initialize();
      one.step();
      const V3 f = one.force(0);
      CHECK(std::abs(f.x - fn) <= 1e-9 * fn);
      CHECK(std::abs(f.z - fn) <= 1e-9 * fn);
      CHECK(std::abs(f.y) <= 1e-9 * fn);
      const auto load = one.wall_load(0);
      CHECK(std::abs(load.force.x + fn) <= 1e-9 * fn);
      CHECK(std::abs(load.force.z + fn) <= 1e-9 * fn);
    }
  }
}

TEST_CASE("a moving wall's load is minus the contact force on the sphere, its moment r x F about the pivot") {
  // A vertical paddle, initially the plane x = 0 (normal +x), hits a sphere at rest that slides
  // along it at 0.2 m/s in y, so the load has normal and friction parts. The pivot lies off the
  // contact line, so that every moment component is non-zero.
  const TriangleMesh paddle{"paddle", {{0, -1, -1}, {0, 1, -1}, {0, 1, 1}, {0, -1, 1}}, {{0, 1, 2}, {0, 2, 3}}};
  const V3 pivot{-0.3, -0.5, -0.4};
  struct Case {
    std::string what;
    icedem::WallMotion<T> motion;
    T speed;  // of the paddle point that hits the sphere, m/s
  };
  // Translation at 0.5 m/s; rotation about the pivot's z axis, whose paddle point at y = 0.1
  // (0.6 m from the axis) moves at 0.6 m/s in +x.
  for (const Case& c :
       {Case{"translating", {{0.5, 0, 0}, {}, pivot}, 0.5}, Case{"rotating", {{}, {0, 0, -1.0}, pivot}, 0.6}}) {
    CAPTURE(c.what);
    icedem::Simulation<P> sim(dry(false));
    const auto ice = sim.add_material(icedem::contact::sea_ice());
    sim.add_element({radius + 1e-3, 0.1, 0.05}, radius, ice, {0, 0.2, 0});
    const unsigned w = sim.add_wall(paddle, ice, c.motion);
    sim.initialize();
    int contact_steps = 0;
    T worst_force = 0, worst_moment = 0;
    for (int k = 0; k < 4000; ++k) {  // 0.2 s: contact, push, separation
      sim.step();
      const auto load = sim.wall_load(w);
      const V3 f = sim.force(0);
      if (norm(f) == 0.0) continue;
      ++contact_steps;
      // Newton's third law: the only force on the sphere is the wall's.
      worst_force = std::max(worst_force, norm(load.force + f) / norm(f));
      // Moment about the pivot, which travels with the wall, of the load applied at the contact
      // point: the foot of the perpendicular from the centre to the paddle's current plane.
      const auto tri = sim.wall_triangles(w)[0];
      V3 n = icedem::math::cross(tri.b - tri.a, tri.c - tri.a);
      n = n / norm(n);
      const V3 x = sim.position(0);
      const V3 foot = x - n * icedem::math::dot(x - tri.a, n);
      const V3 arm = foot - c.motion.pivot_at(sim.time());
      const V3 expected = icedem::math::cross(arm, load.force);
      worst_moment = std::max(worst_moment, norm(load.moment - expected) / (norm(arm) * norm(load.force)));
    }
    MESSAGE(c.what << ": contact steps " << contact_steps << ", |F_wall + F_sphere| / |F| <= " << worst_force
                   << ", |M - r x F| / (|r| |F|) <= " << worst_moment << ", v = (" << sim.velocity(0).x << ", "
                   << sim.velocity(0).y << ", " << sim.velocity(0).z << ")");
    CHECK(contact_steps > 10);
    CHECK(worst_force <= 1e-14);
    CHECK(worst_moment <= 1e-12);
    // Pushed away at (1 + e) times the paddle speed (restitution e = 0.3 of ice on ice, the
    // wall's mass infinite), then out of contact.
    CHECK(std::abs(sim.velocity(0).x - 1.3 * c.speed) < 0.01 * 1.3 * c.speed);
    CHECK(norm(sim.wall_load(w).force) == 0.0);
  }
}

TEST_CASE("a wall ramped from rest travels v t^2 / (2 tau), then v (t - tau / 2); its velocity is the derivative") {
  // Kinematics of the ramp (WallMotion): speed factor t / tau during the ramp, 1 after it, for
  // both translation and rotation about the travelling pivot.
  const T tau = 0.5;
  const icedem::WallMotion<T> m{
      .velocity = {2, 0, 0}, .angular_velocity = {0, 0, 1}, .pivot = {1, 0, 0}, .ramp_time = tau};
  CHECK(m.pivot_at(0.2).x == doctest::Approx(1 + 2 * 0.2 * 0.2 / (2 * tau)).epsilon(1e-15).scale(0));
  CHECK(m.pivot_at(tau).x == doctest::Approx(1 + 2 * tau / 2).epsilon(1e-15).scale(0));
  CHECK(m.pivot_at(2.0).x == doctest::Approx(1 + 2 * (2.0 - tau / 2)).epsilon(1e-15).scale(0));
  CHECK(m.angular_velocity_at(0.25).z == doctest::Approx(0.5).epsilon(1e-15).scale(0));
  // velocity_at is d/dt place (central differences, error O(h^2) = 1e-10 here), before and after
  // the end of the ramp; the speed is continuous across it (the acceleration is not).
  const V3 p0{1.3, 0.4, -0.2};
  const T h = 1e-5;
  for (const T t : {0.1, 0.3, 0.9}) {
    const V3 fd = (m.place(p0, t + h) - m.place(p0, t - h)) / (2 * h);
    const V3 v = m.velocity_at(m.place(p0, t), t);
    CHECK(norm(fd - v) < 1e-8);
  }
  CHECK(norm(m.velocity_at(p0, tau * (1 - 1e-12)) - m.velocity_at(p0, tau)) < 1e-10);
  // Without a ramp: the motion of before, p = pivot + v t + R(w t)(p0 - pivot), to the bit.
  icedem::WallMotion<T> at_once = m;
  at_once.ramp_time = 0;
  const T t = 0.7;
  const V3 expected = m.pivot + m.velocity * t + icedem::math::rotate(p0 - m.pivot, m.angular_velocity * t);
  CHECK(at_once.place(p0, t).x == expected.x);
  CHECK(at_once.place(p0, t).y == expected.y);
}

TEST_CASE("a wall's triangle grid gives the candidate rows of a scan of all its triangles, in the same order") {
  // WallScan with each wall's grid (engine/wall_grid.hpp) against the same scan with the grid
  // switched off, for random points and reaches about a model ship hull of 13k triangles and a
  // cone, both moving, turning and ramping: the rows must agree in content and order.
  using icedem::detail::WallScan;
  namespace geo = icedem::geometry;
  std::vector<TriangleMesh> meshes{geo::ship_hull(geo::HullParams::model()), geo::ice_cone({.waterline_diameter = 0.5,
                                                                                            .cone_bottom_z = -0.3,
                                                                                            .neck_diameter = 0.25,
                                                                                            .pile_diameter = 0.2,
                                                                                            .z_bottom = -1,
                                                                                            .z_top = 1,
                                                                                            .n_segments = 96})};
  std::vector<icedem::Triangle<T>> reference;
  std::vector<unsigned> first{0};
  for (const auto& m : meshes) {
    for (const auto& t : m.triangles) {
      const auto& a = m.vertices[t[0]];
      const auto& b = m.vertices[t[1]];
      const auto& c = m.vertices[t[2]];
      reference.push_back({{a.x, a.y, a.z}, {b.x, b.y, b.z}, {c.x, c.y, c.z}});
    }
    first.push_back(static_cast<unsigned>(reference.size()));
  }
  const std::vector<icedem::WallMotion<T>> motion{
      {.velocity = {1.5, 0, 0}, .angular_velocity = {0.02, 0.05, 0.3}, .pivot = {0.2, 0, 0}, .ramp_time = 0.5},
      {.velocity = {0, 0.3, 0}, .angular_velocity = {0, 0, 0.7}, .pivot = {0, 0, 0}}};
  const T time = 0.37, skin = 0.004, r_max = 0.02;
  std::vector<unsigned> wall_of;
  for (unsigned w = 0; w < 2; ++w)
    for (unsigned k = first[w]; k < first[w + 1]; ++k) wall_of.push_back(w);
  std::vector<icedem::Triangle<T>> current(reference.size());
  for (std::size_t k = 0; k < reference.size(); ++k) {
    const auto& m = motion[wall_of[k]];
    current[k] = {m.place(reference[k].a, time), m.place(reference[k].b, time), m.place(reference[k].c, time)};
  }
  std::vector<V3> box_lo(2, V3{1e9, 1e9, 1e9}), box_hi(2, V3{-1e9, -1e9, -1e9});
  for (std::size_t k = 0; k < current.size(); ++k)
    for (const V3& p : {current[k].a, current[k].b, current[k].c}) {
      V3& lo = box_lo[wall_of[k]];
      V3& hi = box_hi[wall_of[k]];
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
  const auto grids = icedem::detail::build_wall_grids(reference, first, r_max + skin);
  REQUIRE(grids.info[0].dims[0] > 0);  // both walls have a grid: 13k and ~1k triangles
  REQUIRE(grids.info[1].dims[0] > 0);
  std::vector<icedem::detail::WallGridInfo<T>> none(2);  // dims 0: scan every triangle
  // Points near the triangles (a random vertex plus up to 2 reaches in each axis), radii up to
  // r_max and, for one point in ten, up to 3 r_max: beyond the grid's reach, the whole scan.
  const std::size_t n = 20000;
  std::vector<V3> x(n);
  std::vector<T> radius(n);
  std::vector<unsigned char> flags(n, 0);
  std::uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return T(state >> 11) * T(1.0 / 9007199254740992.0);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = current[static_cast<std::size_t>(uniform() * T(current.size())) % current.size()];
    radius[i] = r_max * (i % 10 == 0 ? 3 * uniform() : uniform());
    const T spread = 2 * (r_max + skin);
    x[i] = t.a + V3{spread * (2 * uniform() - 1), spread * (2 * uniform() - 1), spread * (2 * uniform() - 1)};
  }
  auto scan = [&](const icedem::detail::WallGridInfo<T>* grid) {
    return WallScan<T>{.x = x.data(),
                       .radius = radius.data(),
                       .flags = flags.data(),
                       .triangles = current.data(),
                       .wall_begin = first.data(),
                       .box_lo = box_lo.data(),
                       .box_hi = box_hi.data(),
                       .motion = motion.data(),
                       .grid = grid,
                       .cell_begin = grids.cell_begin.data(),
                       .cell_triangles = grids.cell_triangles.data(),
                       .n_walls = 2,
                       .skin = skin,
                       .time = time};
  };
  const auto with_grid = scan(grids.info.data()), whole = scan(none.data());
  std::size_t rows = 0, differing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<unsigned> a, b;
    with_grid(static_cast<icedem::Index>(i), [&](unsigned k) { a.push_back(k); });
    whole(static_cast<icedem::Index>(i), [&](unsigned k) { b.push_back(k); });
    rows += b.size();
    differing += a != b;
  }
  CHECK(differing == 0);
  CHECK(rows > n);  // most points are within reach of some triangles
}

TEST_CASE("a step places only the triangles near elements, and wall_triangles every one where its motion puts it") {
  // Between rebuilds a step places only the triangles the element-wall rows name; the output
  // places the rest. A paddle turning about a pivot and a far one translating, a sphere beside
  // the first: after 2000 steps every triangle of both is motion.place(reference, t) bit for bit
  // (the placement a step of every triangle made), and the sphere feels the near paddle.
  const TriangleMesh paddle{"paddle", {{0, -1, -1}, {0, 1, -1}, {0, 1, 1}, {0, -1, 1}}, {{0, 1, 2}, {0, 2, 3}}};
  TriangleMesh far = paddle;
  far.name = "far";
  for (auto& v : far.vertices) v.x += 50.0;
  const icedem::WallMotion<T> turning{{}, {0, 0, -0.2}, {-0.3, -0.5, -0.4}}, sliding{{0.3, 0.1, 0}, {}, {}};
  icedem::Simulation<P> sim(dry(false));
  const auto ice = sim.add_material(icedem::contact::sea_ice());
  sim.add_element({radius + 1e-3, 0.1, 0.05}, radius, ice);
  const unsigned near_wall = sim.add_wall(paddle, ice, turning), far_wall = sim.add_wall(far, ice, sliding);
  sim.initialize();
  bool touched = false;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    touched = touched || norm(sim.force(0)) > 0;
  }
  CHECK(touched);
  for (const auto& [w, mesh, motion] : {std::tuple{near_wall, &paddle, turning},
                                        std::tuple{far_wall, static_cast<const TriangleMesh*>(&far), sliding}}) {
    const auto tris = sim.wall_triangles(w);
    REQUIRE(tris.size() == mesh->triangles.size());
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const auto& idx = mesh->triangles[t];
      const V3 a = motion.place(mesh->vertices[idx[0]], sim.time());
      const V3 c = motion.place(mesh->vertices[idx[2]], sim.time());
      CHECK(tris[t].a.x == a.x);
      CHECK(tris[t].a.y == a.y);
      CHECK(tris[t].c.z == c.z);
    }
  }
}
