// SPDX-License-Identifier: MIT
// Each contact law's mixing rule of its pair constants from two materials, against hand values.
#include <cmath>
#include <utility>
#include <vector>

#include "icedem/contact/hertz_mindlin.hpp"
#include "icedem/contact/linear_spring_dashpot.hpp"
#include "icedem/contact/material.hpp"
#include "support/doctest_config.hpp"

using namespace icedem;

namespace {

using Hertz = contact::HertzMindlin<double>;
using Linear = contact::LinearSpringDashpot<double>;

/// |got - ref| <= 1e-12 |ref|.
doctest::Approx near(double ref) { return doctest::Approx(ref).epsilon(1e-12).scale(0); }

/// Ice (E = 1 GPa) and steel (E = 210 GPa), both nu = 0.3, with springs, shear ratios and
/// rolling coefficients of their own so that every mean shows.
contact::Material ice() {
  contact::Material m = contact::sea_ice();  // friction 0.2, restitution 0.3
  m.rolling_friction = 0.02;
  m.linear_stiffness = 2e6;
  m.linear_shear_ratio = 0.3;
  return m;
}
contact::Material steel() {
  contact::Material m = contact::steel();  // friction 0.15, restitution 0.5
  m.rolling_friction = 0.06;
  m.linear_stiffness = 6e6;
  m.linear_shear_ratio = 0.5;
  return m;
}

// By hand, nu = 0.3 and E_steel = 210 E_ice: 1/E* = 0.91/E_ice (1 + 1/210), so
// E* = 210 / (211 0.91) GPa; 1/G* = 2 (2 - nu)(1 + nu)/E_ice (1 + 1/210) = 4.42/E_ice (211/210).
const double e_star = 210.0 / (211.0 * 0.91) * 1e9;  // Pa
const double g_star = 210.0 / (211.0 * 4.42) * 1e9;  // Pa
const double mu = std::sqrt(0.2 * 0.15);             // sqrt(0.03)
const double e = std::sqrt(0.3 * 0.5);               // sqrt(0.15)

}  // namespace

TEST_CASE("pair choice: geometric means of friction and restitution, or the override in either order") {
  const std::vector<contact::Material> m{ice(), steel()};
  const auto mean = contact::choose_pair(m[0], m[1], 0, 1, {});
  CHECK(mean.friction == near(mu));
  CHECK(mean.restitution == near(e));
  const std::vector<contact::PairOverride> over{{1, 0, 0.12, 0.4}};
  for (const auto& [a, b] : {std::pair{0u, 1u}, std::pair{1u, 0u}}) {
    const auto c = contact::choose_pair(m[a], m[b], a, b, over);
    CHECK(c.friction == 0.12);
    CHECK(c.restitution == 0.4);
  }
  const auto same = contact::choose_pair(m[0], m[0], 0, 0, over);  // ice on ice: no override
  CHECK(same.friction == near(0.2));
  CHECK(same.restitution == near(0.3));
}

TEST_CASE("Hertz-Mindlin mix: E*, G* of two elastic spheres, friction chosen, rolling mean, damping of e") {
  const auto pm = Hertz::mix(ice(), steel(), contact::choose_pair(ice(), steel(), 0, 1, {}));
  CHECK(pm.e_star == near(e_star));
  CHECK(pm.g_star == near(g_star));
  CHECK(pm.friction == near(mu));
  CHECK(pm.rolling == near(0.04));
  CHECK(pm.damping == near(Hertz::damping_for_restitution(e)));
  // Symmetric in the two materials.
  const auto ba = Hertz::mix(steel(), ice(), contact::choose_pair(steel(), ice(), 1, 0, {}));
  CHECK(ba.e_star == near(e_star));
  CHECK(ba.g_star == near(g_star));
  // An override: its friction, and the damping of its restitution.
  const auto over = Hertz::mix(ice(), steel(), {.friction = 0.12, .restitution = 0.4});
  CHECK(over.friction == 0.12);
  CHECK(over.damping == near(Hertz::damping_for_restitution(0.4)));
  CHECK(over.e_star == near(e_star));
}

TEST_CASE("linear spring-dashpot mix: springs in series, E* where none is given, kt/kn mean") {
  const auto pm = Linear::mix(ice(), steel(), contact::choose_pair(ice(), steel(), 0, 1, {}));
  CHECK(pm.kn_linear == near(2e6 * 6e6 / 8e6));  // 1.5e6 N/m
  CHECK(pm.e_star == near(e_star));
  CHECK(pm.kt_ratio == near(0.4));
  CHECK(pm.friction == near(mu));
  CHECK(pm.rolling == near(0.04));
  CHECK(pm.damping == near(Linear::damping_for_restitution(e)));
  CHECK(Linear::normal_stiffness(pm, 0.01) == near(1.5e6));
  // One material without a spring: kn = 4 E* R*.
  contact::Material plain = steel();
  plain.linear_stiffness = 0;
  const auto fallback = Linear::mix(ice(), plain, {.friction = 0.12, .restitution = 0.4});
  CHECK(fallback.kn_linear == 0.0);
  CHECK(Linear::normal_stiffness(fallback, 0.01) == near(4 * e_star * 0.01));
  CHECK(fallback.friction == 0.12);
  CHECK(fallback.damping == near(Linear::damping_for_restitution(0.4)));
}

TEST_CASE("pair table: each ordered pair the law's mix of its choice, in the kernels' scalar") {
  const std::vector<contact::Material> m{ice(), steel()};
  const std::vector<contact::PairOverride> over{{0, 1, 0.12, 0.4}};
  const auto table = contact::pair_table<Hertz, float>(m, over);
  REQUIRE(table.size() == 4);
  const auto ref = Hertz::mix(m[1], m[0], {.friction = 0.12, .restitution = 0.4});
  const auto& got = table[1 * 2 + 0];
  CHECK(got.e_star == float(ref.e_star));
  CHECK(got.g_star == float(ref.g_star));
  CHECK(got.friction == float(0.12));
  CHECK(got.rolling == float(ref.rolling));
  CHECK(got.damping == float(ref.damping));
  const auto lin = contact::pair_table<Linear, double>(m, {});
  CHECK(lin[0].kn_linear == near(1e6));  // ice on ice: 2e6 in series with itself
  CHECK(lin[0].friction == near(0.2));
  CHECK(lin[3].kn_linear == near(3e6));
}
