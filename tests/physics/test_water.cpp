// SPDX-License-Identifier: MIT
// Water on single spheres against closed-form results: floating draft, terminal velocity, current, spin-down.
#include "support/doctest_config.hpp"

#include "icedem/icedem.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using T = double;
using V3 = icedem::math::Vec3<T>;
using P = icedem::Policies<icedem::shapes::Sphere<T>, icedem::contact::HertzMindlin<T>, icedem::bonds::NoBond<T>,
                           icedem::integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;
constexpr T pi = 3.14159265358979323846;
constexpr T g = 9.81;        // m/s^2
constexpr T rho_w = 1025.0;  // sea water, kg/m^3
constexpr T radius = 0.05;   // m
constexpr T dt = 5e-4;       // s

/// Settings with water at `level` (m) and the given drag and moment coefficients; no walls, so
/// only gravity and water act.
icedem::Settings<T> water_settings(T level, T cd, T cm) {
  icedem::Settings<T> s;
  s.dt = dt;
  s.gravity = {0, 0, -g};
  s.water.enabled = true;
  s.water.level = level;
  s.water.density = rho_w;
  s.water.drag_coefficient = cd;
  s.water.moment_coefficient = cm;
  return s;
}

/// Material of density rho (kg/m^3). No contact occurs; the soft contact modulus only keeps the
/// Rayleigh step of a 5 cm sphere (6.1e-4 s at 500 kg/m^3) above dt, and e = 1 keeps a dashpot
/// that never acts from shortening it (by 0.64 at e = 0.3).
icedem::contact::Material of_density(T rho) {
  auto m = icedem::contact::sea_ice();
  m.density = rho;
  m.youngs_modulus = 1e8;
  m.restitution = 1.0;
  return m;
}

/// Draft h of a floating sphere, m: root of pi h^2 (3r - h) / 3 = (rho_s / rho_w) 4/3 pi r^3 on
/// [0, 2r] by bisection (the cap volume grows monotonically with h; Archimedes).
T floating_draft(T r, T rho_s) {
  const T target = rho_s / rho_w * 4.0 / 3.0 * pi * r * r * r;
  T lo = 0, hi = 2 * r;
  for (int k = 0; k < 200; ++k) {
    const T h = 0.5 * (lo + hi);
    (pi * h * h * (3 * r - h) / 3 < target ? lo : hi) = h;
  }
  return 0.5 * (lo + hi);
}

T norm(const V3& a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }

}  // namespace

TEST_CASE("a floating sphere settles at the draft of Archimedes' spherical cap") {
  struct Case {
    T rho_s, level;
  };
  // Sea ice (draft 1.58 r) and a light body (draft below r) at two water levels.
  for (const Case c : {Case{910.0, 0.3}, Case{500.0, -0.2}}) {
    CAPTURE(c.rho_s);
    CAPTURE(c.level);
    const T h = floating_draft(radius, c.rho_s);
    const T z_eq = c.level + radius - h;
    // A large drag coefficient damps the heave: quadratic drag lets the amplitude decay only as
    // 1/t, so Cd = 200 brings it below 0.1 % of r within 4 s.
    icedem::Simulation<P> sim(water_settings(c.level, 200.0, 0.01));
    const auto mat = sim.add_material(of_density(c.rho_s));
    sim.add_element({0, 0, c.level + radius}, radius, mat);  // released touching the surface
    sim.initialize();
    sim.run(6000);  // 3 s: settled
    T sum = 0, worst = 0;
    const int n = 2000;  // the last second
    for (int k = 0; k < n; ++k) {
      sim.step();
      const T e = sim.position(0).z - z_eq;
      sum += e;
      worst = std::max(worst, std::abs(e));
    }
    MESSAGE("rho_s = " << c.rho_s << ": draft h/r = " << h / radius << ", settled |z - z_eq| <= " << worst / radius
                       << " r, mean " << sum / n / radius << " r");
    CHECK(worst < 0.005 * radius);
    CHECK(std::abs(sum / n) < 0.0005 * radius);
    CHECK(std::abs(sim.velocity(0).z) < 1e-2 * std::sqrt(g * radius));
    // Only heave: buoyancy and gravity act along z.
    CHECK(sim.position(0).x == 0.0);
    CHECK(sim.position(0).y == 0.0);
  }
}

