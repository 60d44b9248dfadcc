// SPDX-License-Identifier: MIT
// Broken ice as dilated polyhedra on the shape seam: cores in a shape table, exact mass
// properties, keyed feature contacts, walls met by the core's features, a face-offset hull in water, and the
// table in the checkpoint's fingerprint by content.
#include "support/doctest_config.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "icedem/geometry/core_table.hpp"
#include "icedem/geometry/generators.hpp"
#include "icedem/icedem.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"
#include "support/rounded_box.hpp"

#if defined(ICEDEM_HAVE_OMP)
#include <omp.h>

#include "icedem/backends/omp.hpp"
#endif

namespace {

using V3 = icedem::math::Vec3<double>;
using Quat = icedem::math::Quat<double>;
using Poly = icedem::shapes::DilatedPolyhedron<double>;
using Box = icedem::testing::RoundedBox<double>;
using Linear = icedem::contact::LinearSpringDashpot<double>;
using icedem::Index;
namespace geo = icedem::geometry;

template <class Shape, class Backend = ICEDEM_TEST_BACKEND>
using Config =
    icedem::Policies<Shape, Linear, icedem::bonds::NoBond<double>, icedem::integrators::RigidBodyVerlet, Backend>;
using PolySim = icedem::Simulation<Config<Poly>>;
using BoxSim = icedem::Simulation<Config<Box>>;

constexpr double rho = 900.0;  // kg/m^3
constexpr double kn = 2e5;     // N/m, each contact point's normal spring (as tests/physics/test_shape_seam.cpp)
constexpr double pi = icedem::math::pi<double>;
constexpr double g = 9.81;  // m/s^2

icedem::contact::Material material(double restitution, double friction) {
  icedem::contact::Material m;
  m.name = "ice";
  m.density = rho;
  m.restitution = restitution;
  m.friction = friction;
  m.linear_stiffness = 2 * kn;  // two in series: kn per point, against a like element or a wall
  return m;
}

/// Bound on velocity Verlet's energy error over an elastic contact, |dE / E| <= (dt / dt_crit)^2
/// (tests/physics/test_shape_seam.cpp verlet_bound: Hairer, Lubich & Wanner 2006, sec. IX.8).
double verlet_bound(double dt_safety) { return dt_safety * dt_safety; }

/// The axis-aligned box core of half extents h (m) centred at c (m), in world coordinates.
geo::ConvexCore box_core(const V3& h, const V3& c = {}) {
  std::vector<V3> p;
  for (int k = 0; k < 8; ++k) p.push_back(c + V3{k & 1 ? h.x : -h.x, k & 2 ? h.y : -h.y, k & 4 ? h.z : -h.z});
  return geo::convex_hull(p);
}

/// A regular hexagonal prism core: circumradius R (m), thickness t (m), centred at c, first
/// vertex at angle `turn` (rad) about z.
geo::ConvexCore hexagon_core(double R, double t, const V3& c = {}, double turn = 0) {
  std::vector<V3> p;
  for (int k = 0; k < 6; ++k)
    for (double z : {-t / 2, t / 2}) {
      const double a = turn + k * pi / 3;
      p.push_back(c + V3{R * std::cos(a), R * std::sin(a), z});
    }
  return geo::convex_hull(p);
}

double kinetic(const icedem::Energies<double>& e) { return e.kinetic_translation + e.kinetic_rotation; }

}  // namespace

