// SPDX-License-Identifier: MIT
// Broken ice as dilated polyhedra (scenarios/broken_ice.hpp): bad input refused before work;
// the floes tile their field to the concentration, float at their draft, are carried by the
// current as quadratic drag says; floes on a cone load it in +x, not before they reach it, and
// the same run writes the same loads byte for byte.
#include "support/doctest_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "icedem/icedem.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/scenarios/broken_ice.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"
#include "support/core_distance.hpp"
#include "support/floe_case.hpp"

namespace {

using namespace icedem;
using V3 = math::Vec3<double>;
using Poly = shapes::DilatedPolyhedron<double>;
// The bundle of tests/physics/test_polyhedron_shape.cpp.
using Config = Policies<Poly, contact::LinearSpringDashpot<double>, bonds::NoBond<double>, integrators::RigidBodyVerlet,
                        ICEDEM_TEST_BACKEND>;
using Scenario = scenarios::BrokenIceCone;
constexpr double g = 9.81;  // m/s^2, Settings' default gravity

/// The CI case (tests/support/floe_case.hpp) with its run time and output folder.
Scenario::Params small(const std::string& dir) {
  Scenario::Params p = test::small_floe_field();
  p.t_end = 0.4;  // s: first contact near 0.15 s
  p.output_dir = (std::filesystem::temp_directory_path() / dir).string();
  return p;
}

std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Area and perimeter of the convex hull of points in the plane (Andrew's monotone chain), m^2, m.
std::pair<double, double> plan_hull(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](const auto& a, const auto& b) {
                          return std::abs(a.first - b.first) < 1e-12 && std::abs(a.second - b.second) < 1e-12;
                        }),
            pts.end());
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a.first - o.first) * (b.second - o.second) - (a.second - o.second) * (b.first - o.first);
  };
  std::vector<std::pair<double, double>> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  double a = 0, per = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& p = h[i];
    const auto& q = h[(i + 1) % h.size()];
    a += 0.5 * (p.first * q.second - q.first * p.second);
    per += std::hypot(q.first - p.first, q.second - p.second);
  }
  return {a, per};
}

/// One floe of the scenario's field (its first), alone in water with the current `current`
/// (m/s), at rest, its hull's bottom `raise` (m) above its level draft.
struct OneFloe {
  Simulation<Config> sim;
  Scenario::Floes<Poly> set;
};
OneFloe one_floe(const Scenario::Params& p, double current, double raise, double local_damping) {
  auto s = Scenario::settings<double>(p);
  s.water.current = {current, 0, 0};
  s.local_damping = local_damping;
  OneFloe out{Simulation<Config>(s), Scenario::floes<Poly>(p, Scenario::field(p), 0.0)};
  const unsigned mat = out.sim.add_material(Scenario::ice_material(p));
  out.sim.set_shape_table(out.set.table);
  const auto& f = out.set.floes.front();
  out.sim.add_element(f.position + V3{0, 0, raise}, f.row, mat, {}, {}, f.orientation);
  out.sim.initialize();
  return out;
}

/// The loads.csv of the CI case run on Backend (its samples sample_every apart, s; 0: the
/// case's), as bytes (its folder removed after).
template <class Backend>
std::string run_small(const std::string& dir, double sample_every = 0) {
  using C = Policies<Poly, contact::LinearSpringDashpot<double>, bonds::NoBond<double>, integrators::RigidBodyVerlet,
                     Backend>;
  auto p = small(dir);
  if (sample_every > 0) p.sample_every = sample_every;
  auto sim = Scenario::build<C>(p);
  std::ostringstream log;
  Scenario::run(sim, p, log);
  const auto out = slurp(std::filesystem::path(p.output_dir) / "loads.csv");
  std::filesystem::remove_all(p.output_dir);
  return out;
}

}  // namespace

