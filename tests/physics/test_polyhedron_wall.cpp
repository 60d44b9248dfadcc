// SPDX-License-Identifier: MIT
// Dilated polyhedra against wall meshes by their features (shapes/polyhedron_wall.hpp, engine/
// wall_pass.hpp): a floe on a floor of coplanar triangles, a mesh vertex in a floe's face,
// crossed edges, elastic drops, and a vertex sliding over a shared edge.
#include "support/doctest_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "icedem/geometry/core_table.hpp"
#include "icedem/geometry/generators.hpp"
#include "icedem/icedem.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"

namespace {

using V3 = icedem::math::Vec3<double>;
using Quat = icedem::math::Quat<double>;
using Poly = icedem::shapes::DilatedPolyhedron<double>;
using Linear = icedem::contact::LinearSpringDashpot<double>;
namespace geo = icedem::geometry;
using Sim = icedem::Simulation<icedem::Policies<Poly, Linear, icedem::bonds::NoBond<double>,
                                                icedem::integrators::RigidBodyVerlet, ICEDEM_TEST_BACKEND>>;

constexpr double rho = 900.0;  // kg/m^3
constexpr double kn = 2e5;     // N/m, each contact point's normal spring against the wall
constexpr double g = 9.81;     // m/s^2
constexpr double r = 0.01;     // m, the floes' dilation radius

icedem::contact::Material material(double restitution, double friction, double shear_ratio = 2.0 / 7.0) {
  icedem::contact::Material m;
  m.linear_shear_ratio = shear_ratio;  // kt / kn
  m.name = "ice";
  m.density = rho;
  m.restitution = restitution;
  m.friction = friction;
  m.linear_stiffness = 2 * kn;  // two in series (element and wall of the same material): kn per point
  return m;
}

/// The axis-aligned box core of half extents h (m) about the origin.
geo::ConvexCore box_core(const V3& h) {
  std::vector<V3> p;
  for (int k = 0; k < 8; ++k) p.push_back(V3{k & 1 ? h.x : -h.x, k & 2 ? h.y : -h.y, k & 4 ? h.z : -h.z});
  return geo::convex_hull(p);
}

/// A mesh from its vertices and triangles, each triangle turned so that its normal points up.
geo::TriangleMesh upward(std::vector<V3> v, std::vector<std::array<icedem::Index, 3>> t) {
  for (auto& tri : t)
    if (icedem::math::cross(v[tri[1]] - v[tri[0]], v[tri[2]] - v[tri[0]]).z < 0) std::swap(tri[1], tri[2]);
  return {"mesh", std::move(v), std::move(t)};
}

/// The floor z = 0 as 2 triangles sharing the diagonal y = x (geometry::rectangle_plane), 1 x 1 m.
geo::TriangleMesh two_triangle_floor() { return geo::rectangle_plane({0, 0, 0}, {0, 0, 1}, 1.0, 1.0); }
/// The floor z = 0 as one triangle whose edges are at least 1.5 m from the test floes.
geo::TriangleMesh one_triangle_floor() { return upward({{-2, -2, 0}, {3, -2, 0}, {-2, 3, 0}}, {{0, 1, 2}}); }

/// A box floe of half extents h with the given floor, turned by q about its centre placed at x;
/// gravity gz (m/s^2, downward), initial velocity v.
Sim floe_on(const geo::TriangleMesh& wall, const V3& h, const V3& x, const Quat& q, const V3& v, double gz,
            double restitution, double friction, double dt_safety, double shear_ratio = 2.0 / 7.0) {
  icedem::Settings<double> s;
  s.gravity = {0, 0, -gz};
  s.dt_safety = dt_safety;
  Sim sim(s);
  const unsigned mat = sim.add_material(material(restitution, friction, shear_ratio));
  sim.add_wall(wall, mat);
  Poly::Table table;
  const auto framed = geo::frame_core(box_core(h), r);
  const auto row = table.add(framed);
  sim.set_shape_table(std::move(table));
  sim.add_element(x + icedem::math::rotate(q, framed.position), row, mat, v, {}, q * framed.orientation);
  sim.initialize();
  return sim;
}

double kinetic(const Sim& sim) {
  const auto e = sim.energies();
  return e.kinetic_translation + e.kinetic_rotation;
}

}  // namespace

