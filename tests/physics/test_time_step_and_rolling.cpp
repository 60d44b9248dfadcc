// SPDX-License-Identifier: MIT
// Time-step choice and refusal, bad set-up refused before work, rolling resistance deceleration.
#include "support/doctest_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "icedem/icedem.hpp"
#include "icedem/scenarios/ice_sheet.hpp"

namespace {

using namespace icedem;
using T = double;
using V3 = math::Vec3<T>;
using Bonded = Policies<shapes::Sphere<T>, contact::HertzMindlin<T>, bonds::ParallelBond<T>,
                        integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;

geometry::TriangleMesh floor_mesh() {
  return {"floor", {{-5, -5, 0}, {5, -5, 0}, {5, 5, 0}, {-5, 5, 0}}, {{0, 1, 2}, {0, 2, 3}}};
}

/// Two bonded ice spheres of radius r, E_b = 1 GPa.
Simulation<Bonded> bonded_pair(const Settings<T>& s, double r) {
  Simulation<Bonded> sim(s);
  const unsigned ice = sim.add_material(contact::sea_ice());
  sim.add_element({0, 0, 0}, r, ice);
  sim.add_element({2 * r, 0, 0}, r, ice);
  sim.set_bond_params({.modulus = 1e9,
                       .stiffness_ratio = 2.5,
                       .radius_multiplier = 1.0,
                       .tensile_strength = 1e6,
                       .shear_strength = 1e6});
  sim.add_bond(0, 1);
  return sim;
}

/// The ringing sheet of the stability tests: a 4-layer HCP sheet (216 spheres, 0.3 x 0.3 x
/// 0.15 m, r = 0.02 m) of unbreakable bonds (E_b = 144 MPa unless `bonds` says otherwise), small
/// velocities and spins from a fixed LCG stream, no contact damping (e = 1).
Simulation<Bonded> ringing_sheet(const Settings<T>& s, bonds::ParallelBond<T>::Params bonds) {
  Simulation<Bonded> sim(s);
  contact::Material ice = contact::sea_ice();
  ice.restitution = 1.0;
  const unsigned m = sim.add_material(ice);
  std::uint32_t state = 12345u;
  auto u = [&state] {  // fixed LCG stream in [-0.5, 0.5)
    state = state * 1664525u + 1013904223u;
    return double(state) / 4294967296.0 - 0.5;
  };
  for (const auto& q : scenarios::hcp_packing({0.3, 0.3, 0.15, 0.02}))
    sim.add_element({q.x, q.y, q.z}, 0.02, m, {1e-4 * u(), 1e-4 * u(), 1e-4 * u()},
                    {0.01 * u(), 0.01 * u(), 0.01 * u()});
  sim.set_bond_params(bonds);
  sim.bond_neighbours(1e-6);
  sim.initialize();
  return sim;
}
constexpr bonds::ParallelBond<T>::Params unbreakable{.modulus = 1.44e8,
                                                     .stiffness_ratio = 2.5,
                                                     .radius_multiplier = 1.0,
                                                     .tensile_strength = 1e15,
                                                     .shear_strength = 1e15};

}  // namespace

TEST_CASE("time step: automatic step is dt_safety x 2 / omega_max of the bonded network") {
  Settings<T> s;
  s.gravity = {0, 0, 0};
  const double r = 0.01;
  auto sim = bonded_pair(s, r);
  sim.initialize();
  // Normal modes of two equal spheres (mass m, I = 2/5 m r^2) joined by one parallel bond at
  // the contact point (arms r): stretch 2 kn A / m; shear with counter-rotation (u_j - u_i and
  // theta_i + theta_j, the other combination is a rigid rotation) ks A (2/m + 2 r^2 / I) =
  // 7 ks A / m; bending 2 kn I_b / I; twist 2 ks J / I. Velocity Verlet is stable for
  // dt < 2 / omega_max. Here 7 ks A / m = 2.8 kn A / m is the largest.
  const double m = 910.0 * 4.0 / 3.0 * math::pi<double> * r * r * r, inertia = 0.4 * m * r * r;
  const double a = math::pi<double> * r * r, kn = 1e9 / (2 * r), ks = kn / 2.5;
  const double i_b = math::pi<double> * std::pow(r, 4) / 4, j_b = 2 * i_b;
  const double lambda = std::max(
      {2 * kn * a / m, ks * a * (2 / m + 2 * r * r / inertia), 2 * kn * i_b / inertia, 2 * ks * j_b / inertia});
  CHECK(lambda == doctest::Approx(7 * ks * a / m).epsilon(1e-12));
  // The Hertz contact's Rayleigh time for ice (E = 1 GPa) is larger, so the bond sets dt.
  // Power iteration stops at a relative change of 1e-4 of the Rayleigh quotient.
  CHECK(sim.critical_time_step() == doctest::Approx(2 / std::sqrt(lambda)).epsilon(1e-4).scale(0));
  CHECK(sim.dt() == doctest::Approx(0.25 * sim.critical_time_step()).epsilon(1e-12).scale(0));
  CHECK(sim.time_step_limit().find("bonded network") != std::string::npos);
}

