// SPDX-License-Identifier: MIT
// The viscous (transmitting) boundary of engine/settings.hpp against the impact of a
// semi-infinite elastic bar.
#include "icedem/icedem.hpp"
#include "icedem/scenarios/level_ice.hpp"
#include "support/doctest_config.hpp"

#include <algorithm>
#include <cmath>

// A chain of N spheres at spacing a joined by parallel bonds (axial spring k = E_b pi R^2 / a,
// Potyondy & Cundall 2004 eq. 2) is a bar of long-wave speed c = a sqrt(k / m) and impedance
// rho A c = sqrt(k m) (m the sphere's mass). The chain moves at v0 against its first sphere,
// held at rest: an elastic bar meeting a rigid wall. A semi-infinite bar is stopped by a wave
// that runs away from the wall for ever, the wall carrying Z v0 = sqrt(k m) v0 from the moment
// of impact (Graff, Wave Motion in Elastic Solids, 1975, sec. 1.1.4); a finite bar reflects the
// wave at its far end. The dashpot of Lysmer & Kuhlemeyer (1969) on the far sphere, Z (v0 - v),
// stands for the bar beyond it: the far field keeps moving at v0, the wave leaves, the wall load
// stays Z v0 and the chain comes to rest. A free far end instead reflects the wave, and the
// chain's kinetic energy comes back.
//
// Fed, the bar goes on behind a feed line as a rigid reservoir moving with the ice. A reservoir
// bonded to the bar is a piston: the wave reflects at it as at a wall moving at v0, and each
// round trip adds Z v0 to the wall load. With Settings::bonds_form_at_release the reservoir's
// bonds carry nothing until its ice crosses the feed line, the band in front of the line is the
// dashpot, and the reservoir follows the band: the bar is semi-infinite again.