TEST_CASE("polyhedron wall: a box floe rests face down on two coplanar triangles, on its 4 corners") {
  // A square floe, half sides 0.15 x 0.15 x 0.05 m, centred on the floor's diagonal y = x, so that 2 of its
  // corners lie on the shared edge (in both triangles' face prisms). Statics: the weight on 4 vertex-face
  // springs of kn each, the centre at hz + r - m g / (4 kn); a corner counted twice (6 springs) would give
  // m g / (6 kn), an edge point of the flat diagonal a fifth spring. Tolerance 1e-9 relative: the damped
  // (e = 0.3) rest after 40 decay times (the normal mode's 0.3^40 < 1e-20) leaves round-off.
  const V3 h{0.15, 0.15, 0.05};
  auto sim = floe_on(two_triangle_floor(), h, {0, 0, h.z + r + 0.001}, Quat{}, {}, g, 0.3, 0.5, 0.25);
  sim.run(static_cast<std::uint64_t>(1.0 / sim.dt()));
  const double m = sim.mass(0);
  const double fz = -sim.wall_load(0).force.z;  // the floor's push on the floe (its load is the opposite)
  CAPTURE(fz);
  CHECK(fz == doctest::Approx(m * g).epsilon(1e-9));
  CHECK(sim.position(0).z == doctest::Approx(h.z + r - m * g / (4 * kn)).epsilon(1e-9));
  CHECK(sim.wall_contact_points() == 4);
}

TEST_CASE("polyhedron wall: a mesh vertex pressed into the middle of a floe's bottom face") {
  // A tetrahedral spike (apex at the origin, base 0.05 m below) under the centre of a floe's bottom face whose
  // core is d = 0.004 m above the apex: overlap r - d = 0.006 m, one point (the apex is shared by the spike's 3
  // triangles: found once), the linear law's force kn (r - d) at initialize's force pass (Cundall & Strack 1979;
  // at rest, so no dashpot), 1e-12 relative. Before the wall contact met the core's faces (wall spheres at the core's
  // vertices, 0.2 m away), this force was 0: the floe did not feel the spike at all.
  const double d = 0.004, s = 0.05;
  std::vector<V3> v{{0, 0, 0}};
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * icedem::math::pi<double> * k / 3;
    v.push_back({s * std::cos(a), s * std::sin(a), -s});
  }
  const auto spike = upward(v, {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}});
  const V3 h{0.2, 0.2, 0.05};
  auto sim = floe_on(spike, h, {0, 0, h.z + d}, Quat{}, {}, 0.0, 0.3, 0.5, 0.25);
  const double fz = -sim.wall_load(0).force.z;
  CAPTURE(fz);
  CHECK(fz == doctest::Approx(kn * (r - d)).epsilon(1e-12));
  CHECK(std::abs(sim.wall_load(0).force.x) < 1e-12 * fz);
  CHECK(sim.wall_contact_points() == 1);
}

TEST_CASE("polyhedron wall: a floe edge across a ridge of the mesh touches in one point along the edges' cross") {
  // A box floe turned 45 deg about x, its lowest edge along x at d = 0.003 m above the ridge of a roof along y
  // (slopes of 30 deg, each 2 triangles, whose diagonals are flat edges: no feature). Crossed edges: one
  // edge-edge point, normal along x cross y = z, force kn (r - d) at initialize's force pass, 1e-12 relative.
  const double d = 0.003, w = 0.3, L = 0.3, t = std::tan(icedem::math::pi<double> / 6);
  const auto roof = upward({{0, -L, 0}, {0, L, 0}, {-w, -L, -w * t}, {-w, L, -w * t}, {w, -L, -w * t}, {w, L, -w * t}},
                           {{0, 1, 3}, {0, 3, 2}, {0, 4, 5}, {0, 5, 1}});
  const V3 h{0.1, 0.05, 0.05};
  const Quat q = icedem::math::from_rotation_vector(V3{icedem::math::pi<double> / 4, 0, 0});
  auto sim = floe_on(roof, h, {0.02, 0.01, d + h.y * std::sqrt(2.0)}, q, {}, 0.0, 0.3, 0.5, 0.25);
  const V3 f = -sim.wall_load(0).force;
  CAPTURE(f.z);
  CHECK(sim.wall_contact_points() == 1);
  CHECK(f.z == doctest::Approx(kn * (r - d)).epsilon(1e-12));
  CHECK(std::hypot(f.x, f.y) < 1e-12 * f.z);  // along the cross product of the edges, x cross y = z
}