TEST_CASE("time step: a bonded HCP sheet is stable just below the critical step and diverges just above") {
  // The critical step is a prediction: velocity Verlet on the (linear, undamped) bonded lattice
  // stays bounded for dt < 2 / omega_max and grows exponentially above. A 4-layer HCP sheet
  // (216 spheres, 0.3 x 0.3 x 0.15 m, r = 0.02 m, E_b = 144 MPa) with small random velocities
  // and spins, no gravity, no water, unbreakable bonds: 3000 steps at 0.95 and 1.0 of it.
  auto total_energy_growth = [](double safety) {
    Settings<T> s;
    s.gravity = {0, 0, 0};
    s.dt_safety = safety;
    auto sim = ringing_sheet(s, unbreakable);
    REQUIRE(sim.size() == 216);
    auto energy = [&sim] {
      const auto e = sim.energies();
      return e.kinetic_translation + e.kinetic_rotation + e.bond + e.contact;
    };
    const double e0 = energy();
    double e_max = e0;
    for (int k = 0; k < 3000; ++k) {
      sim.step();
      if (k % 50 == 49) e_max = std::max(e_max, energy());
    }
    return e_max / e0;
  };
  const double below = total_energy_growth(0.95), at = total_energy_growth(1.0);
  MESSAGE("HCP sheet: max E / E0 = " << below << " at 0.95 dt_crit, " << at << " at dt_crit");
  // Bounded below: the shadow-energy oscillation of the top modes, (omega dt)^2 / 4 = 0.9 of
  // their potential energy at 0.95, stays within a factor 2.5 of E0 (measured 2.09).
  CHECK(below < 2.5);
  // Divergent at the estimate itself: the Rayleigh quotient never exceeds lambda_max, so the
  // estimate is never below the true critical step; with the first, the estimate lies within
  // 5 % above it (a Gershgorin-type bound was 48 % below).
  CHECK(at > 1e3);
}

TEST_CASE("time step: local damping alpha shortens the critical step by 1 / sqrt(1 + alpha)") {
  // Cundall's local damping (Potyondy & Cundall 2004, eq. 8) takes alpha |F| against the
  // velocity: a force that opposes the motion grows to (1 + alpha) F, so in those phases each
  // oscillator is (1 + alpha) times stiffer and velocity Verlet needs dt < 2 / (omega
  // sqrt(1 + alpha)). The HCP sheet of the test above with alpha = 0.7 (issue 15: a dry bonded
  // beam broke 415 bonds at 0.8 of the undamped step and none at 0.7) stays bounded at 0.95 of
  // the shortened step, which is 1.24 times too long without the factor.
  auto sheet = [](double alpha, double safety) {
    Settings<T> s;
    s.gravity = {0, 0, 0};
    s.dt_safety = safety;
    s.local_damping = alpha;
    return ringing_sheet(s, unbreakable);
  };
  const double undamped = sheet(0.0, 1.0).critical_time_step();
  auto damped = sheet(0.7, 0.95);
  CHECK(damped.critical_time_step() == doctest::Approx(undamped / std::sqrt(1.7)).epsilon(1e-12));
  CHECK(damped.time_step_limit().find("local damping") != std::string::npos);
  auto energy = [](const Simulation<Bonded>& sim) {
    const auto e = sim.energies();
    return e.kinetic_translation + e.kinetic_rotation + e.bond + e.contact;
  };
  const double e0 = energy(damped);
  double e_max = e0;
  for (int k = 0; k < 3000; ++k) {
    damped.step();
    if (k % 50 == 49) e_max = std::max(e_max, energy(damped));
  }
  MESSAGE("local damping 0.7: max E / E0 = " << e_max / e0 << " at 0.95 of the shortened step");
  CHECK(e_max / e0 < 2.5);  // the bound of the undamped sheet at 0.95 (test above)
}