namespace {

using V3 = icedem::math::Vec3<double>;
using Pb =
    icedem::Policies<icedem::shapes::Sphere<double>, icedem::contact::HertzMindlin<double>,
                     icedem::bonds::ParallelBond<double>, icedem::integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;
using Sim = icedem::Simulation<Pb>;

constexpr double pi = icedem::math::pi<double>;
constexpr int n = 100;                      // spheres
constexpr double r = 0.01;                  // sphere radius, m
constexpr double a = 2.2 * r;               // spacing, m: a gap of 0.2 r, so no contact forms under the
                                            // bar's strain v0 / c ~ 2e-4 (a displacement of 5 um a bond)
constexpr double e_b = 1e8;                 // bond modulus, Pa
constexpr double v0 = 0.1;                  // m/s, toward the wall (-x)
constexpr double k = e_b * pi * r * r / a;  // axial spring of a bond, N/m

struct Run {
  double mass = 0;       // of a sphere, kg
  double transit = 0;    // L / c, s
  double wall_mean = 0;  // wall load over [3, 6] L / c, N
  double wall_min = 0, wall_max = 0;
  double kinetic_max = 0;      // over [3, 6] L / c, J
  double kinetic_0 = 0;        // at the start, J
  double reservoir_speed = 0;  // fed: the reservoir's at the end, m/s (+ toward the wall)
};

enum class Rear { free_end, dashpot, fed_viscous, fed_rigid };
constexpr int reservoir = 20;  // spheres behind the feed line when fed

/// A chain sphere's mass, kg (the sea-ice material's density).
double sphere_mass() { return icedem::contact::sea_ice().density * 4.0 / 3.0 * pi * r * r * r; }

Run impact(Rear rear) {
  const bool viscous = rear == Rear::dashpot || rear == Rear::fed_viscous;
  const bool fed = rear == Rear::fed_viscous || rear == Rear::fed_rigid;
  const int total = fed ? n + reservoir : n;
  const double x_feed = (n - 0.5) * a;  // the feed line: the reservoir lies beyond it
  icedem::Settings<double> s;
  s.bonds_form_at_release = rear == Rear::fed_viscous;
  s.gravity = {0, 0, 0};
  auto ice = icedem::contact::sea_ice();
  ice.restitution = 1.0;  // no contact forms; e = 1 skips the damping solve
  const double m = sphere_mass();
  if (viscous) {
    s.boundary.rate_normal = std::sqrt(k * m) / m;  // Z over the band's mass (one sphere)
    s.boundary.rate_shear = s.boundary.rate_normal;
    s.boundary.velocity = {-v0, 0, 0};
  }
  const double omega = std::sqrt(k / m);
  s.dt = 0.1 / omega;  // a tenth of the chain's 2 / omega_max = 1 / omega
  Sim sim(s);
  const auto mat = sim.add_material(ice);
  for (int i = 0; i < total; ++i) sim.add_element({i * a, 0, 0}, r, mat, {i == 0 ? 0.0 : -v0, 0, 0});
  sim.set_bond_params({.modulus = e_b,
                       .stiffness_ratio = 2.5,
                       .radius_multiplier = 1.0,
                       .tensile_strength = 1e15,
                       .shear_strength = 1e15});
  for (int i = 0; i + 1 < total; ++i) sim.add_bond(icedem::Index(i), icedem::Index(i + 1));
  sim.prescribe(0, true, true);
  for (int i = n; i < total; ++i) sim.make_dormant(icedem::Index(i));
  if (viscous) sim.add_to_viscous_boundary(n - 1);
  sim.initialize();
  const double big = 1e9;
  // The feed, every 10 steps as the cone's feed probe does it (scenarios/level_ice_cone.hpp).
  auto feed = [&] {
    if (rear == Rear::fed_viscous) {
      const V3 vb = sim.viscous_band_velocity();
      sim.set_reservoir_velocity({vb.x, vb.y, 0});
    }
    sim.release({-big, -big, -big}, {x_feed, big, big});
    if (rear == Rear::fed_viscous)
      sim.set_viscous_band({x_feed - a, -big, -big}, {std::nextafter(x_feed, 0.0), big, big});
  };

  Run out;
  out.mass = m;
  out.transit = (n - 1) * a / (a * omega);
  out.kinetic_0 = 0.5 * (n - 1) * m * v0 * v0;
  out.wall_min = 1e300;
  out.wall_max = -1e300;
  int samples = 0;
  while (sim.time() < 6 * out.transit) {
    sim.step();
    if (fed && sim.step_count() % 10 == 0) feed();
    if (sim.time() < 3 * out.transit) continue;
    const double f = sim.force(0).x;  // the bar's push on the wall sphere: -x
    out.wall_mean += -f;
    out.wall_min = std::min(out.wall_min, -f);
    out.wall_max = std::max(out.wall_max, -f);
    const auto e = sim.energies();
    out.kinetic_max = std::max(out.kinetic_max, double(e.kinetic_translation + e.kinetic_rotation));
    ++samples;
  }
  out.wall_mean /= samples;
  if (fed) out.reservoir_speed = -sim.velocity(icedem::Index(n)).x;
  return out;
}

}  // namespace

TEST_CASE("viscous boundary: a bar hitting a wall carries Z v0 and comes to rest, as a semi-infinite bar does") {
  const Run visc = impact(Rear::dashpot);
  const double z_v0 = std::sqrt(k * visc.mass) * v0;  // 7.4 N
  INFO("Z v0 = " << z_v0 << " N, L/c = " << visc.transit << " s");
  // The wall load after the wave has left through the boundary: its mean within 2 % (the
  // static end state is exactly Z v0: the dashpot at rest pushes Z v0 through every bond), its
  // spread within 10 % (the discrete chain's dispersive tail, partly reflected by the lumped
  // dashpot, which matches only its long waves).
  CHECK(visc.wall_mean == doctest::Approx(z_v0).epsilon(0.02));
  CHECK(visc.wall_min > 0.9 * z_v0);
  CHECK(visc.wall_max < 1.1 * z_v0);
  // The wave has left: at most 2 % of the bar's kinetic energy remains (the strain energy of the
  // stopped bar stays).
  CHECK(visc.kinetic_max < 0.02 * visc.kinetic_0);

  // The same chain with a free far end reflects the wave: the chain moves again, and the wall
  // sees the load change sign (the bonded wall holds it back in tension).
  const Run free_end = impact(Rear::free_end);
  CHECK(free_end.kinetic_max > 0.5 * free_end.kinetic_0);
  CHECK(free_end.wall_min < 0);
}

