// SPDX-License-Identifier: MIT
// What the dilated-polyhedron narrow phase tells the run guard (Simulation::health, probes/guard.hpp):
// pairs whose cores intersect, counted and stopping the run; points dropped beyond K, counted
// and reported, the kept ones the K deepest; the deepest point's depth over the dilation radius;
// level floes side by side not taken for intersecting.
#include "support/doctest_config.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "icedem/geometry/core_table.hpp"
#include "icedem/icedem.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/probes/guard.hpp"
#include "icedem/scenarios/broken_ice.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"
#include "support/floe_case.hpp"

namespace {

using V3 = icedem::math::Vec3<double>;
using Quat = icedem::math::Quat<double>;
using icedem::Index;
namespace geo = icedem::geometry;
namespace sh = icedem::shapes;

template <int K>
using Poly = sh::DilatedPolyhedron<double, K>;
template <int K>
using Config = icedem::Policies<Poly<K>, icedem::contact::LinearSpringDashpot<double>, icedem::bonds::NoBond<double>,
                                icedem::integrators::RigidBodyVerlet, ICEDEM_TEST_BACKEND>;
template <int K>
using Sim = icedem::Simulation<Config<K>>;

constexpr double kn = 2e5;  // N/m, each contact point's normal spring (as tests/physics/test_polyhedron_shape.cpp)
constexpr double pi = icedem::math::pi<double>;

icedem::contact::Material ice() {
  icedem::contact::Material m;
  m.name = "ice";
  m.density = 900;  // kg/m^3
  m.restitution = 0.3;
  m.friction = 0.2;
  m.linear_stiffness = 2 * kn;  // two in series: kn per point
  return m;
}

/// Without gravity, so that the state at initialize() is the placed one.
icedem::Settings<double> weightless() {
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.dt_safety = 0.25;
  return s;
}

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

/// Two elements, each a world-placed core dilated by r (m), element 0 first (the pair's i),
/// initialised: the contact pass of t = 0 has run, nothing has moved.
template <int K>
struct Pair {
  Sim<K> sim{weightless()};
  typename Poly<K>::Table table;  // the copy the test reads (the simulation owns its own)
  Pair(const geo::ConvexCore& a, const geo::ConvexCore& b, double r) {
    const unsigned mat = sim.add_material(ice());
    const auto fa = geo::frame_core(a, r), fb = geo::frame_core(b, r);
    const auto ra = table.add(fa), rb = table.add(fb);
    sim.set_shape_table(table);
    sim.add_element(fa.position, ra, mat, {}, {}, fa.orientation);
    sim.add_element(fb.position, rb, mat, {}, {}, fb.orientation);
    sim.initialize();
  }
};

}  // namespace

TEST_CASE("polyhedron guard: a pair whose cores intersect is counted and stops the run, naming the cause") {
  // Reference: two axis-aligned boxes intersect exactly when their intervals overlap on all
  // three axes (the separating-axis theorem; Gottschalk, Lin & Manocha, "OBBTree", SIGGRAPH
  // 1996, sec. 4). Cubes of half extent 0.1 m, r = 0.02 m: cube 1 sits 0.15 m above cube 0
  // (z intervals overlap by 0.05 m: intersecting cores, no contact point); cube 2 sits on cube 1,
  // shifted (0.03, 0.04) m so that their faces overlap in a rectangle of 4 corners (2 vertex-face,
  // 2 edge-edge), with a core gap of 0.035 m (overlap 2 r - 0.035 = 0.005 m = 0.25 r: below the
  // guard's 0.5, so the trip is the intersection's alone).
  const double h = 0.1, r = 0.02;
  using S = Sim<16>;
  S sim(weightless());
  const unsigned mat = sim.add_material(ice());
  Poly<16>::Table table;
  const auto f = geo::frame_core(box_core({h, h, h}), r);
  const auto row = table.add(f);
  sim.set_shape_table(table);
  for (const V3& at : {V3{0, 0, 0}, V3{0.05, 0.02, 0.15}, V3{0.08, 0.06, 0.15 + 2 * h + 0.035}})
    sim.add_element(f.position + at, row, mat, {}, {}, f.orientation);
  sim.initialize();

  const auto health = sim.health();
  CHECK(health.intersecting == 1);
  CHECK(health.intersecting_i == 0);
  CHECK(health.intersecting_j == 1);
  CHECK(health.dropped_points == 0);
  CHECK(health.max_overlap == doctest::Approx(0.005 / r).epsilon(1e-9));  // (2 r - gap) / r, dimensionless
  CHECK(health.overlap_i == 1);
  CHECK(health.overlap_j == 2);

  // The guard trips at its first check, before any step, with the pair and the parameters.
  icedem::probes::Guard guard{1e-3};
  std::string message;
  try {
    icedem::run_until(sim, 0.01, guard);
  } catch (const icedem::probes::GuardTrip& e) {
    message = e.what();
  }
  CAPTURE(message);
  CHECK(message.find("run guard at step 0") != std::string::npos);
  CHECK(message.find("1 pair(s) of elements whose convex cores intersect, the first 0 and 1") != std::string::npos);
  CHECK(message.find("contact is lost") != std::string::npos);
  CHECK(message.find("lower dt_safety or dt") != std::string::npos);
  CHECK(message.find("contact_stiffness") != std::string::npos);
  CHECK(sim.step_count() == 0);
}