TEST_CASE("dilated polyhedron: a framed core's mass properties are exact") {
  // The dilated cube of the broken-ice issue (a = 1 m, r = 0.1 m): the rounded box's closed form
  // (tests/support/rounded_box.hpp, part by part) and the table's (geometry/dilated_mass.hpp,
  // face prisms, edge wedges, vertex sectors) are two derivations of the same integrals.
  Poly::Table table;
  const auto row = table.add(geo::frame_core(box_core({0.5, 0.5, 0.5}), 0.1));
  const auto mp = Poly::mass_properties(table.view(), row, rho);
  const auto box = Box::mass_properties({{0.5, 0.5, 0.5}, 0.1}, rho);
  CHECK(mp.mass == doctest::Approx(box.mass).epsilon(1e-13));
  CHECK(mp.inertia.x == doctest::Approx(box.inertia.x).epsilon(1e-13));
  CHECK(mp.inertia.z == doctest::Approx(box.inertia.z).epsilon(1e-13));
  CHECK(Poly::bounding_radius(table.view(), row) == doctest::Approx(std::sqrt(0.75) + 0.1).epsilon(1e-14));
  // A hexagonal prism (R = 2 m, t = 0.4 m, r = 0.05 m): Steiner's V = V_K + S r + M r^2 + 4/3 pi r^3
  // with A = 3 sqrt(3) / 2 R^2, V_K = A t, S = 2 A + 6 R t, M = 1/2 sum of edge length x exterior
  // angle = 3 pi R + pi t (12 edges of length R at pi / 2, 6 of length t at pi / 3).
  const double R = 2.0, t = 0.4, r = 0.05, A = 1.5 * std::sqrt(3.0) * R * R;
  const auto hex = table.add(geo::frame_core(hexagon_core(R, t), r));
  const double steiner = A * t + (2 * A + 6 * R * t) * r + (3 * pi * R + pi * t) * r * r + 4.0 / 3.0 * pi * r * r * r;
  CHECK(Poly::mass_properties(table.view(), hex, rho).mass == doctest::Approx(rho * steiner).epsilon(1e-13));
  // Its buoyant hull is the prism of circumradius R + r / cos 30 deg and thickness t + 2 r.
  const double Rh = R + r / std::cos(pi / 6);
  CHECK(Poly::buoyancy_scale(table.view(), hex) ==
        doctest::Approx(steiner / (1.5 * std::sqrt(3.0) * Rh * Rh * (t + 2 * r))).epsilon(1e-13));
  // An element placed at the framing's pose reproduces the input vertices.
  const auto framed = geo::frame_core(hexagon_core(R, t, {3, -1, 0.2}, 0.3), r);
  for (std::size_t i = 0; i < framed.core.vertices.size(); ++i) {
    const V3 w = framed.position + icedem::math::rotate(framed.orientation, framed.core.vertices[i]);
    bool found = false;
    for (const V3& p : hexagon_core(R, t, {3, -1, 0.2}, 0.3).vertices)
      found = found || icedem::math::norm(w - p) < 1e-12;
    CHECK(found);
  }
}

namespace {

/// A cube of half side a = 0.05 m dilated by r = 0.01 m, as a polyhedron and as the test
/// rounded box (the seam's model of the same body).
constexpr double cube_a = 0.05, cube_r = 0.01;

/// One body on the floor plane z = 0 (a wall of 2 triangles), its bottom `gap` (m) above contact,
/// dropping at vz (m/s).
template <class Sim>
Sim on_floor(double gap, double vz, double gravity, double restitution, double friction, double dt_safety) {
  icedem::Settings<double> s;
  s.gravity = {0, 0, -gravity};
  s.dt_safety = dt_safety;
  Sim sim(s);
  const unsigned mat = sim.add_material(material(restitution, friction));
  sim.add_wall(geo::rectangle_plane({0, 0, 0}, {0, 0, 1}, 1.0, 1.0), mat);
  const V3 x{0.1, 0.05, cube_a + cube_r + gap};
  if constexpr (std::is_same_v<Sim, PolySim>) {
    Poly::Table table;
    const auto framed = geo::frame_core(box_core({cube_a, cube_a, cube_a}), cube_r);
    const auto row = table.add(framed);
    sim.set_shape_table(std::move(table));
    // The cube's body frame is any frame of its (isotropic) inertia: the framing's orientation
    // puts its core back on the world axes.
    sim.add_element(x + framed.position, row, mat, {0, 0, vz}, {}, framed.orientation);
  } else {
    sim.add_element(x, Box::Geometry{{cube_a, cube_a, cube_a}, cube_r}, mat, {0, 0, vz});
  }
  sim.initialize();
  return sim;
}

/// |KE after / KE before - 1| of a face-on elastic frictionless drop at 0.2 m/s onto the floor
/// without gravity, once the body has left the floor (moving up, above its start).
template <class Sim>
double floor_bounce_error(double dt_safety) {
  const double gap = 0.002;
  auto sim = on_floor<Sim>(gap, -0.2, 0.0, 1.0, 0.0, dt_safety);
  const double z0 = sim.position(0).z;
  const double before = kinetic(sim.energies());
  bool touched = false;
  for (int n = 0; n < 2000000; ++n) {
    sim.step();
    const double fz = sim.wall_load(0).force.z;
    if (fz != 0) touched = true;
    if (touched && fz == 0 && sim.velocity(0).z > 0 && sim.position(0).z > z0)
      return std::abs(kinetic(sim.energies()) / before - 1);
  }
  FAIL("the body did not bounce");
  return 1;
}

}  // namespace