TEST_CASE("viscous boundary: a fed bar stays semi-infinite, its reservoir bonded to it is a piston") {
  const double z_v0 = std::sqrt(k * sphere_mass()) * v0;
  // The band in front of the feed line carries the dashpot; the reservoir's bonds wait: the wall
  // load and the energy left are those of the semi-infinite bar (the test above, same bounds),
  // and the reservoir has stopped with the band (the stopped bar's band is at rest: v_far - P/Z = 0).
  const Run fed = impact(Rear::fed_viscous);
  CHECK(fed.wall_mean == doctest::Approx(z_v0).epsilon(0.02));
  CHECK(fed.wall_min > 0.9 * z_v0);
  CHECK(fed.wall_max < 1.1 * z_v0);
  CHECK(fed.kinetic_max < 0.02 * fed.kinetic_0);
  CHECK(std::abs(fed.reservoir_speed) < 0.02 * v0);
  // Bonded to its rigid reservoir, the bar is squeezed by a piston at v0: the load is Z v0 until
  // 2 L/c, 2 Z v0 until 4 L/c, 3 Z v0 until 6 L/c (each reflection at the piston adds Z v0).
  const Run rigid = impact(Rear::fed_rigid);
  CHECK(rigid.wall_max > 2.5 * z_v0);
  CHECK(rigid.reservoir_speed == v0);
}

namespace {

/// A simulation without gravity whose reservoir bonds wait (Settings::bonds_form_at_release),
/// with elastic sea ice (restitution 1) as material 0; set_unbreakable_bonds gives it the
/// chain's bonds, too strong to break.
Sim waiting_reservoir() {
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.bonds_form_at_release = true;
  auto ice = icedem::contact::sea_ice();
  ice.restitution = 1.0;
  Sim sim(s);
  sim.add_material(ice);
  return sim;
}
void set_unbreakable_bonds(Sim& sim) {
  sim.set_bond_params({.modulus = e_b,
                       .stiffness_ratio = 2.5,
                       .radius_multiplier = 1.0,
                       .tensile_strength = 1e15,
                       .shear_strength = 1e15});
}

/// Spheres 0, 1, 2 at x = 0, a, 2a, bonded 0-1-2 (unbreakable, waiting): sphere 0 live at
/// velocity v0 and spin w0, spheres 1 and 2 dormant reservoir ice moving at v_res.
Sim chain_at_reservoir(const V3& v0, const V3& w0, const V3& v_res) {
  Sim sim = waiting_reservoir();
  sim.add_element({0, 0, 0}, r, 0, v0, w0);
  sim.add_element({a, 0, 0}, r, 0, v_res);
  sim.add_element({2 * a, 0, 0}, r, 0, v_res);
  set_unbreakable_bonds(sim);
  sim.add_bond(0, 1);
  sim.add_bond(1, 2);
  sim.make_dormant(1);
  sim.make_dormant(2);
  sim.initialize();
  return sim;
}

}  // namespace