namespace {

/// The pair's points as polyhedron_contacts finds them with room for all (K = 32), on the poses
/// the engine holds; the reference for the engine's choice.
struct Point {
  unsigned key;
  icedem::contact::ContactGeometry<double> g;
  V3 p;
};
template <int K>
std::vector<Point> all_points(const Pair<K>& c, double r) {
  const auto view = c.table.view();
  std::vector<Point> out;
  sh::polyhedron_contacts<32>(view.core(0), sh::Pose<double>{c.sim.position(0), c.sim.orientation(0)}, r, view.core(1),
                              sh::Pose<double>{c.sim.position(1), c.sim.orientation(1)}, r, 1.0,
                              [&](unsigned key, const icedem::contact::ContactGeometry<double>& g, const V3& p) {
                                out.push_back({key, g, p});
                              });
  return out;
}

/// Checks that the engine's pair (K points kept) dropped n_all - K points, says so in Health and
/// in the guard's record without stopping, and that its force and torque on element 0 are those
/// of the K deepest of the n_all points (ties to the smaller key, shapes::detail::DeepestK), each
/// the linear law's -kn overlap n at rest (contact/linear_spring_dashpot.hpp). Returns those K.
template <int K>
std::vector<Point> check_kept_deepest(Pair<K>& c, double r, int n_all) {
  std::vector<Point> all = all_points(c, r);
  REQUIRE(static_cast<int>(all.size()) == n_all);
  std::vector<Point> kept = all;
  std::sort(kept.begin(), kept.end(), [](const Point& x, const Point& y) {
    return x.g.overlap != y.g.overlap ? x.g.overlap > y.g.overlap : x.key < y.key;
  });
  kept.resize(K);
  std::sort(kept.begin(), kept.end(), [](const Point& x, const Point& y) { return x.key < y.key; });
  const V3 x0 = c.sim.position(0);
  V3 force{}, torque{};
  double deepest = 0;
  for (const Point& k : kept) {
    const V3 f = k.g.normal * (-kn * k.g.overlap);
    force += f;
    torque += icedem::math::cross(k.p - x0, f);
    deepest = std::max(deepest, k.g.overlap);
  }

  const auto h = c.sim.health();
  CHECK(h.pairs_over_k == 1);
  CHECK(h.dropped_points == static_cast<std::uint64_t>(n_all - K));
  CHECK(h.intersecting == 0);
  CHECK(h.max_overlap == doctest::Approx(deepest / r).epsilon(1e-12));  // the deepest kept point over r
  const V3 fe = c.sim.contact_forces().at(0), te = c.sim.torque(0);
  const double scale = icedem::math::norm(force), tscale = icedem::math::norm(torque) + 1e-3 * scale * r;
  CHECK(icedem::math::norm(fe - force) < 1e-12 * scale);
  // The torque about element 0 tells one set of K points from another (their arms differ).
  CHECK(icedem::math::norm(te - torque) < 1e-9 * tscale);

  // The guard records the drop and lets the run go on.
  icedem::probes::Guard guard{1e-3};
  CHECK_NOTHROW(icedem::run_until(c.sim, 5e-3, guard));
  const auto& rec = guard.record();
  CHECK(rec.points_per_pair == K);
  CHECK(rec.most_dropped == static_cast<std::uint64_t>(n_all - K));
  CHECK(rec.most_dropped_step == 0);
  CHECK(rec.summary().find("at most " + std::to_string(n_all - K) + " in 1 pair(s) at step 0") != std::string::npos);
  return kept;
}

}  // namespace