TEST_CASE("dilated polyhedron: a dilated cube rests on a floor and bounces like the rounded box") {
  // At rest on its 4 bottom corners (vertex-face points on the floor): each linear spring holds m g / 4, so the centre
  // sits at a + r - m g / (4 kn) (statics; the compression is 2.7e-4 of the height).
  auto poly = on_floor<PolySim>(0.001, 0.0, g, 0.3, 0.5, 0.25);
  auto box = on_floor<BoxSim>(0.001, 0.0, g, 0.3, 0.5, 0.25);
  CHECK(poly.dt() == doctest::Approx(box.dt()).epsilon(1e-12));             // same mass, moments, reach and K
  const std::uint64_t steps = static_cast<std::uint64_t>(1.0 / poly.dt());  // s: decay time < 0.1 s
  poly.run(steps);
  box.run(steps);
  const double m = poly.mass(0);
  CHECK(m == doctest::Approx(box.mass(0)).epsilon(1e-13));
  const double rest = cube_a + cube_r - m * g / (4 * kn);
  CHECK(poly.position(0).z == doctest::Approx(rest).epsilon(1e-6));
  CHECK(poly.position(0).z == doctest::Approx(box.position(0).z).epsilon(1e-9));
  CHECK(poly.wall_load(0).force.z == doctest::Approx(-m * g).epsilon(1e-6));
  CHECK(icedem::math::norm(poly.velocity(0)) < 1e-6);
  // Elastic, frictionless, face on: the kinetic energy comes back within Verlet's bound, and
  // within 1e-6 of the rounded box's own error (the same body through another implementation).
  const double poly_error = floor_bounce_error<PolySim>(0.1), box_error = floor_bounce_error<BoxSim>(0.1);
  CAPTURE(poly_error);
  CAPTURE(box_error);
  CHECK(poly_error < verlet_bound(0.1));
  CHECK(poly_error == doctest::Approx(box_error).epsilon(1e-6));
}

namespace {

/// The level floe of the broken-ice issue as a hexagonal prism: circumradius 2 m, core thickness
/// 0.4 m, r = 0.05 m (outer thickness 0.5 m), ice 900 kg/m^3 in water of 1025 kg/m^3.
constexpr double floe_R = 2.0, floe_t = 0.4, floe_r = 0.05, rho_water = 1025.0;

}  // namespace

TEST_CASE("dilated polyhedron: a hexagonal floe floats at its level draft") {
  // Buoyancy rho_w g A_hull d V / V_hull = m g with V_hull = A_hull (t + 2 r): the level draft is
  // d = rho_i / rho_w (t + 2 r) = 0.439024 m of the hull (the model, the same as the
  // rounded box's in tests/physics/test_shape_seam.cpp; the dilated body's own waterline would
  // differ: its rounded edges leave V / V_hull = 0.9975 here).
  icedem::Settings<double> s;
  s.gravity = {0, 0, -g};
  s.dt = 1e-3;
  s.local_damping = 0.5;
  s.water.enabled = true;
  s.water.density = rho_water;
  s.water.drag_coefficient = 0.5;
  PolySim sim(s);
  auto mat = material(0.3, 0.2);
  Poly::Table table;
  const auto framed = geo::frame_core(hexagon_core(floe_R, floe_t), floe_r);
  const auto row = table.add(framed);
  sim.set_shape_table(std::move(table));
  sim.add_element(framed.position, row, sim.add_material(mat), {}, {}, framed.orientation);
  sim.initialize();
  sim.run(20000);  // 20 s: about 15 heave periods of 2 pi sqrt(d / g) = 1.33 s
  const double draft = -(sim.position(0).z - floe_t / 2 - floe_r);  // below the surface z = 0
  const double reference = rho / rho_water * (floe_t + 2 * floe_r);
  CAPTURE(draft);
  CHECK(reference == doctest::Approx(0.439024).epsilon(1e-6));
  CHECK(draft == doctest::Approx(reference).epsilon(0.01));
  CHECK(icedem::math::norm(sim.velocity(0)) < 1e-6);
  const V3 up = icedem::math::rotate(sim.orientation(0), icedem::math::rotate_inverse(framed.orientation, V3{0, 0, 1}));
  CHECK(up.z == doctest::Approx(1.0).epsilon(1e-9));  // level
}