TEST_CASE("broken ice: bad input is refused with the parameter's name and range before any work") {
  auto p = small("icedem_broken_bad");
  p.concentration = 1.5;
  CHECK_THROWS_WITH_AS(Scenario::build<Config>(p), doctest::Contains("(0, 1]"), io::ParameterError);
  p = small("icedem_broken_bad");
  p.thickness = -0.05;
  CHECK_THROWS_WITH_AS(Scenario::build<Config>(p), doctest::Contains("thickness"), io::ParameterError);
  p = small("icedem_broken_bad");
  p.field_width = 0.1;  // narrower than the 0.2 m cone
  CHECK_THROWS_WITH_AS(Scenario::build<Config>(p), doctest::Contains("field_width"), io::ParameterError);
  p = small("icedem_broken_bad");
  p.contact_stiffness = 10;  // a 0.6 kg floe at 0.2 m/s would sink 0.05 m into the cone
  CHECK_THROWS_WITH_AS(Scenario::build<Config>(p), doctest::Contains("contact_stiffness"), io::ParameterError);
  p = small("icedem_broken_bad");
  p.floe_size = 1.0;  // round(0.5 x 0.3 / 1) = 0 floes
  CHECK_THROWS_WITH_AS(Scenario::build<Config>(p), doctest::Contains("floe_size"), io::ParameterError);
  p = small("icedem_broken_bad");
  p.gap = 1.0;  // 1 m at 0.2 m/s is 5 s, beyond t_end = 0.5 s
  CHECK_THROWS_WITH_AS(Scenario::build<Config>(p), doctest::Contains("does not reach the structure"),
                       io::ParameterError);
  p = small("icedem_broken_bad");
  p.concentration = 1.0;  // no room left for r: dilated floes would leave their cells
  CHECK_THROWS_WITH_AS(Scenario::build<Config>(p), doctest::Contains("concentration"), io::ParameterError);
}

TEST_CASE("broken ice: the floes tile their field to the concentration, inside it, apart") {
  // The default field (1.2 m x 1 m, 30 cells of 0.04 m^2, C = 0.6, r = 5 mm). Reference: the
  // construction (scenarios/broken_ice.hpp field(): s^2 A + s P r + pi r^2 = C A per cell), so
  // the dilated footprints A_core + P_core r + pi r^2 (Steiner's formula in the plane), measured
  // here from the placed elements' world vertices, sum to C L W up to round-off (1e-9).
  Scenario::Params p;
  const auto set = Scenario::floes<Poly>(p, Scenario::field(p), Scenario::front(p) - p.field_length);
  auto sim = Scenario::build<Config>(p);
  REQUIRE(sim.size() == set.floes.size());
  CHECK(sim.size() == 30);
  const auto view = set.table.view();
  const double r = Scenario::dilation(p), x_lo = Scenario::front(p) - p.field_length, x_hi = Scenario::front(p);
  double sum = 0, lo = 1e9, hi = -1e9, wide = 0;
  for (Index i = 0; i < sim.size(); ++i) {
    const auto core = view.core(set.floes[i].row.core);
    std::vector<std::pair<double, double>> plan;
    for (Index k = 0; k < core.n_vertices; ++k) {
      const V3 w = sim.position(i) + math::rotate(sim.orientation(i), core.vertices[k]);
      plan.emplace_back(w.x, w.y);
      lo = std::min(lo, w.x - r);
      hi = std::max(hi, w.x + r);
      wide = std::max(wide, std::abs(w.y) + r);
    }
    const auto [a, per] = plan_hull(plan);
    sum += a + per * r + math::pi<double> * r * r;
  }
  const double reference = p.concentration * p.field_length * p.field_width;
  CAPTURE(sum / reference - 1);
  CHECK(sum == doctest::Approx(reference).epsilon(1e-9));
  CHECK(lo >= x_lo - 1e-12);  // every dilated floe within the field
  CHECK(hi <= x_hi + 1e-12);
  CHECK(wide <= p.field_width / 2 + 1e-12);
  CHECK(set.min_clearance >= 0);
  // Apart: after a step nobody touches anybody (no contact energy, no load on the cone).
  sim.step();
  CHECK(sim.energies().contact == 0.0);
  CHECK(sim.wall_load(0).force.x == 0.0);
}