TEST_CASE("a sinking sphere follows the quadratic drag law to its terminal velocity") {
  const T rho_s = 2500.0, cd = 0.5;
  // m dv/dt = (rho_s - rho_w) V g - 1/2 rho_w Cd pi r^2 v^2 with V = 4/3 pi r^3:
  // v_t = sqrt(8 r g (rho_s - rho_w) / (3 rho_w Cd)), v(t) = v_t tanh(g' t / v_t), g' = g (1 - rho_w/rho_s).
  const T v_t = std::sqrt(8 * radius * g * (rho_s - rho_w) / (3 * rho_w * cd));
  const T g_eff = g * (1 - rho_w / rho_s);
  icedem::Simulation<P> sim(water_settings(0.0, cd, 0.01));
  const auto mat = sim.add_material(of_density(rho_s));
  sim.add_element({0, 0, -1.0}, radius, mat);
  sim.initialize();
  sim.run(600);  // 0.3 s, about one time constant v_t / g'
  const T v_mid = -v_t * std::tanh(g_eff * sim.time() / v_t);
  MESSAGE("v(" << sim.time() << " s) = " << sim.velocity(0).z << " m/s, tanh law " << v_mid << " m/s");
  CHECK(std::abs(sim.velocity(0).z - v_mid) < 0.01 * v_t);
  sim.run(5400);  // 3 s in all: nine time constants
  MESSAGE("terminal velocity " << -sim.velocity(0).z << " m/s, drag law " << v_t << " m/s");
  CHECK(sim.position(0).z < -1.0 - radius);  // still submerged throughout
  CHECK(std::abs(-sim.velocity(0).z - v_t) < 0.01 * v_t);
  CHECK(sim.velocity(0).x == 0.0);
  CHECK(sim.velocity(0).y == 0.0);
}

TEST_CASE("a neutrally buoyant sphere at rest in a current is dragged along with it") {
  const T cd = 0.5;
  const V3 u{0.3, -0.4, 0.0};  // m/s, |u| = 0.5
  const T speed = norm(u);
  // Relative velocity s = u - v obeys ds/dt = -(D/m) |s| s, D/m = 3 rho_w Cd / (8 rho_s r), so
  // s(t) = u / (1 + (D/m) |u| t): the sphere accelerates along u and approaches it as 1/t.
  const T d_over_m = 3 * rho_w * cd / (8 * rho_w * radius);
  auto s = water_settings(0.0, cd, 0.01);
  s.water.current = u;
  icedem::Simulation<P> sim(s);
  const auto mat = sim.add_material(of_density(rho_w));
  sim.add_element({0, 0, -1.0}, radius, mat);
  sim.initialize();
  for (int k = 0; k < 4; ++k) {
    sim.run(1000);  // 0.5 s
    const T t = sim.time();
    const T expected = speed * (d_over_m * speed * t) / (1 + d_over_m * speed * t);
    const V3 v = sim.velocity(0);
    CAPTURE(t);
    MESSAGE("t = " << t << " s: |v| = " << norm(v) << " m/s, drag law " << expected << " m/s");
    CHECK(std::abs(norm(v) - expected) < 0.005 * expected);
    // Along the current: v x u vanishes, and nothing acts vertically.
    CHECK(std::abs(v.x * u.y - v.y * u.x) < 1e-9 * speed * norm(v));
    CHECK(v.x * u.x + v.y * u.y > 0.0);
    CHECK(std::abs(v.z) < 1e-9);
  }
}

TEST_CASE("a spinning submerged sphere spins down as the drag moment law predicts") {
  const T cm = 0.05;
  // I dw/dt = -1/2 rho_w Cm r^5 |w| w with I = 2/5 m r^2: dw/dt = -k w^2, k = rho_w Cm r^5 / (2 I),
  // w(t) = w0 / (1 + k w0 t); the axis stays fixed.
  const T rho_s = rho_w;  // neutrally buoyant: no translation
  const T inertia = 0.4 * rho_s * 4.0 / 3.0 * pi * std::pow(radius, 5);
  const T k = 0.5 * rho_w * cm * std::pow(radius, 5) / inertia;
  const V3 axis{1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0};
  const T w0 = 100.0;  // rad/s
  icedem::Simulation<P> sim(water_settings(0.0, 0.5, cm));
  const auto mat = sim.add_material(of_density(rho_s));
  sim.add_element({0, 0, -1.0}, radius, mat, {}, axis * w0);
  sim.initialize();
  for (int n = 0; n < 4; ++n) {
    sim.run(1000);  // 0.5 s
    const T t = sim.time();
    const T expected = w0 / (1 + k * w0 * t);
    const V3 w = sim.spin(0);
    CAPTURE(t);
    MESSAGE("t = " << t << " s: |w| = " << norm(w) << " rad/s, moment law " << expected << " rad/s");
    CHECK(std::abs(norm(w) - expected) < 1e-3 * expected);
    const V3 c = icedem::math::cross(w, axis);
    CHECK(norm(c) < 1e-12 * norm(w));
  }
  // Spinning in place costs no translation.
  CHECK(norm(sim.velocity(0)) < 1e-9);
}