TEST_CASE("time step: bond dashpots shorten the critical step to 2 (sqrt(1 + zeta^2) - zeta) / omega_max") {
  // Explicit central differences (and velocity Verlet with half-step velocities in the
  // dashpots) are stable for omega dt <= 2 (sqrt(1 + zeta^2) - zeta) (Hughes 1987, sec. 9.1).
  // Dashpots with one c / k = beta in all four modes of every bond are Rayleigh damping
  // C = beta K, so the top mode has zeta = beta omega_max / 2. The sheet of the test above with
  // beta = 1 / omega_max (zeta = 0.5: the step shrinks to 0.62 of the undamped one) loses
  // energy at 0.95 of the damped critical step. (That the limit itself is sharp for this
  // scheme was checked by iterating it on one damped oscillator: engine/stability.hpp.)
  const double r = 0.02, rho = contact::sea_ice().density, eb = 1.44e8;
  const double mass = rho * 4.0 / 3.0 * math::pi<double> * r * r * r, m_red = mass / 2, i_red = 0.4 * mass * r * r / 2;
  const double kn = eb * math::pi<double> * r * r / (2 * r), ks = kn / 2.5;
  auto sheet = [&](double beta, double safety) {
    Settings<T> s;
    s.gravity = {0, 0, 0};
    s.dt_safety = safety;
    auto zeta = [&](double k, double mm) { return 0.5 * beta * std::sqrt(k / mm); };
    return ringing_sheet(s, {.modulus = eb,
                             .tensile_strength = 1e15,
                             .shear_strength = 1e15,
                             .damping_normal = zeta(kn, m_red),
                             .damping_shear = zeta(ks, m_red),
                             .damping_twist = zeta(ks * r * r / 2, i_red),
                             .damping_bending = zeta(kn * r * r / 4, i_red)});
  };
  const double omega = 2 / sheet(0, 1).critical_time_step();
  const double beta = 1 / omega;
  auto growth = [&](double safety) {
    auto sim = sheet(beta, safety);
    auto energy = [&sim] {
      const auto e = sim.energies();
      return e.kinetic_translation + e.kinetic_rotation + e.bond;
    };
    const double e0 = energy();
    double e_max = e0;
    for (int k = 0; k < 3000; ++k) {
      sim.step();
      if (k % 50 == 49) e_max = std::max(e_max, energy());
    }
    return std::pair{e_max / e0, sim.critical_time_step()};
  };
  const auto [below, crit] = growth(0.95);
  MESSAGE("undamped critical step " << 2 / omega << " s, damped " << crit << " s (formula "
                                    << 2 / omega * (std::sqrt(1.25) - 0.5) << " s); max E / E0 at 0.95: " << below);
  CHECK(crit == doctest::Approx(2 / omega * (std::sqrt(1.25) - 0.5)).epsilon(1e-9).scale(0));
  CHECK(crit < 0.7 * 2 / omega);
  // Damped and stable, the energy only falls (e_max stays the starting value).
  CHECK(below <= 1.0);
}

TEST_CASE("time step: a given step above the critical one is refused with the reason and range") {
  Settings<T> s;
  s.gravity = {0, 0, 0};
  auto probe = bonded_pair(s, 0.01);
  probe.initialize();
  const double crit = probe.critical_time_step();
  s.dt = 1.01 * crit;
  auto sim = bonded_pair(s, 0.01);
  try {
    sim.initialize();
    FAIL("initialize() accepted dt above the critical step");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("time step dt") != std::string::npos);
    CHECK(what.find("critical time step") != std::string::npos);
    CHECK(what.find("allowed range [") != std::string::npos);
    CHECK(what.find("bonded network") != std::string::npos);
  }
  // Exactly the critical step is accepted.
  s.dt = crit;
  auto ok = bonded_pair(s, 0.01);
  CHECK_NOTHROW(ok.initialize());
  CHECK(ok.dt() == crit);
}

