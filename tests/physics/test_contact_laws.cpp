// SPDX-License-Identifier: MIT
// Contact laws in the step loop against analytic results: Hertz impact, restitution, incline.
#include "support/doctest_config.hpp"

#include "icedem/icedem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <tuple>
#include <type_traits>
#include <vector>

namespace {

using V3 = icedem::math::Vec3<double>;
using icedem::contact::Material;
using Hertz = icedem::contact::HertzMindlin<double>;
using Linear = icedem::contact::LinearSpringDashpot<double>;

template <class Law>
using LawPolicies = icedem::Policies<icedem::shapes::Sphere<double>, Law, icedem::bonds::NoBond<double>,
                                     icedem::integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;
template <class Law>
using LawSim = icedem::Simulation<LawPolicies<Law>>;

constexpr double pi = icedem::math::pi<double>;

/// Effective modulus of two elastic bodies, 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2, Pa
/// (Johnson 1985, Contact Mechanics, sec. 4.2).
double e_star_of(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}
/// Effective shear modulus of Mindlin's tangential compliance, 1/G* = (2-nu1)/G1 + (2-nu2)/G2
/// with G = E / (2 (1+nu)), Pa (Johnson 1985, sec. 7.2).
double g_star_of(const Material& a, const Material& b) {
  auto part = [](const Material& q) { return 2 * (2 - q.poisson_ratio) * (1 + q.poisson_ratio) / q.youngs_modulus; };
  return 1.0 / (part(a) + part(b));
}

/// |got - ref| < eps max(|got|, |ref|): doctest::Approx without its default absolute floor of
/// eps (scale 1), which would pass any two quantities far below 1 (durations, deflections).
doctest::Approx relative(double ref, double eps) { return doctest::Approx(ref).epsilon(eps).scale(0); }

double sphere_mass(const Material& m, double r) { return m.density * 4.0 / 3.0 * pi * r * r * r; }

Material with_restitution(Material m, double e) {
  m.restitution = e;  // e = 1: zero damping in both laws
  return m;
}

/// Hertz impact of two elastic bodies at approach speed v (Johnson 1985, eq. 11.24 and the
/// preceding maximum compression): duration 2.87 (m*^2 / (R* E*^2 v))^(1/5), s; maximum
/// compression (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), m; peak force 4/3 E* sqrt(R*) d^(3/2), N.
struct HertzImpact {
  double duration, max_compression, peak_force;
};
HertzImpact hertz_impact(double m_eff, double r_eff, double e_eff, double v) {
  const double t = 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * v), 0.2);
  const double d = std::pow(15.0 * m_eff * v * v / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
  return {t, d, 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(d, 1.5)};
}

/// Contact duration of the law at approach speed v, s: Hertz (above), or the undamped half
/// period pi sqrt(m*/kn) of the linear law with kn = 4 E* R* (linear_spring_dashpot.hpp).
template <class Law>
double contact_duration(double m_eff, double r_eff, double e_eff, double v) {
  if constexpr (std::is_same_v<Law, Hertz>) {
    return hertz_impact(m_eff, r_eff, e_eff, v).duration;
  } else {
    return pi * std::sqrt(m_eff / (4 * e_eff * r_eff));
  }
}

/// What one simulated collision gave.
struct Measured {
  double peak_force;   ///< largest contact force over the steps, N
  double duration;     ///< time with positive overlap, zero crossings interpolated linearly, s
  double restitution;  ///< separation speed / approach speed after the contact, -
};

/// One collision in a simulation: its overlap (m), contact force (N) and normal separation
/// speed (m/s, > 0 separating), read from the simulation.
struct Probe {
  std::function<double()> overlap, force, speed;
  double v_approach;
};