TEST_CASE("broken ice: a floe released in still water settles at its draft rho_i / rho_w h") {
  // Archimedes on the buoyant hull (the prism of the dilated footprint, h thick) with buoyancy
  // scaled by V / V_hull (PanelWater, the shape's buoyancy_scale): d = rho_i / rho_w h =
  // 0.04439 m for 910 / 1025 and h = 0.05 m. Released 20 % of d too high, at rest, with Cundall
  // damping 0.5 (relative to the still water) so that it settles within 10 s (heave period
  // 2 pi sqrt(d / g) = 0.42 s).
  Scenario::Params p;
  p.field_length = 0.5;
  p.field_width = 0.3;
  p.floe_size = 0.15;
  const double d = Scenario::draft(p);
  auto one = one_floe(p, 0.0, 0.2 * d, 0.5);
  one.sim.run(static_cast<std::uint64_t>(10.0 / one.sim.dt()));
  // Hull bottom below the surface: the core is centred on the dilated centroid, the hull
  // reaches h / 2 below it while the floe is level.
  const double draft = -(one.sim.position(0).z - p.thickness / 2);
  CAPTURE(draft);
  CHECK(d == doctest::Approx(0.0443902).epsilon(1e-6));
  CHECK(draft == doctest::Approx(d).epsilon(0.01));
  CHECK(math::norm(one.sim.velocity(0)) < 1e-5);  // m/s: at rest (the local damping leaves 3e-6)
}

TEST_CASE("broken ice: a floe at rest in a current is carried toward the current's speed by quadratic drag") {
  // Reference: m dv/dt = k (U - v)^2, whose solution from rest is U - v = U / (1 + k U t / m),
  // with k the x-part of PanelWater's drag on the floe's wet hull at its level draft: pressure
  // 1/2 rho_w C_d A (u.n)^2 on the faces the relative flow meets (n_x < 0) and skin friction
  // 1/2 rho_w C_w A |u_t| u_t on all, u = (v - U) e_x, so
  // k = 1/2 rho_w sum_f A_f (C_d |n_x|^3 [n_x < 0] + C_w (1 - n_x^2)^(3/2)).
  // The floe's pitch and yaw under the drag change its wet faces a little: measured 0.14 % at
  // t_half = m / (k U) = 1.8 s, held to 0.5 %.
  Scenario::Params p;
  p.field_length = 0.5;
  p.field_width = 0.3;
  p.floe_size = 0.15;
  const double U = 0.2;  // m/s
  auto one = one_floe(p, U, 0.0, 0.0);
  const auto view = one.set.table.view();
  const shapes::Body<double, Poly::Geometry> body{one.sim.position(0), one.sim.orientation(0),
                                                  one.set.floes.front().row, one.sim.mass(0)};
  double k = 0;
  Poly::wetted_faces(view, body, 0.0, [&](double area, const V3& n, const V3&) {
    const double cd = n.x < 0 ? p.drag_coefficient * std::pow(-n.x, 3) : 0.0;
    k += 0.5 * p.water_density * area * (cd + p.skin_friction * std::pow(std::max(0.0, 1 - n.x * n.x), 1.5));
  });
  const double m = one.sim.mass(0), t_half = m / (k * U);  // s: U - v = U / 2
  CAPTURE(k);
  CAPTURE(t_half);
  double last = 0;
  bool monotone = true;
  const auto steps = static_cast<std::uint64_t>(t_half / one.sim.dt());
  for (std::uint64_t n = 0; n < steps; ++n) {
    one.sim.step();
    const double v = one.sim.velocity(0).x;
    monotone = monotone && v >= last && v < U;
    last = v;
  }
  const double t = double(one.sim.time());
  const double reference = U - U / (1 + k * U * t / m);
  CAPTURE(last);
  CAPTURE(reference);
  CHECK(monotone);
  CHECK(last == doctest::Approx(reference).epsilon(0.005));
}