TEST_CASE("viscous boundary: a reservoir's bond waits, and forms where the freed ice meets the domain") {
  // A free sphere at rest, two dormant ones approaching it at u (bonded 0-1-2, spacing a). While
  // sphere 1 is dormant, bond 0-1 carries nothing: sphere 0 stays at rest. Freed at t1, sphere 1
  // is bonded where it is, a - u t1 from sphere 0: one step later bond 0-1 carries the closing of
  // one step, u dt, not u t1 (had it kept its length at creation). Bond 1-2 waits on.
  constexpr double u = 0.5;  // m/s
  Sim sim = chain_at_reservoir({}, {}, {-u, 0, 0});
  const double dt = sim.dt();
  for (int q = 0; q < 200; ++q) sim.step();
  CHECK(sim.position(0).x == 0.0);
  CHECK(sim.velocity(0).x == 0.0);
  const double t1 = sim.time();
  const double big = 1e9;
  sim.release({-big, -big, -big}, {1.5 * a, big, big});  // sphere 1 only
  const double gap = sim.position(1).x - sim.position(0).x;
  CHECK(gap == doctest::Approx(a - u * t1).epsilon(1e-12));
  sim.step();
  // The bond's normal force on sphere 0 after one step of closing at u (no force on sphere 1 at
  // its release, so it moves u dt): k' u dt, k' = E_b pi R^2 / gap the axial spring of a bond
  // of the new length (parallel_bond.hpp), within 1e-6.
  const double k_new = e_b * pi * r * r / gap;
  CHECK(-sim.force(0).x == doctest::Approx(k_new * u * dt).epsilon(1e-6));
  CHECK(-sim.force(0).x < 1e-2 * k * u * t1);
  CHECK(sim.force(2).x == 0.0);  // still dormant: its bond to sphere 1 waits
}

TEST_CASE("viscous boundary: freed ice takes the motion of the live ice it freezes onto") {
  // Sphere 0 is live rear ice, heaving at V and pitching at W about y; spheres 1 and 2 are
  // dormant reservoir ice at rest (the reservoir moves in x and y only), bonded 0-1-2 at spacing
  // a. Freed, sphere 1 keeps the reservoir's horizontal velocity and takes the vertical part of
  // sphere 0's rigid motion carried to it, v0 + w0 x (x1 - x0), and w0 (MatchReleasedMotion): the
  // junction has no jump in velocity, as FormAtRelease gives it none in position. One step later
  // bond 0-1 carries what a pair in rigid motion carries, second order in dt, against the jolt
  // ks_a |dv| dt of one step's shear at the jump dv the freed sphere met at the reservoir's
  // velocity (parallel_bond.hpp: ks_a = E_b pi R^2 / (L0 ratio)). Sphere 2, still dormant, keeps
  // the reservoir's motion; freed later, it takes sphere 1's heave and spin.
  constexpr double heave = 0.1, pitch = 2.0;  // m/s, rad/s
  Sim sim = chain_at_reservoir({0, 0, heave}, {0, pitch, 0}, {});
  const double big = 1e9;
  sim.release({-big, -big, -big}, {1.5 * a, big, big});  // sphere 1 only
  const V3 carried = V3{0, 0, heave} + icedem::math::cross(V3{0, pitch, 0}, sim.position(1) - sim.position(0));
  CHECK(sim.velocity(1) == carried);
  CHECK(sim.spin(1) == V3{0, pitch, 0});
  CHECK(sim.velocity(2) == V3{});
  CHECK(sim.spin(2) == V3{});
  const double dt = sim.dt();
  sim.step();
  const double ks_a = e_b * pi * r * r / (a * 2.5);
  const double jolt = ks_a * icedem::math::norm(carried) * dt;
  CHECK(icedem::math::norm(sim.force(0)) < 1e-3 * jolt);
  for (int q = 0; q < 20; ++q) sim.step();
  sim.release({-big, -big, -big}, {2.5 * a, big, big});  // sphere 2, bonded now to live sphere 1
  const V3 carried2 = sim.velocity(1) + icedem::math::cross(sim.spin(1), sim.position(2) - sim.position(1));
  CHECK(sim.velocity(2) == V3{0, 0, carried2.z});
  CHECK(sim.spin(2) == sim.spin(1));
}