TEST_CASE("time step: a given step far below the critical one is refused with the critical step and range") {
  Settings<T> s;
  s.gravity = {0, 0, 0};
  auto probe = bonded_pair(s, 0.01);
  probe.initialize();
  const double crit = probe.critical_time_step();
  s.dt = 0.99 * detail::min_dt_fraction * crit;  // a typo's step: over 1000 times the steps needed
  auto sim = bonded_pair(s, 0.01);
  try {
    sim.initialize();
    FAIL("initialize() accepted dt far below the critical step");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("time step dt") != std::string::npos);
    CHECK(what.find("far below the critical time step") != std::string::npos);
    CHECK(what.find("more than 1000 times the steps it needs") != std::string::npos);
    CHECK(what.find("allowed range [") != std::string::npos);
  }
  // The floor itself is accepted.
  s.dt = detail::min_dt_fraction * crit;
  auto ok = bonded_pair(s, 0.01);
  CHECK_NOTHROW(ok.initialize());
  CHECK(ok.dt() == detail::min_dt_fraction * crit);
}

TEST_CASE("bad set-up is refused before any work, naming the parameter") {
  Settings<T> s;
  s.local_damping = 1.5;
  Simulation<Bonded> sim(s);
  const unsigned ice = sim.add_material(contact::sea_ice());
  CHECK_THROWS_WITH_AS(sim.add_element({0, 0, 0}, -0.01, ice), doctest::Contains("radius"), std::invalid_argument);
  sim.add_element({0, 0, 0}, 0.01, ice);
  CHECK_THROWS_WITH_AS(sim.initialize(), doctest::Contains("local_damping"), std::invalid_argument);
  contact::Material bad = contact::sea_ice();
  bad.restitution = 1.2;
  Simulation<Bonded> other;
  CHECK_THROWS_WITH_AS(other.add_material(bad), doctest::Contains("restitution"), std::invalid_argument);
}

TEST_CASE("rolling resistance: a rolling sphere decelerates at 5/7 mu_r g") {
  // Ai et al. (2011), Powder Technol. 206, 269: in the plastic regime the rolling moment is
  // mu_r R* Fn. A sphere rolling without slip on a flat under M = mu_r r m g obeys
  // (m + I/r^2) a = -M / r, so a = -(5/7) mu_r g for a solid sphere (I = 2/5 m r^2).
  using Config = Policies<shapes::Sphere<T>, contact::HertzMindlin<T>, bonds::NoBond<T>, integrators::VelocityVerlet,
                          ICEDEM_TEST_BACKEND>;
  const double mu_r = 0.05, g = 9.81, r = 0.02, v0 = 0.5;
  Settings<T> s;
  s.gravity = {0, 0, -g};
  s.dt = 2e-6;
  Simulation<Config> sim(s);
  contact::Material ice = contact::sea_ice();
  ice.rolling_friction = mu_r;
  ice.friction = 0.8;  // no slip
  ice.restitution = 0.2;
  const unsigned m = sim.add_material(ice);
  // Resting at its static Hertz overlap: F = m g = 4/3 E* sqrt(r) d^1.5 (wall: E* of ice-ice
  // material pair with itself, R* = r).
  const double mass = 910.0 * 4.0 / 3.0 * math::pi<double> * r * r * r;
  const double e_star = contact::effective_modulus(ice, ice);
  const double d = std::pow(mass * g / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  sim.add_element({0, 0, r - d}, r, m, {v0, 0, 0}, {0, v0 / (r - d), 0});
  sim.add_wall(floor_mesh(), m);
  sim.initialize();
  // The rolling spring first loads up to the plastic limit (k_r = 2.25 kn mu_r^2 R^2, a few
  // hundred steps); measure the deceleration after that, over 0.05 s.
  sim.run(5000);
  const double t0 = sim.time(), u0 = sim.velocity(0).x;
  sim.run(25000);
  const double a = (sim.velocity(0).x - u0) / (sim.time() - t0);
  MESSAGE("deceleration " << a << " m/s^2, expected " << -5.0 / 7.0 * mu_r * g);
  // 2 %: the Hertz overlap changes the lever arm by d/r = 4e-5 and the rolling contact
  // oscillates slightly about the static overlap.
  CHECK(a == doctest::Approx(-5.0 / 7.0 * mu_r * g).epsilon(0.02).scale(0));
  CHECK(sim.velocity(0).x > 0);  // still rolling: the deceleration phase was measured
}