/// Steps until every probe's overlap has been positive and is negative again, then 5 steps more
/// (apart, no force may act).
template <class Sim>
std::vector<Measured> run_collisions(Sim& sim, const std::vector<Probe>& probes) {
  const std::size_t n = probes.size();
  const double dt = sim.dt();
  std::vector<double> peak(n, 0), t_in(n, -1), t_out(n, -1), h_prev(n);
  std::vector<bool> touched(n, false), done(n, false);
  for (std::size_t k = 0; k < n; ++k) h_prev[k] = probes[k].overlap();
  std::size_t left = n;
  for (std::uint64_t s = 0; s < 200000 && left > 0; ++s) {
    sim.step();
    for (std::size_t k = 0; k < n; ++k) {
      if (done[k]) continue;
      const double h = probes[k].overlap();
      peak[k] = std::max(peak[k], probes[k].force());
      if (!touched[k] && h > 0) {
        touched[k] = true;
        t_in[k] = sim.time() - dt * h / (h - h_prev[k]);
      }
      if (touched[k] && h <= 0 && h_prev[k] > 0) {
        t_out[k] = sim.time() - dt * h / (h - h_prev[k]);
        done[k] = true;
        --left;
      }
      h_prev[k] = h;
    }
  }
  REQUIRE(left == 0);
  sim.run(5);
  std::vector<Measured> out;
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(probes[k].force() == 0.0);
    out.push_back({peak[k], t_out[k] - t_in[k], probes[k].speed() / probes[k].v_approach});
  }
  return out;
}

/// Pairs of equal spheres of radius r, one pair per speed, colliding head on along x, each pair
/// 3 steps of travel apart and 10 r from the next pair.
template <class Law>
std::vector<Measured> pair_collisions(const Material& mat, double r, const std::vector<double>& speeds, double dt) {
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.dt = dt;
  s.skin = 0.2 * r;
  LawSim<Law> sim(s);
  const unsigned ice = sim.add_material(mat);
  std::vector<Probe> probes;
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    const double v = speeds[k], gap = 3 * v * dt, y = 10 * r * double(k);
    const icedem::Index i = sim.add_element({-r - gap / 2, y, 0}, r, ice, {v / 2, 0, 0});
    const icedem::Index j = sim.add_element({r + gap / 2, y, 0}, r, ice, {-v / 2, 0, 0});
    probes.push_back({[&sim, i, j, r] { return 2 * r - icedem::math::norm(sim.position(j) - sim.position(i)); },
                      [&sim, i] { return icedem::math::norm(sim.force(i)); },
                      [&sim, i, j] { return sim.velocity(j).x - sim.velocity(i).x; }, v});
  }
  sim.initialize();
  return run_collisions(sim, probes);
}