TEST_CASE("polyhedron guard: hexagonal prisms face on in 12 points against K = 8 drop 4 and keep the 8 deepest") {
  // Reference: two regular hexagons of one circumradius, turned 30 deg, cross in a hexagram's
  // 12 points (the broken-ice issue's case for K >= 12; tests/physics/test_polyhedron_shape.cpp
  // rests one on the other there), each an edge-edge contact at the cores' gap: R = 0.5 m,
  // t = 0.1 m, r = 0.02 m, gap 0.035 m, overlap 2 r - gap = 0.005 m at every point. With all
  // depths equal up to round-off, the K deepest are those of the computed overlaps, ties to
  // the smaller key (DeepestK's rule, against the full list).
  const double R = 0.5, t = 0.1, r = 0.02, gap = 0.035;
  Pair<8> c(hexagon_core(R, t), hexagon_core(R, t, {0, 0, t + gap}, pi / 6), r);
  const auto kept = check_kept_deepest(c, r, 12);
  for (const Point& k : kept) CHECK(sh::polyhedron_key_kind(k.key) == sh::FeaturePair::edge_edge);
}

TEST_CASE("polyhedron guard: a tilted box on a larger one keeps its two deeper corners of four (K = 2)") {
  // Reference: a cube (half extent 0.5 m) tilted 0.01 rad about x over a box of half extent
  // 1 m, r = 0.05 m (tests/unit/test_polyhedron_contact.cpp, the cap's case, less deep): its 4
  // bottom corners over the face at two core gaps, 0.085 + 0.5 (1 - cos 0.01) -/+ 0.5 sin 0.01 m
  // (overlaps 0.4 r and 0.2 r, below the guard's 0.5). K = 2 keeps the two of the lower edge
  // and drops the other two.
  const double r = 0.05, lift = 0.085;
  const double tilt = 0.01, s = std::sin(tilt), co = std::cos(tilt);
  std::vector<V3> cube;
  for (int k = 0; k < 8; ++k) {
    const V3 p{k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, k & 4 ? 0.5 : -0.5};
    cube.push_back(V3{0.1 + p.x, co * p.y - s * p.z, 1.5 + lift + s * p.y + co * p.z});
  }
  Pair<2> c(geo::convex_hull(cube), box_core({1, 1, 1}), r);
  const auto h = c.sim.health();  // before check_kept_deepest runs the pair apart
  const auto kept = check_kept_deepest(c, r, 4);
  for (const Point& k : kept) CHECK(k.p.y < 0);  // the corners of y = -0.5 before the tilt: the lower edge
  // The deeper corners' core gap lift - 0.5 sin 0.01 + 0.5 (1 - cos 0.01) m: overlap 2 r - gap.
  CHECK(h.max_overlap == doctest::Approx((2 * r - (lift - 0.5 * s + 0.5 * (1 - co))) / r).epsilon(1e-6));
}

TEST_CASE("polyhedron guard: level floes side by side are not taken for intersecting") {
  // The broken-ice CI field (tests/support/floe_case.hpp: 7 Voronoi floes, cores
  // at least 3.4 cm apart, all drifting at U = 0.2 m/s): no two cores can meet in the first
  // 0.02 s. Before shapes::detail::separating_axis, a pair 4.4 cm apart with coplanar faces
  // failed the narrow phase's separation test on round-off at step 1 and was counted
  // intersecting (its contact would have been lost had it been within reach).
  using Scenario = icedem::scenarios::BrokenIceCone;
  const Scenario::Params p = icedem::test::small_floe_field();
  auto sim = Scenario::build<Config<16>>(p);
  const auto steps = static_cast<std::uint64_t>(0.02 / sim.dt());
  Index worst = 0;
  for (std::uint64_t s = 0; s <= steps; ++s) {
    if (s > 0) sim.step();
    worst = std::max(worst, sim.health().intersecting);
  }
  CHECK(sim.pair_count() > 0);
  CHECK(worst == 0);
}