namespace {

/// Two equal hexagonal prisms (R = 0.5 m, t = 0.1 m, r = 0.02 m): the lower fixed at the origin,
/// the upper turned by `turn` about z, its core `gap` (m) above the lower's.
template <class Backend = ICEDEM_TEST_BACKEND>
struct Stack {
  icedem::Simulation<Config<Poly, Backend>> sim;
  Poly::Table table;  // the copy the test reads (the simulation owns its own)
  Quat q0;
};
constexpr double stack_R = 0.5, stack_t = 0.1, stack_r = 0.02;

template <class Backend = ICEDEM_TEST_BACKEND>
Stack<Backend> stack(double gap, double turn, double restitution, double friction, const V3& tilt = {}) {
  icedem::Settings<double> s;
  s.gravity = {0, 0, -g};
  s.dt_safety = 0.25;
  Stack<Backend> out{icedem::Simulation<Config<Poly, Backend>>(s), {}, {}};
  const unsigned mat = out.sim.add_material(material(restitution, friction));
  const auto framed = geo::frame_core(hexagon_core(stack_R, stack_t), stack_r);
  const auto row = out.table.add(framed);
  out.sim.set_shape_table(out.table);
  out.q0 = framed.orientation;
  const Index lower = out.sim.add_element(framed.position, row, mat, {}, {}, framed.orientation);
  out.sim.prescribe(lower, true, true);
  const Quat q = icedem::math::from_rotation_vector(tilt) * icedem::math::from_rotation_vector(V3{0, 0, turn}) *
                 framed.orientation;
  out.sim.add_element(framed.position + V3{0, 0, stack_t + gap}, row, mat, {}, {}, q);
  out.sim.initialize();
  return out;
}

}  // namespace

TEST_CASE("dilated polyhedron: a hexagonal prism rests face on on another in the 12 crossings of their edges") {
  // Turned 30 deg, the upper prism's bottom hexagon crosses the lower's top one in 12 points (a
  // hexagram) and no vertex of either lies over the other's face: 12 edge-edge contacts, each
  // spring holding m g / 12, so the cores rest r_a + r_b - m g / (12 kn) apart (statics).
  auto st = stack(0.04 + 0.001, pi / 6, 0.3, 0.5);
  st.sim.run(static_cast<std::uint64_t>(1.0 / st.sim.dt()));  // s: the contacts' period is 6 ms
  const auto view = st.table.view();
  const icedem::shapes::Body<double, Poly::Geometry> a{st.sim.position(0), st.sim.orientation(0), {0}, st.sim.mass(0)},
      b{st.sim.position(1), st.sim.orientation(1), {0}, st.sim.mass(1)};
  int points = 0, edge_edge = 0;
  const auto status = icedem::shapes::polyhedron_contacts<Poly::max_contacts_per_pair>(
      view.core(0), {a.x, a.q}, stack_r, view.core(0), {b.x, b.q}, stack_r, 1.0,
      [&](unsigned key, const icedem::contact::ContactGeometry<double>&, const V3&) {
        ++points;
        edge_edge += icedem::shapes::polyhedron_key_kind(key) == icedem::shapes::FeaturePair::edge_edge;
      });
  CHECK(points == 12);
  CHECK(edge_edge == 12);
  CHECK(status.dropped == 0);
  const double m = st.sim.mass(1);
  CHECK(status.distance == doctest::Approx(2 * stack_r - m * g / (12 * kn)).epsilon(1e-6));
  double fz = 0;
  for (const V3& f : st.sim.contact_forces()) fz += f.z;  // on the fixed lower body
  CHECK(-fz == doctest::Approx(m * g).epsilon(1e-6));
  CHECK(icedem::math::norm(st.sim.velocity(1)) < 1e-6);
  const V3 up = icedem::math::rotate(st.sim.orientation(1), icedem::math::rotate_inverse(st.q0, V3{0, 0, 1}));
  CHECK(up.z == doctest::Approx(1.0).epsilon(1e-12));
}