TEST_CASE("viscous boundary: the reservoir pushes a loose piece as ice on ice, and lets the intact rear be") {
  // Sphere 0 moves at -u toward dormant sphere 1 (a waiting bond between them, a gap of 0.2 r).
  // Loose (its only bond waits on the reservoir), it meets sphere 1 through the contact law: a
  // sphere of mass m against a fixed one, elastic (restitution 1), comes back at u after a
  // deepest overlap of (15 m u^2 / (16 E* sqrt(R*)))^(2/5), E* = E / (2 (1 - nu^2)), R* = r / 2
  // (Hertz; Johnson 1985, Contact Mechanics, sec. 11.4): within 1e-3 and 2 % (the step). Bonded to
  // a live sphere 2 moving with it, sphere 0 is intact rear ice and the reservoir leaves it alone:
  // the pair closes in free flight (a rigid reservoir that touched the heaving, pitching rear
  // face would clamp it, issue 10).
  constexpr double u = 0.5;  // m/s
  auto build = [&](bool with_rear) {
    Sim sim = waiting_reservoir();
    sim.add_element({0, 0, 0}, r, 0, {-u, 0, 0});
    sim.add_element({-a, 0, 0}, r, 0);
    if (with_rear) sim.add_element({a, 0, 0}, r, 0, {-u, 0, 0});
    set_unbreakable_bonds(sim);
    sim.add_bond(0, 1);
    if (with_rear) sim.add_bond(0, 2);
    sim.make_dormant(1);
    sim.initialize();
    return sim;
  };
  const double t_end = 0.7 * r / u;  // closing 0.2 r of gap and 0.5 r more
  auto gap01 = [](const Sim& sim) { return sim.position(0).x - sim.position(1).x; };

  Sim loose = build(false);
  const auto& ice = loose.materials()[0];
  const double m = loose.mass(0), e_star = ice.youngs_modulus / (2 * (1 - ice.poisson_ratio * ice.poisson_ratio));
  const double depth = std::pow(15 * m * u * u / (16 * e_star * std::sqrt(r / 2)), 0.4);
  double gap_min = 1;
  while (loose.time() < t_end) {
    loose.step();
    gap_min = std::min(gap_min, gap01(loose));
  }
  CHECK(loose.velocity(0).x == doctest::Approx(u).epsilon(1e-3));
  CHECK(2 * r - gap_min == doctest::Approx(depth).epsilon(0.02));
  CHECK(loose.position(1).x == -a);  // the reservoir, at rest, did not move

  Sim rear = build(true);
  while (rear.time() < t_end) rear.step();
  CHECK(gap01(rear) == doctest::Approx(a - u * rear.time()).epsilon(1e-9));
  CHECK(gap01(rear) < 1.55 * r);  // deep in sphere 1, unopposed
}

TEST_CASE("viscous boundary: a band moved onto less mass keeps its total impedance") {
  // Simulation::set_viscous_band scales the dashpots by the band's mass at initialize() over its
  // mass now: a band of two spheres moved onto one doubles that one's rate.
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  s.boundary.rate_normal = 50;  // 1/s
  s.boundary.rate_shear = 50;
  s.boundary.velocity = {1, 0, 0};
  auto ice = icedem::contact::sea_ice();
  ice.restitution = 1.0;
  Sim sim(s);
  const auto mat = sim.add_material(ice);
  for (int i = 0; i < 3; ++i) sim.add_element({i * 4 * r, 0, 0}, r, mat);  // apart: no contact
  sim.add_to_viscous_boundary(0);
  sim.add_to_viscous_boundary(1);
  sim.initialize();
  const double m = sim.mass(0), big = 1e9;
  sim.set_viscous_band({6 * r, -big, -big}, {big, big, big});  // sphere 2 alone
  sim.step();
  // Rate x band mass = 50 x 2m at the start: on sphere 2 alone 100 m (v_far - v); after one
  // step v < 1e-3 m/s, so within 1e-3 of 100 m.
  CHECK(sim.force(2).x == doctest::Approx(100 * m).epsilon(1e-3));
  CHECK(sim.force(0).x == 0.0);
  CHECK(sim.force(1).x == 0.0);
  CHECK(sim.viscous_band_velocity().x == sim.velocity(2).x);
  // A box that the ice has left is refused (the band would vanish and its face with it).
  CHECK_THROWS_AS(sim.set_viscous_band({big, big, big}, {big, big, big}), std::runtime_error);
}

