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
  double kinetic_max = 0;  // over [3, 6] L / c, J
  double kinetic_0 = 0;    // at the start, J
};

Run impact(bool viscous) {
  icedem::Settings<double> s;
  s.gravity = {0, 0, 0};
  auto ice = icedem::contact::sea_ice();
  ice.restitution = 1.0;  // no contact forms; e = 1 skips the damping solve
  const double m = ice.density * 4.0 / 3.0 * pi * r * r * r;
  if (viscous) {
    s.boundary.rate_normal = std::sqrt(k * m) / m;  // Z over the band's mass (one sphere)
    s.boundary.rate_shear = s.boundary.rate_normal;
    s.boundary.velocity = {-v0, 0, 0};
  }
  const double omega = std::sqrt(k / m);
  s.dt = 0.1 / omega;  // a tenth of the chain's 2 / omega_max = 1 / omega
  Sim sim(s);
  const auto mat = sim.add_material(ice);
  for (int i = 0; i < n; ++i) sim.add_element({i * a, 0, 0}, r, mat, {i == 0 ? 0.0 : -v0, 0, 0});
  sim.set_bond_params({.modulus = e_b,
                       .stiffness_ratio = 2.5,
                       .radius_multiplier = 1.0,
                       .tensile_strength = 1e15,
                       .shear_strength = 1e15});
  for (int i = 0; i + 1 < n; ++i) sim.add_bond(icedem::Index(i), icedem::Index(i + 1));
  sim.prescribe(0, true, true);
  if (viscous) sim.add_to_viscous_boundary(n - 1);
  sim.initialize();

  Run out;
  out.mass = m;
  out.transit = (n - 1) * a / (a * omega);
  out.kinetic_0 = 0.5 * (n - 1) * m * v0 * v0;
  out.wall_min = 1e300;
  out.wall_max = -1e300;
  int samples = 0;
  while (sim.time() < 6 * out.transit) {
    sim.step();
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
  return out;
}

}  // namespace

TEST_CASE("viscous boundary: a bar hitting a wall carries Z v0 and comes to rest, as a semi-infinite bar does") {
  const Run visc = impact(true);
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
  const Run free_end = impact(false);
  CHECK(free_end.kinetic_max > 0.5 * free_end.kinetic_0);
  CHECK(free_end.wall_min < 0);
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