namespace {

/// An elastic frictionless drop at 0.2 m/s without gravity onto the two-triangle floor, face on (q = 1) or edge
/// on, its `corners` lowest core vertices `lowest` (m) below the centroid: |KE after / KE before - 1| once the floe
/// has left the floor (moving up, above its start), and the swing (max - min) / 2 of E / E0 over the steps in
/// contact, E the kinetic energy plus the corners' springs, corners kn (r + lowest - z)^2 / 2 (the drop stays
/// level: no spin by symmetry).
struct DropError {
  double after, during;
};
DropError drop_error(const V3& h, const Quat& q, double lowest, int corners, double dt_safety) {
  const double gap = 0.002;
  auto sim =
      floe_on(two_triangle_floor(), h, {0.01, 0.02, lowest + r + gap}, q, {0, 0, -0.2}, 0.0, 1.0, 0.0, dt_safety);
  const double z0 = sim.position(0).z, before = kinetic(sim);
  double lo = 1e300, hi = -1e300;
  bool touched = false;
  for (int n = 0; n < 2000000; ++n) {
    sim.step();
    const double delta = r + lowest - sim.position(0).z;
    if (delta > 0) {
      const double e = (kinetic(sim) + corners * 0.5 * kn * delta * delta) / before;
      lo = std::min(lo, e);
      hi = std::max(hi, e);
    }
    const double fz = sim.wall_load(0).force.z;
    if (fz != 0) touched = true;
    if (touched && fz == 0 && sim.velocity(0).z > 0 && sim.position(0).z > z0)
      return {std::abs(kinetic(sim) / before - 1), (hi - lo) / 2};
  }
  FAIL("the floe did not bounce");
  return {1, 1};
}

}  // namespace

TEST_CASE("polyhedron wall: elastic face-on and edge-on drops keep the energy, 4x better at half the step") {
  // Velocity Verlet over an elastic contact (Hairer, Lubich & Wanner 2006, sec. IX.8): the energy swings about a
  // shadow energy by (w dt)^2 / 8 of it in contact (w the contact's frequency), 4x less when the step halves
  // (accepted 3.6 to 4.4); what is left after the bounce is O(dt^2) too but depends on where in a step the
  // contact starts and ends (the issue asks < 1e-4 at 0.1 of the critical step).
  // Face on: a 0.2 x 0.16 x 0.1 m core on its 4 bottom corners; edge on: a 0.2 x 0.1 x 0.1 m core turned 45 deg
  // about x, its lowest edge under its centroid (no spin), its 2 corners on the floor's faces (the edge itself
  // crosses the flat diagonal: no point there).
  const Quat edge_on = icedem::math::from_rotation_vector(V3{icedem::math::pi<double> / 4, 0, 0});
  const V3 flat{0.1, 0.08, 0.05}, square{0.1, 0.05, 0.05};
  const double low = 0.05 * std::sqrt(2.0);
  const DropError face_1 = drop_error(flat, Quat{}, 0.05, 4, 0.1), face_2 = drop_error(flat, Quat{}, 0.05, 4, 0.05);
  const DropError edge_1 = drop_error(square, edge_on, low, 2, 0.1), edge_2 = drop_error(square, edge_on, low, 2, 0.05);
  MESSAGE("face on, swing in contact: " << face_1.during << " at 0.1, " << face_2.during
                                        << " at 0.05; after: " << face_1.after << ", " << face_2.after);
  MESSAGE("edge on, swing in contact: " << edge_1.during << " at 0.1, " << edge_2.during
                                        << " at 0.05; after: " << edge_1.after << ", " << edge_2.after);
  CHECK(face_1.after < 1e-4);
  CHECK(edge_1.after < 1e-4);
  CHECK(face_1.during / face_2.during == doctest::Approx(4).epsilon(0.1));
  CHECK(edge_1.during / edge_2.during == doctest::Approx(4).epsilon(0.1));
}