TEST_CASE("viscous boundary: the dashpot pulls horizontally toward the far field and never vertically") {
  icedem::ViscousBoundary<double> b;
  b.rate_normal = 100;  // 1/s
  b.rate_shear = 40;
  b.normal = {0.6, 0.8, 0};
  b.velocity = {1, 0, 0};
  const V3 f = b.force(2.0, {0, 0, 3});  // m = 2 kg, moving up at 3 m/s
  // dv = (1, 0, 0): along n 0.6 -> (0.36, 0.48, 0) x 100, across (0.64, -0.48, 0) x 40, x 2 kg.
  CHECK(f.x == doctest::Approx(2 * (36 + 25.6)));
  CHECK(f.y == doctest::Approx(2 * (48 - 19.2)));
  CHECK(f.z == 0);
}

TEST_CASE("viscous boundary: bad settings are refused with the setting and its range") {
  icedem::Settings<double> s;
  s.boundary.rate_normal = 10;
  s.boundary.normal = {0, 0, 1};
  CHECK_THROWS_WITH_AS(icedem::validate_settings(s), doctest::Contains("boundary.normal.z"), std::invalid_argument);
  s.boundary.normal = {2, 0, 0};
  CHECK_THROWS_WITH_AS(icedem::validate_settings(s), doctest::Contains("boundary.normal"), std::invalid_argument);
  s.boundary.normal = {1, 0, 0};
  s.boundary.rate_shear = -1;
  CHECK_THROWS_WITH_AS(icedem::validate_settings(s), doctest::Contains("boundary.rate_shear"), std::invalid_argument);
}

TEST_CASE("viscous boundary: a sheet's band carries the face's impedance rho c h L, whatever its packing") {
  // level_ice::viscous_band lumps the face's dashpot rho_i c h L (N s/m) onto the band by mass:
  // rate x M_band must give it back exactly, with c_p = sqrt(E / (rho_i (1 - nu^2))) along the
  // normal and c_s = sqrt(E / (2 rho_i (1 + nu))) across it, nu = 0.3.
  icedem::scenarios::LevelIceParams ice;
  ice.thickness = 0.15;
  ice.radius = 0.02;
  ice.youngs_modulus = 8.33e7;
  for (const char* packing : {"hcp", "random"}) {
    ice.packing.packing = packing;
    const auto sheet = icedem::scenarios::floating_sheet(0, -0.2, 0.6, 0.4, ice.thickness, ice.radius, ice.packing,
                                                         ice.ice_density, 1025.0);
    const double x_face = 0.08;  // the rear band: 4 radii
    const auto b = icedem::scenarios::level_ice::viscous_rear<double>(ice, sheet, x_face, 0.4);
    double m_band = 0;
    for (std::size_t k = 0; k < sheet.packing.size(); ++k)
      if (sheet.packing.x[k].x < x_face)
        m_band += sheet.element_density * 4.0 / 3.0 * pi * std::pow(sheet.packing.radius[k], 3);
    const double rho = ice.ice_density, e = ice.youngs_modulus, a = ice.thickness * 0.4;
    CHECK(b.rate_normal * m_band == doctest::Approx(rho * std::sqrt(e / (rho * 0.91)) * a).epsilon(1e-12));
    CHECK(b.rate_shear * m_band == doctest::Approx(rho * std::sqrt(e / (2 * rho * 1.3)) * a).epsilon(1e-12));
    CHECK(b.normal.x == 1);
  }
}