namespace {

/// Two free tilted bodies without gravity, e = 1 and no friction: a dilated cube (a = 0.1 m,
/// r = 0.02 m) flying at 0.3 m/s into a hexagonal prism (R = 0.3 m, t = 0.12 m, r = 0.03 m) at
/// rest. Returns |KE after / KE before - 1| once the contact has been open for 0.1 s, and the
/// relative change of the linear momentum.
struct Collision {
  double energy_error, momentum_error;
};
Collision collide(double dt_safety) {
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.dt_safety = dt_safety;
  PolySim sim(s);
  const unsigned mat = sim.add_material(material(1.0, 0.0));
  Poly::Table table;
  const auto cube = table.add(geo::frame_core(box_core({0.1, 0.1, 0.1}), 0.02));
  const auto hex = table.add(geo::frame_core(hexagon_core(0.3, 0.12), 0.03));
  sim.set_shape_table(std::move(table));
  sim.add_element({0, 0, 0}, hex, mat, {}, {}, icedem::math::from_rotation_vector(V3{0.2, -0.3, 0.1}));
  sim.add_element({0.05, 0.02, 0.35}, cube, mat, {0, 0, -0.3}, {0.5, 0, 0},
                  icedem::math::from_rotation_vector(V3{0.4, 0.3, 0}));
  sim.initialize();
  auto momentum = [&] { return sim.velocity(0) * sim.mass(0) + sim.velocity(1) * sim.mass(1); };
  const V3 p0 = momentum();
  const double before = kinetic(sim.energies());
  bool touched = false;
  std::uint64_t open = 0;
  const std::uint64_t settle = static_cast<std::uint64_t>(0.1 / sim.dt());
  for (int n = 0; n < 2000000; ++n) {
    sim.step();
    const double ec = sim.energies().contact;
    if (ec > 0) {
      touched = true;
      open = 0;
    } else if (touched && ++open > settle) {
      return {std::abs(kinetic(sim.energies()) / before - 1),
              icedem::math::norm(momentum() - p0) / icedem::math::norm(p0)};
    }
  }
  FAIL("the bodies did not part");
  return {1, 1};
}

}  // namespace

TEST_CASE("dilated polyhedron: a frictionless elastic collision of two tilted polyhedra keeps the energy") {
  // Conservative contact (e = 1, no friction): the kinetic energy after the contact is the energy
  // before within velocity Verlet's bound (verlet_bound) at either step; the pair's forces are
  // equal and opposite, so the momentum is kept to round-off.
  const Collision coarse = collide(0.1), fine = collide(0.05);
  CAPTURE(coarse.energy_error);
  CAPTURE(fine.energy_error);
  CHECK(coarse.energy_error < verlet_bound(0.1));
  CHECK(fine.energy_error < verlet_bound(0.05));
  CHECK(coarse.momentum_error < 1e-12);
}