TEST_CASE("polyhedron wall: a corner sliding over the shared edge of two coplanar triangles keeps its spring") {
  // A floe at rest height on the two-triangle floor, pushed along x at 0.025 m/s, elastic (e = 1) and sticking
  // (soft tangential springs, kt = 0.01 kn: a swing of 0.6 mm about its start, 5 N against mu N = 23 N): one
  // corner starts 0.0002 m (across) from the shared diagonal y = x and crosses it. The same floe on a
  // one-triangle floor (no edge within 1.5 m: the same plane) is the reference: the tangential load must follow
  // it within 1e-9 of its peak (round-off of the two triangles' planes); a spring lost at the crossing would
  // jump by the corner's share, ~1/4 of the load.
  const V3 h{0.1, 0.1, 0.05};
  const double y0 = 2 * h.y + 0.0002 * std::sqrt(2.0);  // the corner (h.x, y0 - h.y) at y - x = 0.0002 sqrt 2
  auto make = [&](const geo::TriangleMesh& floor) {
    const double m = floe_on(floor, h, {0, y0, 1}, Quat{}, {}, g, 1.0, 0.5, 0.1, 0.01).mass(0);
    return floe_on(floor, h, {0, y0, h.z + r - m * g / (4 * kn)}, Quat{}, {0.025, 0, 0}, g, 1.0, 0.5, 0.1, 0.01);
  };
  auto two = make(two_triangle_floor()), one = make(one_triangle_floor());
  double peak = 0, diff = 0;
  int crossings = 0;
  bool over = false;
  for (int n = 0; n < 6000; ++n) {
    two.step();
    one.step();
    const double f2 = two.wall_load(0).force.x, f1 = one.wall_load(0).force.x;
    peak = std::max(peak, std::abs(f1));
    diff = std::max(diff, std::abs(f2 - f1));
    const bool now = two.position(0).x + h.x > two.position(0).y - h.y;  // the corner past the diagonal
    crossings += now != over ? 1 : 0;
    over = now;
  }
  MESSAGE("tangential load peak " << peak << " N, largest difference " << diff << " N, " << crossings
                                  << " crossings of the shared edge");
  CHECK(crossings >= 2);
  CHECK(peak > 1.0);
  CHECK(diff < 1e-9 * peak);
}

TEST_CASE("polyhedron wall: a row keeps its K deepest points and the run guard counts the rest") {
  // A 20-gon prism floe (circumradius 0.2 m) face down on the one-triangle floor, tilted 1e-3 rad about x: its
  // 20 bottom corners touch one triangle, K = 16 are kept (the deepest), 4 dropped (Health::dropped_points,
  // the pair path's count).
  std::vector<V3> p;
  for (int k = 0; k < 20; ++k)
    for (double z : {-0.05, 0.05}) {
      const double a = 2 * icedem::math::pi<double> * k / 20;
      p.push_back({0.2 * std::cos(a), 0.2 * std::sin(a), z});
    }
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  Sim sim(s);
  const unsigned mat = sim.add_material(material(0.3, 0.5));
  sim.add_wall(one_triangle_floor(), mat);
  Poly::Table table;
  const auto framed = geo::frame_core(geo::convex_hull(p), r);
  const auto row = table.add(framed);
  sim.set_shape_table(std::move(table));
  const Quat q = icedem::math::from_rotation_vector(V3{1e-3, 0, 0});
  sim.add_element(V3{0, 0, 0.05 + r - 0.0004} + icedem::math::rotate(q, framed.position), row, mat, {}, {},
                  q * framed.orientation);
  sim.initialize();
  CHECK(sim.wall_contact_points() == 16);
  CHECK(sim.health().dropped_points == 4);
  CHECK(sim.health().pairs_over_k == 1);
}