/// Grid of nu x nv squares, each split into 2 triangles, spanning origin + [0, lu] u + [0, lv] v;
/// (u x v) is the side the elements are on. Square (i, j) gives triangle 2 (j nu + i) below its
/// diagonal from (i, j) to (i+1, j+1) and triangle 2 (j nu + i) + 1 above it.
icedem::geometry::TriangleMesh plane_grid(const V3& origin, const V3& u, const V3& v, double lu, double lv, int nu,
                                          int nv) {
  icedem::geometry::TriangleMesh m;
  m.name = "plane_grid";
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) m.vertices.push_back(origin + u * (lu * i / nu) + v * (lv * j / nv));
  auto id = [&](int i, int j) { return static_cast<icedem::Index>(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

/// The plane z = 0 over [-0.05, 0.05]^2 m as 4 x 4 squares (32 triangles, grid step 0.025 m).
icedem::geometry::TriangleMesh floor_grid() {
  return plane_grid({-0.05, -0.05, 0}, {1, 0, 0}, {0, 1, 0}, 0.1, 0.1, 4, 4);
}

/// One sphere of radius r per hit point, falling along -z at speed v onto the floor grid, each
/// 3 steps of travel above it (the hits are far enough apart not to touch each other).
template <class Law>
std::vector<Measured> wall_collisions(const Material& ball, const Material& wall, double r, double v, double dt,
                                      const std::vector<V3>& hits) {
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.dt = dt;
  s.skin = 0.2 * r;
  LawSim<Law> sim(s);
  const unsigned b = sim.add_material(ball);
  const unsigned w = sim.add_material(wall);
  std::vector<Probe> probes;
  for (const V3& hit : hits) {
    const icedem::Index i = sim.add_element({hit.x, hit.y, r + 3 * v * dt}, r, b, {0, 0, -v});
    probes.push_back({[&sim, i, r] { return r - sim.position(i).z; },
                      [&sim, i] { return icedem::math::norm(sim.force(i)); }, [&sim, i] { return sim.velocity(i).z; },
                      v});
  }
  sim.add_wall(floor_grid(), w);
  sim.initialize();
  return run_collisions(sim, probes);
}

}  // namespace

TYPE_TO_STRING(icedem::contact::HertzMindlin<double>);
TYPE_TO_STRING(icedem::contact::LinearSpringDashpot<double>);

TEST_CASE("Hertz head-on impact of two equal spheres: peak force and duration (Johnson 1985, eq. 11.24)") {
  const Material ice = with_restitution(icedem::contact::sea_ice(), 1.0);
  const double r = 0.01;
  const double m = sphere_mass(ice, r);
  for (const double v : {0.5, 2.0}) {
    CAPTURE(v);
    // Two equal spheres: m* = m/2, R* = r/2, E* = E / (2 (1 - nu^2)).
    const HertzImpact ref = hertz_impact(m / 2, r / 2, e_star_of(ice, ice), v);
    const Measured got = pair_collisions<Hertz>(ice, r, {v}, ref.duration / 200).at(0);
    // 2 % (brief); e = 1 has no damping, so the collision also returns all the speed (0.5 %).
    CHECK(got.peak_force == relative(ref.peak_force, 0.02));
    CHECK(got.duration == relative(ref.duration, 0.02));
    CHECK(got.restitution == relative(1.0, 0.005));
    MESSAGE("pair v=" << v << " peak " << got.peak_force << " / " << ref.peak_force << ", duration " << got.duration
                      << " / " << ref.duration << ", e " << got.restitution);
  }
}

TEST_CASE("Hertz impact of a sphere on a triangulated flat wall: one contact on faces, edges and vertices") {
  // Ice ball on steel: m* = m, R* = r (flat wall), E* from both materials.
  const Material ice = with_restitution(icedem::contact::sea_ice(), 1.0);
  const Material steel = with_restitution(icedem::contact::steel(), 1.0);
  const double r = 0.01, v = 1.0;
  const HertzImpact ref = hertz_impact(sphere_mass(ice, r), r, e_star_of(ice, steel), v);
  // Inside a face, on a grid line (2 triangles), on a diagonal (2 triangles), on an inner vertex
  // shared by 6 triangles and on a vertex at the wall's edge: a shared point must give one
  // contact, so a double-counted edge or vertex would show as 2x to 6x the Hertz peak.
  const std::vector<V3> hits{{-0.03, -0.04, 0}, {0.0125, -0.025, 0}, {-0.0125, 0.0375, 0}, {0, 0, 0}, {0.05, 0.025, 0}};
  const std::vector<Measured> got = wall_collisions<Hertz>(ice, steel, r, v, ref.duration / 200, hits);
  for (std::size_t k = 0; k < hits.size(); ++k) {
    CAPTURE(hits[k].x);
    CAPTURE(hits[k].y);
    CHECK(got[k].peak_force == relative(ref.peak_force, 0.02));
    CHECK(got[k].duration == relative(ref.duration, 0.02));
    CHECK(got[k].restitution == relative(1.0, 0.005));
    MESSAGE("wall at (" << hits[k].x << ", " << hits[k].y << ") peak " << got[k].peak_force << " / " << ref.peak_force
                        << ", duration " << got[k].duration << " / " << ref.duration << ", e " << got[k].restitution);
  }
}

// Regression: WallPass::shadowed (engine/wall_pass.hpp) once let a face contact and the edge
// contact of its coplanar neighbour both act within ~14 um of the shared edge on the side of the
// higher-index triangle (twice the Hertz force).
TEST_CASE("a sphere just off a shared edge of a flat wall feels one Hertz contact") {
  const Material ice = with_restitution(icedem::contact::sea_ice(), 1.0);
  const Material steel = with_restitution(icedem::contact::steel(), 1.0);
  const double r = 0.01;
  // 1 um to either side of a diagonal (square [0, 0.025]^2: lower triangle 2k, upper 2k + 1) and
  // of a grid line (y = 0, between squares of rows 1 and 2).
  const std::vector<V3> points{
      {0.0125 + 1e-6, 0.0125 - 1e-6, 0}, {0.0125 - 1e-6, 0.0125 + 1e-6, 0}, {0.0125, -1e-6, 0}, {0.0125, 1e-6, 0}};
  SUBCASE("static overlap") {
    // Sphere on a flat: F = 4/3 E* sqrt(r) d^(3/2) (Johnson 1985, eq. 4.23); 1e-9 (round-off).
    const double d = 1e-5;
    const double ref = 4.0 / 3.0 * e_star_of(ice, steel) * std::sqrt(r) * std::pow(d, 1.5);
    for (const V3& p : points) {
      CAPTURE(p.x);
      CAPTURE(p.y);
      icedem::Settings<double> s;
      s.gravity = {0, 0, 0};
      s.dt = 1e-7;
      LawSim<Hertz> sim(s);
      const unsigned b = sim.add_material(ice);
      const unsigned w = sim.add_material(steel);
      sim.add_element({p.x, p.y, r - d}, r, b);
      sim.prescribe(0, true, true);
      sim.add_wall(floor_grid(), w);
      sim.initialize();
      CHECK(sim.force(0).z == relative(ref, 1e-9));
      CHECK(sim.wall_load(0).force.z == relative(-ref, 1e-9));
    }
  }
  SUBCASE("impact") {
    const HertzImpact ref = hertz_impact(sphere_mass(ice, r), r, e_star_of(ice, steel), 1.0);
    for (const V3& p : points) {
      CAPTURE(p.x);
      CAPTURE(p.y);
      const Measured got = wall_collisions<Hertz>(ice, steel, r, 1.0, ref.duration / 200, {p}).at(0);
      CHECK(got.peak_force == relative(ref.peak_force, 0.02));
    }
  }
}

// Regression: Simulation::choose_time_step once took the linear law's critical step from each
// element against its own kind only (m* = m/2, ice-ice E*); a sphere on a steel wall has m* = m
// and twice the E*, so dt_safety = 0.95 gave omega dt = 2.68 > 2: unstable Verlet.
TEST_CASE("linear law: a sphere held against a steel wall stays bounded at 0.95 x the accepted step") {
  // Undamped oscillator about the static overlap d_eq = F / kn: Verlet keeps the amplitude of a
  // start from rest exactly while omega dt < 2 (x_n = A cos(n theta), cos theta = 1 -
  // (omega dt)^2 / 2), and it grows without bound above; reference: the initial amplitude, 1 %.
  const Material ice = with_restitution(icedem::contact::sea_ice(), 1.0);
  const Material steel = with_restitution(icedem::contact::steel(), 1.0);
  const double r = 0.01, push = 1.0;  // N, toward the wall
  const double d_eq = push / (4 * e_star_of(ice, steel) * r);
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.dt_safety = 0.95;
  LawSim<Linear> sim(s);
  const unsigned b = sim.add_material(ice);
  const unsigned w = sim.add_material(steel);
  sim.add_element({-0.03, -0.04, r - 1.5 * d_eq}, r, b);
  sim.set_external_force(0, {0, 0, -push});
  sim.add_wall(floor_grid(), w);
  sim.initialize();
  double amplitude = 0;
  for (int k = 0; k < 500; ++k) {
    sim.step();
    amplitude = std::max(amplitude, std::abs(r - sim.position(0).z - d_eq));
  }
  CHECK(amplitude <= 0.5 * d_eq * 1.01);
  MESSAGE("dt " << sim.dt() << " s, amplitude " << amplitude / (0.5 * d_eq) << " x the initial one");
}

TEST_CASE_TEMPLATE_DEFINE("restitution: measured coefficient equals the set value at two impact speeds", Law,
                          restitution_matrix) {
  // The damping of both laws is solved so that the reduced collision returns e exactly and is
  // independent of speed (Tsuji et al. 1992, Powder Technol. 71, for Hertz; the damped linear
  // oscillator for the spring-dashpot). Reference: the set e, 2 % (brief), at 0.2 and 4 m/s,
  // both pairs in one run with dt = 1/200 of the shorter contact.
  const double r = 0.01;
  for (const double e : {0.3, 0.5, 0.9}) {
    CAPTURE(e);
    const Material ice = with_restitution(icedem::contact::sea_ice(), e);
    const double dt = contact_duration<Law>(sphere_mass(ice, r) / 2, r / 2, e_star_of(ice, ice), 4.0) / 200;
    const std::vector<Measured> got = pair_collisions<Law>(ice, r, {0.2, 4.0}, dt);
    for (const Measured& g : got) CHECK(g.restitution == relative(e, 0.02));
    // Velocity independence: the two speeds differ by a factor of 20 and agree within 0.5 %.
    CHECK(got[0].restitution == relative(got[1].restitution, 0.005));
    MESSAGE("e=" << e << " measured " << got[0].restitution << " at 0.2 m/s, " << got[1].restitution << " at 4 m/s");
  }
}
TEST_CASE_TEMPLATE_APPLY(
    restitution_matrix,
    std::tuple<icedem::contact::HertzMindlin<double>, icedem::contact::LinearSpringDashpot<double>>);

TEST_CASE_TEMPLATE_DEFINE("restitution on a wall equals the set pair value", Law, wall_restitution_matrix) {
  // Same reduced collision with m* = m, R* = r; reference: the set_pair value, 2 %. The materials
  // themselves are elastic (e = 1), so only the ice-steel pair carries damping.
  const Material ice = with_restitution(icedem::contact::sea_ice(), 1.0);
  const Material steel = with_restitution(icedem::contact::steel(), 1.0);
  const double r = 0.01, v = 1.0;
  for (const double e : {0.3, 0.9}) {
    CAPTURE(e);
    icedem::Settings<double> s;
    s.gravity = {0, 0, 0};
    s.dt = contact_duration<Law>(sphere_mass(ice, r), r, e_star_of(ice, steel), v) / 200;
    s.skin = 0.2 * r;
    LawSim<Law> sim(s);
    const unsigned b = sim.add_material(ice);
    const unsigned w = sim.add_material(steel);
    sim.set_pair(b, w, 0.1, e);
    sim.add_element({0.018, 0.006, r + 3 * v * s.dt}, r, b, {0, 0, -v});
    sim.add_wall(floor_grid(), w);
    sim.initialize();
    const Measured got =
        run_collisions(sim, {{[&] { return r - sim.position(0).z; }, [&] { return icedem::math::norm(sim.force(0)); },
                              [&] { return sim.velocity(0).z; }, v}})
            .at(0);
    CHECK(got.restitution == relative(e, 0.02));
    MESSAGE("wall e=" << e << " measured " << got.restitution);
  }
}
TEST_CASE_TEMPLATE_APPLY(
    wall_restitution_matrix,
    std::tuple<icedem::contact::HertzMindlin<double>, icedem::contact::LinearSpringDashpot<double>>);

namespace {

/// One sphere with locked rotation on a triangulated plane inclined at theta about the y axis.
struct InclineRun {
  double tan_theta;
  std::vector<double> v_along;  ///< velocity along the down-slope direction at each requested time, m/s
  double max_speed_after;       ///< largest |v| after t_settle, m/s
  double travel;                ///< distance along the slope at the end, m
  double deflection;            ///< static tangential spring deflection m g sin(theta) / kt, m
};

/// One plane and one sphere per slope, side by side 0.1 m apart in y, in one run under gravity
/// 9.81 m/s^2; the ice-steel pair has friction mu and restitution 0.3 (set_pair).
template <class Law>
std::vector<InclineRun> inclines(const std::vector<double>& tan_theta, const std::vector<double>& start_along,
                                 double mu, double t_settle, const std::vector<double>& times) {
  const double r = 0.01, g = 9.81;
  const Material ice = with_restitution(icedem::contact::sea_ice(), 1.0);
  const Material steel = with_restitution(icedem::contact::steel(), 1.0);
  icedem::Settings<double> set;
  set.gravity = {0, 0, -g};
  set.dt = 1e-5;  // >= 130 steps per normal oscillation of the resting contact (either law)
  set.skin = 0.2 * r;
  LawSim<Law> sim(set);
  const unsigned b = sim.add_material(ice);
  const unsigned w = sim.add_material(steel);
  sim.set_pair(b, w, mu, 0.3);

  const double m = sphere_mass(ice, r);
  std::vector<InclineRun> out;
  std::vector<V3> down, start;
  for (std::size_t k = 0; k < tan_theta.size(); ++k) {
    const double theta = std::atan(tan_theta[k]);
    const V3 s_dir{std::cos(theta), 0, -std::sin(theta)};  // down the slope
    const V3 n_dir{std::sin(theta), 0, std::cos(theta)};   // s x y, out of the plane
    const V3 centre{0, 0.1 * double(k), 0};
    // 0.2 m down the slope x 0.06 m across in 10 x 3 squares (60 triangles, grid lines every
    // 0.02 m): a sliding sphere crosses grid lines and diagonals.
    sim.add_wall(plane_grid(centre + s_dir * -0.1 + V3{0, -0.03, 0}, s_dir, {0, 1, 0}, 0.2, 0.06, 10, 3), w);
    // At rest at the static overlap under m g cos(theta), so the normal contact starts in
    // equilibrium, start_along[k] down the slope from the plane's centre (-0.063 m: inside a
    // face, 3 mm from the nearest grid line and 2 mm from a diagonal; -0.06 m: on a grid line).
    const double fn = m * g * std::cos(theta);
    double d0, kt;
    if constexpr (std::is_same_v<Law, Hertz>) {
      d0 = std::pow(fn / (4.0 / 3.0 * e_star_of(ice, steel) * std::sqrt(r)), 2.0 / 3.0);
      kt = 8 * g_star_of(ice, steel) * std::sqrt(r * d0);  // Mindlin 1949 (Johnson 1985, sec. 7.2)
    } else {
      d0 = fn / (4 * e_star_of(ice, steel) * r);
      kt = 2.0 / 7.0 * 4 * e_star_of(ice, steel) * r;  // kt = (2/7) kn (material.hpp default)
    }
    const V3 x0 = centre + s_dir * start_along[k] + V3{0, 0.004, 0} + n_dir * (r - d0);
    const icedem::Index i = sim.add_element(x0, r, b);
    sim.prescribe(i, false, true);  // rotation locked: w = 0 throughout
    down.push_back(s_dir);
    start.push_back(x0);
    out.push_back({tan_theta[k], {}, 0, 0, m * g * std::sin(theta) / kt});
  }
  sim.initialize();
  for (const double t_end : times) {
    while (sim.time() < t_end - 0.5 * set.dt) {
      sim.step();
      if (sim.time() > t_settle)
        for (std::size_t k = 0; k < out.size(); ++k)
          out[k].max_speed_after = std::max(out[k].max_speed_after, icedem::math::norm(sim.velocity(icedem::Index(k))));
    }
    for (std::size_t k = 0; k < out.size(); ++k)
      out[k].v_along.push_back(icedem::math::dot(sim.velocity(icedem::Index(k)), down[k]));
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    CHECK(icedem::math::norm(sim.spin(icedem::Index(k))) == 0.0);  // the prescribed rotation stays locked
    out[k].travel = icedem::math::dot(sim.position(icedem::Index(k)) - start[k], down[k]);
  }
  return out;
}

}  // namespace

TEST_CASE_TEMPLATE_DEFINE("incline with locked rotation: sticks for tan(theta) < mu, slides at g (sin - mu cos)", Law,
                          incline_matrix) {
  const double mu = 0.3, g = 9.81;
  // tan(theta) / mu = 0.4 and 0.9 stick, 1.5 and 3 slide, all from inside a face, in one run.
  const std::vector<InclineRun> runs =
      inclines<Law>({0.4 * mu, 0.9 * mu, 1.5 * mu, 3.0 * mu}, {-0.063, -0.063, -0.063, -0.063}, mu, 0.02, {0.02, 0.06});
  for (const InclineRun& run : runs) {
    CAPTURE(run.tan_theta);
    const double theta = std::atan(run.tan_theta);
    if (run.tan_theta < mu) {
      // Static Coulomb friction holds the sphere: after the tangential spring has settled
      // (0.02 s, ~15 periods) |v| stays below 1e-9 m/s (a slide would reach ~0.1 m/s here).
      CHECK(run.max_speed_after < 1e-9);
      // Below tan(theta) = mu / 2 the spring's dynamic overshoot (at most twice the static load)
      // stays below mu Fn, so nothing slips and the sphere rests at the static deflection of the
      // tangential spring (2 %); closer to mu it may slip a little while settling, less than 1e-3 r.
      if (run.tan_theta < 0.5 * mu) {
        CHECK(run.travel == relative(run.deflection, 0.02));
      } else {
        CHECK(run.travel >= run.deflection * (1 - 0.02));
        CHECK(run.travel < 1e-5);
      }
      MESSAGE("stick tan=" << run.tan_theta << " max |v| after settling " << run.max_speed_after << " m/s, travel "
                           << run.travel << " m, static deflection " << run.deflection << " m");
    } else {
      // Block sliding on an incline with Coulomb friction: a = g (sin theta - mu cos theta), from
      // the velocity gain between 0.02 s and 0.06 s and from v(0.06 s) = a t; 2 % (brief).
      const double a_ref = g * (std::sin(theta) - mu * std::cos(theta));
      const double a = (run.v_along[1] - run.v_along[0]) / 0.04;
      CHECK(a == relative(a_ref, 0.02));
      CHECK(run.v_along[1] == relative(a_ref * 0.06, 0.02));
      MESSAGE("slide tan=" << run.tan_theta << " a " << a << " / " << a_ref << " m/s^2, v(0.06 s) " << run.v_along[1]
                           << " / " << a_ref * 0.06 << " m/s");
    }
  }
}
TEST_CASE_TEMPLATE_APPLY(
    incline_matrix, std::tuple<icedem::contact::HertzMindlin<double>, icedem::contact::LinearSpringDashpot<double>>);

// Regression: wall-contact history used to be kept per triangle, so a resting contact on a
// shared grid line passing to its coplanar neighbour restarted its tangential spring and the
// sphere crept one deflection further (16 % with the linear law). The history now follows the
// contact onto the neighbouring triangle (WallPass, engine/wall_pass.hpp).
TEST_CASE_TEMPLATE_DEFINE("incline: a sphere resting on a shared grid line rests at the plane's static deflection", Law,
                          incline_grid_line_matrix) {
  const double mu = 0.3;
  // Same slope (tan = 0.4 mu) from inside a face and from a grid line, in one run; reference:
  // the static deflection m g sin(theta) / kt of a plane, 2 %.
  const std::vector<InclineRun> runs = inclines<Law>({0.4 * mu, 0.4 * mu}, {-0.063, -0.06}, mu, 0.02, {0.06});
  for (const InclineRun& run : runs) {
    CHECK(run.max_speed_after < 1e-9);
    CHECK(run.travel == relative(run.deflection, 0.02));
    MESSAGE("travel " << run.travel << " m, static deflection " << run.deflection << " m");
  }
}
TEST_CASE_TEMPLATE_APPLY(
    incline_grid_line_matrix,
    std::tuple<icedem::contact::HertzMindlin<double>, icedem::contact::LinearSpringDashpot<double>>);

// The damping ratio each law reports for the step loop, against its own force: linearised
// about an overlap d, zeta = C / (2 sqrt(m* k)) with k = dFn/dd and C = dFn/d(approach speed),
// both by central differences of the law's normal force. Hertz: zeta is the same at every
// overlap (k = 1.5 K d^(1/2), C = c sqrt(m* K) d^(1/4)); linear: c / 2. (Not -ln e / sqrt(pi^2
// + ln^2 e) of the damped linear oscillator: the laws forbid attraction, so a contact ends when
// its force does, before the overlap closes, and a given e needs more c: zeta = 50 at e = 1e-4.)
TEST_CASE_TEMPLATE_DEFINE("contact law: the damping ratio it reports is its force's, at every overlap", Law,
                          damping_ratio_matrix) {
  Material ice = icedem::contact::sea_ice();
  for (const double e : {0.9, 0.3, 1e-4}) {
    ice.restitution = e;
    // The law's own constants of the pair: E* (and G*) of ice on ice, friction 0.3, the damping
    // that reproduces e (Law::damping_for_restitution).
    const auto pm = Law::mix(ice, ice, {.friction = 0.3, .restitution = e});
    const double r_star = 0.01, m_star = 2e-3;  // m, kg
    auto fn = [&](double d, double approach) {
      typename Law::History h{};
      const icedem::contact::ContactGeometry<double> g{{1, 0, 0}, d, r_star, m_star};
      // The normal force pushes i away from j: -x on i (ContactForce acts on i).
      return icedem::contact::ContactForce<double>(Law{}(pm, g, {{-approach, 0, 0}, {}}, h, 1e-7)).normal_force;
    };
    for (const double d : {1e-6, 1e-5, 1e-4}) {
      const double v = 1e-3;  // m/s: the dashpot keeps fn > 0 (no clamp) at these overlaps
      const double k = (fn(d * (1 + 1e-4), 0) - fn(d * (1 - 1e-4), 0)) / (2e-4 * d);
      const double c = (fn(d, 2 * v) - fn(d, 0)) / (2 * v);
      const double zeta = c / (2 * std::sqrt(m_star * k));
      CHECK(Law::damping_ratio(pm) == doctest::Approx(zeta).epsilon(1e-3));
    }
  }
}
TEST_CASE_TEMPLATE_APPLY(
    damping_ratio_matrix,
    std::tuple<icedem::contact::HertzMindlin<double>, icedem::contact::LinearSpringDashpot<double>>);

// A heavily damped contact needs a shorter step (issue 15: ice_restitution = 1e-4 blew up a
// sheet at the undamped step): the linear law's critical step is 2 sqrt(m* / kn) (sqrt(1 +
// zeta^2) - zeta) (Hughes 1987, sec. 9.1), about 1 / (2 zeta) = 0.01 of the undamped one at
// e = 1e-4 (zeta = 50: the dashpot alone, m* v' = -C v, is stable for dt < 2 m* / C); two
// spheres pressed together by constant forces creep to their static overlap at 0.95 of it.
TEST_CASE("contact law: a damped contact shortens the critical step, and the pair is stable below it") {
  Material ice = icedem::contact::sea_ice();
  ice.restitution = 1e-4;
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.dt_safety = 0.95;
  LawSim<Linear> sim(s);
  const unsigned m = sim.add_material(ice);
  const double r = 0.01, f = 1.0;  // m, N
  const auto a = sim.add_element({0, 0, 0}, r, m, {0.01, 0, 0});
  const auto b = sim.add_element({2 * r, 0, 0}, r, m, {-0.01, 0, 0});
  sim.set_external_force(a, {f, 0, 0});
  sim.set_external_force(b, {-f, 0, 0});
  sim.initialize();
  const double mass = sim.mass(a), m_star = mass / 2;
  const double kn = 4 * e_star_of(ice, ice) * r / 2;  // 4 E* R*, R* = r / 2
  const double zeta = Linear::damping_for_restitution(1e-4) / 2;
  const double undamped = 2 * std::sqrt(m_star / kn);
  CHECK(sim.critical_time_step() == doctest::Approx(undamped * (std::sqrt(1 + zeta * zeta) - zeta)).epsilon(1e-6));
  CHECK(sim.critical_time_step() < 0.011 * undamped);
  // Overdamped, the pair creeps to the overlap f / kn at the slow rate omega / (2 zeta): 20000
  // steps of 0.019 / omega are 380 / omega, e^-3.8 = 2 % of the way left. Unstable, the fast
  // mode (rate 2 zeta omega) would grow by orders of magnitude within a few hundred steps.
  double fastest = 0;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    fastest = std::max(fastest, std::abs(sim.velocity(b).x - sim.velocity(a).x));
  }
  const double overlap = 2 * r - (sim.position(b).x - sim.position(a).x);
  CHECK(overlap == doctest::Approx(f / kn).epsilon(0.05));
  CHECK(fastest <= 0.02 * (1 + 1e-9));  // never faster than the starting approach
}