TEST_CASE("dilated polyhedron: a run continues bit for bit from its checkpoint") {
  // A prism dropped turned and tilted onto a fixed one, with friction: the second half is in
  // contact, so the keyed histories matter.
  auto make = [] {
    auto st = stack(0.05, 0.4, 0.3, 0.4);
    return st;
  };
  auto uncut = make(), first = make();
  const std::uint64_t steps = static_cast<std::uint64_t>(0.15 / uncut.sim.dt());
  uncut.sim.run(2 * steps);
  first.sim.run(steps);
  const auto file = std::filesystem::temp_directory_path() / "icedem_polyhedron_checkpoint.bin";
  first.sim.save_checkpoint(file);
  auto second = make();
  second.sim.restore_checkpoint(file);
  second.sim.run(steps);
  std::filesystem::remove(file);
  CHECK(uncut.sim.energies().contact > 0);
  const V3 xa = uncut.sim.position(1), xb = second.sim.position(1), wa = uncut.sim.spin(1), wb = second.sim.spin(1);
  CHECK(std::memcmp(&xa, &xb, sizeof(V3)) == 0);
  CHECK(std::memcmp(&wa, &wb, sizeof(V3)) == 0);
  const Quat qa = uncut.sim.orientation(1), qb = second.sim.orientation(1);
  CHECK(std::memcmp(&qa, &qb, sizeof(Quat)) == 0);
}

TEST_CASE("dilated polyhedron: the checkpoint fingerprint takes the table by content, not by address") {
  // The same table built in two places (the second after other allocations, moved through the
  // heap) gives one fingerprint; a table whose core has another radius gives another.
  auto build = [](double r, bool elsewhere) {
    std::vector<std::unique_ptr<std::vector<double>>> clutter;
    if (elsewhere)
      for (int k = 0; k < 64; ++k) clutter.push_back(std::make_unique<std::vector<double>>(1000 + k));
    auto table = std::make_unique<Poly::Table>();
    const auto row = table->add(geo::frame_core(hexagon_core(0.5, 0.1), r));
    PolySim sim;
    const unsigned mat = sim.add_material(material(0.3, 0.2));
    sim.set_shape_table(*table);
    sim.add_element({0, 0, 0}, row, mat);
    sim.initialize();
    return icedem::detail::Checkpoint::fingerprint(sim);
  };
  const std::uint64_t here = build(0.02, false), there = build(0.02, true), other = build(0.021, false);
  CHECK(here == there);
  CHECK(here != other);
}

TEST_CASE("dilated polyhedron: a row without its table, and a table after the elements, are refused") {
  PolySim sim;
  const unsigned mat = sim.add_material(material(0.3, 0.2));
  CHECK_THROWS_WITH_AS(sim.add_element({0, 0, 0}, Poly::Geometry{0}, mat), doctest::Contains("shape table"),
                       std::invalid_argument);
  Poly::Table table;
  const auto row = table.add(geo::frame_core(box_core({0.1, 0.1, 0.1}), 0.01));
  sim.set_shape_table(table);
  sim.add_element({0, 0, 0}, row, mat);
  CHECK_THROWS_WITH_AS(sim.set_shape_table(table), doctest::Contains("before add_element"), std::logic_error);
}

#if defined(ICEDEM_HAVE_OMP)
TEST_CASE("dilated polyhedron: the OpenMP backend equals Serial bit for bit on a prism tipping onto another") {
  // The points of a pair are summed in emission order into its slot, and the table is read
  // only: no atomics, the same sums at any thread count.
  auto run = [](auto st) {
    st.sim.run(3000);
    return std::vector<double>{st.sim.position(1).x, st.sim.position(1).y, st.sim.position(1).z,   st.sim.spin(1).x,
                               st.sim.spin(1).y,     st.sim.spin(1).z,     st.sim.orientation(1).w};
  };
  const V3 tilt{0.3, 0.1, 0};
  const auto serial = run(stack<icedem::backends::Serial>(0.06, 0.4, 0.3, 0.4, tilt));
  // rad/s: only the contacts turn it (gravity acts at the centroid), so the points were met.
  CHECK(std::hypot(serial[3], serial[4], serial[5]) > 0.01);
  const int before = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    omp_set_num_threads(threads);
    const auto omp = run(stack<icedem::backends::Omp>(0.06, 0.4, 0.3, 0.4, tilt));
    CHECK(std::memcmp(serial.data(), omp.data(), serial.size() * sizeof(double)) == 0);
  }
  omp_set_num_threads(before);
}
#endif