TEST_CASE(
    "broken ice: floes drifting onto the cone load it in +x, nothing before they reach it, the same each run and "
    "backend") {
  // Every dilated floe starts inside its cell, behind the field's front, gap = 0.01 m before the
  // cone's widest radius over the floes' height, and drifts at U = 0.2 m/s with the current: no
  // load can come before gap / U = 0.05 s (Scenario::earliest_contact), nor before the first
  // floe's dilated core reaches the cone's mesh (t_touch below), and every sample before that is
  // exactly 0 (no pair, no force). Then the floes that meet the cone push it downstream: mean Fx
  // > 0, and they ride up (60 deg cone), pressing it down: mean Fz < 0.
  auto p = small("icedem_broken_cone_a");
  // Samples 1 ms apart: the first touch is a glancing bounce of a few ms (pi sqrt(m / kn) = 7 ms
  // for a 0.5 kg floe) after which the floe came back only 0.09 s later (measured), so 10 ms
  // samples may miss it.
  p.sample_every = 0.001;
  auto sim = Scenario::build<Config>(p);
  // The first touch, s: the wall meets a floe's core by its features (its faces, edges and
  // vertices against the mesh's), so a floe touches once the distance between its core and the
  // cone's triangles (test::core_mesh_distance, brute force over the feature pairs) falls to r.
  // Drifting at U, that distance shrinks by at most U per second: stepping by (distance - r) / U
  // never passes the touch (sphere tracing). Before this wall contact (vertex spheres only) the
  // touch came when a core vertex reached the smooth cone (0.1478 s); a cone seam meets a floe's
  // side first now.
  const auto set = Scenario::floes<Poly>(p, Scenario::field(p), Scenario::front(p) - p.field_length);
  const double r = Scenario::dilation(p);
  const auto cone = test::mesh_of(sim.wall_triangles(0));
  double t_touch = 1e9;
  for (Index i = 0; i < sim.size(); ++i) {
    const auto core = set.table.view().core(set.floes[i].row.core);
    double t = 0;
    for (int it = 0; it < 10000 && t < t_touch; ++it) {
      const V3 x = sim.position(i) + V3{p.drift_speed * t, 0, 0};
      const double gap = test::core_mesh_distance(core, x, sim.orientation(i), cone) - r;
      if (gap < 1e-9) break;
      t += gap / p.drift_speed;
    }
    t_touch = std::min(t_touch, t);
  }
  CAPTURE(t_touch);
  std::ostringstream log;
  const auto s = Scenario::run(sim, p, log);
  const auto rows = io::read_csv_rows_until(std::filesystem::path(p.output_dir) / "loads.csv", p.t_end);
  REQUIRE(rows.size() > 10);
  CAPTURE(s.first_contact);
  CAPTURE(s.mean_fx);
  CAPTURE(s.guard.summary());
  CHECK(s.guard.checks > rows.size());  // the guard's check at the start, then one per record
  CHECK(t_touch >= Scenario::earliest_contact(p));
  CHECK(s.first_contact >= t_touch);
  // The first bounce lasts several samples: the first load comes at the next sample or the one
  // after.
  CHECK(s.first_contact <= t_touch + 2 * p.sample_every);
  for (const auto& row : rows) {
    if (row[0] >= t_touch) break;
    CHECK(row[1] == 0.0);
    CHECK(row[2] == 0.0);
    CHECK(row[3] == 0.0);
  }
  CHECK(s.mean_fx > 0);
  CHECK(s.mean_fz < 0);
  // Determinism: the same input gives the same loads, byte for byte.
  const auto a = slurp(std::filesystem::path(p.output_dir) / "loads.csv");
  CHECK(!a.empty());
  CHECK(a == run_small<ICEDEM_TEST_BACKEND>("icedem_broken_cone_b", p.sample_every));
#if defined(ICEDEM_HAVE_OMP)
  // And OpenMP equals Serial: each pair's points summed in emission order, no atomics.
  CHECK(run_small<backends::Omp>("icedem_broken_cone_omp") == run_small<backends::Serial>("icedem_broken_cone_serial"));
#endif
  std::filesystem::remove_all(p.output_dir);
}