TEST_CASE("a current set after initialize acts as one given in the settings, and a driven element takes a new speed") {
  // Reference 1: the same run with the current in Settings from the start; set_water_current
  // before initialize() must give it bit for bit (the current is read at every force
  // evaluation; initialize() makes the first, so a change after it acts one step later).
  const V3 u{0.3, -0.4, 0.0};
  auto s = water_settings(0.0, 0.5, 0.01);
  s.water.current = u;
  icedem::Simulation<P> given(s);
  given.add_element({0, 0, -1.0}, radius, given.add_material(of_density(rho_w)));
  given.initialize();
  s.water.current = {};
  icedem::Simulation<P> later(s);
  later.add_element({0, 0, -1.0}, radius, later.add_material(of_density(rho_w)));
  later.set_water_current(u);
  later.initialize();
  given.run(500);
  later.run(500);
  CHECK(later.velocity(0) == given.velocity(0));
  CHECK(later.position(0) == given.position(0));

  // Reference 2: a prescribed element ignores every force and moves at its set velocity, so
  // after n steps at v1 its position is x0 + n dt v1 (to rounding of the n additions).
  icedem::Simulation<P> driven(water_settings(0.0, 0.5, 0.01));
  const auto m = driven.add_material(of_density(500));
  const auto i = driven.add_element({0, 0, -1.0}, radius, m);
  driven.prescribe(i, true, false);
  driven.set_prescribed_velocity({-0.5, 0, 0});
  driven.initialize();
  CHECK(driven.velocity(i) == V3{-0.5, 0, 0});
  driven.run(100);
  driven.set_prescribed_velocity({0.2, 0, 0.1});
  driven.run(200);
  const V3 x = driven.position(i);
  CHECK(x.x == doctest::Approx(-0.5 * 100 * dt + 0.2 * 200 * dt).epsilon(1e-12));
  CHECK(x.y == 0.0);
  CHECK(x.z == doctest::Approx(-1.0 + 0.1 * 200 * dt).epsilon(1e-12));
  CHECK(driven.velocity(i) == V3{0.2, 0, 0.1});
}

TEST_CASE("a drive with free heave holds the horizontal velocity and lets the element fall") {
  // Prescribed translation with free_heave: x, y move at the set velocity whatever the forces,
  // z follows them. In gravity alone velocity Verlet integrates the fall exactly (constant
  // acceleration): z = z0 - g t^2 / 2, vz = -g t; x = x0 + vx t.
  icedem::Settings<T> s;
  s.dt = dt;
  s.gravity = {0, 0, -g};
  icedem::Simulation<P> sim(s);
  const auto m = sim.add_material(of_density(500));
  const auto a = sim.add_element({0, 0, 0}, radius, m);
  const auto b = sim.add_element({1, 0, 0}, radius, m);
  sim.prescribe(a, true, true, true);  // free heave
  sim.prescribe(b, true, true);        // held in all three
  sim.set_prescribed_velocity({0.3, -0.1, 0.7});
  sim.initialize();
  CHECK(sim.velocity(a) == V3{0.3, -0.1, 0});  // the set vertical component is not imposed
  CHECK(sim.velocity(b) == V3{0.3, -0.1, 0.7});
  sim.run(400);
  sim.set_prescribed_velocity({-0.2, 0, 5.0});  // a new drive speed keeps the fall
  sim.run(400);
  const double t = 800 * dt;
  CHECK(sim.position(a).x == doctest::Approx(0.3 * 400 * dt - 0.2 * 400 * dt).epsilon(1e-12));
  CHECK(sim.position(a).y == doctest::Approx(-0.1 * 400 * dt).epsilon(1e-12));
  CHECK(sim.position(a).z == doctest::Approx(-0.5 * g * t * t).epsilon(1e-10));
  CHECK(sim.velocity(a).z == doctest::Approx(-g * t).epsilon(1e-10));
  CHECK(sim.velocity(a).x == -0.2);
  CHECK(sim.position(b).z == doctest::Approx(0.7 * 400 * dt + 5.0 * 400 * dt).epsilon(1e-12));
}
