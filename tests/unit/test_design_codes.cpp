// SPDX-License-Identifier: MIT
// Design-code ice-load formulas against their published worked examples (REFERENCE.md).
#include "support/doctest_config.hpp"

#include <cmath>
#include <stdexcept>

#include "icedem/analysis/design_codes.hpp"

namespace an = icedem::analysis;

namespace {

// Relative tolerance of half a unit in the last printed digit of `printed`, i.e. the printed number
// is reproduced exactly once rounded to the digits it was printed with.
double half_last_digit(double printed, double last_digit) { return 0.5 * last_digit / printed; }

// Worked example of REFERENCE.md (OpenFAST IceFloe test GLA_proto_flex_ISO), all inputs explicit.
an::Iso19906ConeParams iso_example() {
  an::Iso19906ConeParams p;
  p.diameter = 5.0;
  p.ice_thickness = 1.0;
  p.cone_angle = an::deg(60.0);
  p.ice_structure_friction = 0.15;
  p.ice_ice_friction = 0.05;
  p.flexural_strength = 0.7e6;
  p.ice_density = 916.2;
  p.water_density = 999.8;
  p.youngs_modulus = 8.0e9;
  p.poisson_ratio = 0.3;
  p.rubble_height = 3.0;
  p.rubble_porosity = 0.3;
  p.rubble_angle = an::deg(40.0);
  p.rubble_friction_angle = an::deg(45.0);
  p.rubble_cohesion = 0.0;
  p.gravity = 9.81;
  return p;
}

}  // namespace

TEST_CASE("deg converts degrees to radians") {
  CHECK(an::deg(180.0) == doctest::Approx(3.141592653589793).epsilon(1e-15).scale(0));
  CHECK(an::deg(60.0) == doctest::Approx(1.0471975511965976).epsilon(1e-15).scale(0));
}

TEST_CASE("ISO 19906 cone reproduces the IceFloe worked example") {
  // Source: REFERENCE.md, "ISO 19906 (Croasdale & Cammaert 1994)" worked example; IceFloe prints six
  // significant digits (GLA_proto_flex_ISO.log: Hl = 2.09678E+05, Hb = 1.84414E+06, H = 2.65997E+06 N),
  // so each value must match to half a unit in its last printed digit. g = 9.81 m/s^2 is required:
  // with 9.80665 Hl comes out 209,606 N.
  const auto r = an::iso19906_cone(iso_example());
  CHECK(r.h_p == doctest::Approx(2242.0).epsilon(half_last_digit(2242.0, 1.0)));
  CHECK(r.h_l == doctest::Approx(209678.0).epsilon(half_last_digit(209678.0, 1.0)));
  CHECK(r.h_t == doctest::Approx(42609.0).epsilon(half_last_digit(42609.0, 1.0)));
  CHECK(r.h_r == doctest::Approx(408262.0).epsilon(half_last_digit(408262.0, 1.0)));
  CHECK(r.h_b == doctest::Approx(1844140.0).epsilon(half_last_digit(1844140.0, 10.0)));
  CHECK(r.total == doctest::Approx(2659970.0).epsilon(half_last_digit(2659970.0, 10.0)));
  // Lc = (8e9 / (12 * 999.8 * 9.81 * 0.91))^(1/4) = 16.531844 m (hand computation).
  CHECK(r.characteristic_length == doctest::Approx(16.531844).epsilon(1e-7));
  CHECK(r.crack_length ==
        doctest::Approx(5.0 + 0.25 * icedem::math::pi<double> * icedem::math::pi<double> * r.characteristic_length)
            .epsilon(1e-14));

  const auto standard_g = [] {
    auto p = iso_example();
    p.gravity = icedem::math::standard_gravity<double>;
    return an::iso19906_cone(p);
  }();
  CHECK(std::fabs(standard_g.h_l - 209678.0) > 50.0);  // why the design value 9.81 is the default
}

TEST_CASE("ISO 19906 cone: trends and input validation") {
  const auto base = an::iso19906_cone(iso_example());
  auto p = iso_example();
  p.flexural_strength *= 2.0;  // Hb is linear in sigma_f
  CHECK(an::iso19906_cone(p).h_b == doctest::Approx(2.0 * base.h_b).epsilon(1e-12));
  p = iso_example();
  p.rubble_height = 0.0;  // no rubble: only breaking and turning remain
  const auto bare = an::iso19906_cone(p);
  CHECK(bare.h_p == 0.0);
  CHECK(bare.h_l == 0.0);
  CHECK(bare.h_r == 0.0);
  CHECK(bare.total < base.total);

  p = iso_example();
  p.cone_angle = an::deg(90.0);
  CHECK_THROWS_WITH_AS(an::iso19906_cone(p), doctest::Contains("cone_angle"), std::invalid_argument);
  p = iso_example();
  p.ice_thickness = 0.0;
  CHECK_THROWS_WITH_AS(an::iso19906_cone(p), doctest::Contains("ice_thickness"), std::invalid_argument);
  p = iso_example();
  p.ice_structure_friction = 0.6;  // > cot(60 deg) = 0.577: cos a - mu sin a < 0
  CHECK_THROWS_WITH_AS(an::iso19906_cone(p), doctest::Contains("ice_structure_friction"), std::invalid_argument);
  p = iso_example();
  p.rubble_angle = an::deg(65.0);
  CHECK_THROWS_WITH_AS(an::iso19906_cone(p), doctest::Contains("rubble_angle"), std::invalid_argument);
  p = iso_example();
  p.rubble_porosity = 1.0;
  CHECK_THROWS_WITH_AS(an::iso19906_cone(p), doctest::Contains("rubble_porosity"), std::invalid_argument);
}

TEST_CASE("characteristic length and breaking frequency") {
  // Lc for E = 2 GPa, h = 0.3 m, rho_w = 1025, nu = 0.3, g = 9.81:
  // 2e9 * 0.027 / (12 * 1025 * 9.81 * 0.91) = 491.788..., fourth root = 4.709172 m (python3).
  CHECK(an::characteristic_length(2.0e9, 0.3, 1025.0) == doctest::Approx(4.709172).epsilon(1e-6).scale(0));
  // f = v / (K h) = 0.5 / (5 * 0.25) = 0.4 Hz.
  CHECK(an::breaking_frequency(0.5, 0.25, 5.0) == doctest::Approx(0.4).epsilon(1e-15).scale(0));
  CHECK_THROWS_WITH_AS(an::characteristic_length(2.0e9, -1.0, 1025.0), doctest::Contains("h"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::characteristic_length(2.0e9, 1.0, 1025.0, 0.5), doctest::Contains("nu"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::breaking_frequency(0.5, 0.25, 0.0), doctest::Contains("K"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(an::breaking_frequency(0.5, 0.0, 5.0), doctest::Contains("h must be > 0"),
                       std::invalid_argument);
}

TEST_CASE("elliptic integrals: K and E against mpmath and their limits") {
  // mpmath 1.3: ellipk(0.75) = 2.15651564749964, ellipe(0.75) = 1.21105602756846 (parameter m = k^2).
  const double k = std::sin(an::deg(60.0));
  CHECK(icedem::detail::comp_ellint_k(k) == doctest::Approx(2.15651564749964).epsilon(1e-13).scale(0));
  CHECK(icedem::detail::comp_ellint_e(k) == doctest::Approx(1.21105602756846).epsilon(1e-13).scale(0));
  // K(0) = E(0) = pi / 2 (Abramowitz & Stegun 1964, 17.3.11-12).
  CHECK(icedem::detail::comp_ellint_k(0.0) == doctest::Approx(icedem::math::pi<double> / 2).epsilon(1e-15).scale(0));
  CHECK(icedem::detail::comp_ellint_e(0.0) == doctest::Approx(icedem::math::pi<double> / 2).epsilon(1e-15).scale(0));
}

TEST_CASE("Ralston cone against an independent hand computation") {
  // No worked example is published in REFERENCE.md. Hand computation (python3, double precision,
  // K and E by composite Simpson quadrature of the defining integrals, 2e5 panels, which matches
  // mpmath to 12 digits) for D = 5 m, D_T = 2 m, h = t_r = 1 m, alpha = 60 deg, mu = 0.15,
  // sigma_f = 0.7 MPa, rho_i = 916.2 kg/m^3, g = 9.81:
  //   g_r = (sin a + a / cos a) / (2 mu a cos a + pi/2 sin^2 a)     = 2.217249681
  //   G   = rho_i g D^2 / (4 sigma_f h)                              = 0.08024930357
  //   x   = 1 + 1 / sqrt(3 G + 2.711/2)                              = 1.791498013
  //   Hb  = sigma_f h^2/3 tan a/(1 - g_r mu) [G(x-1)(x+2) + (1 + Y x ln x)/(x-1)] = 3,077,324.345 N
  //   W   = rho_i g t_r (D^2 - D_T^2) / (4 cos a)                    = 94,373.181 N
  //   K(sin a) = 2.156515647, E(sin a) = 1.211056028, f = mu K cos a + sin a = 1.027764077
  //   Hr  = W [tan a + mu (E - f g_r cos a)] / (1 - g_r mu)          = 246,434.4403 N
  an::RalstonConeParams p;
  p.diameter = 5.0;
  p.cone_top_diameter = 2.0;
  p.ice_thickness = 1.0;
  p.ride_up_thickness = 1.0;
  p.cone_angle = an::deg(60.0);
  p.ice_structure_friction = 0.15;
  p.flexural_strength = 0.7e6;
  p.ice_density = 916.2;
  p.gravity = 9.81;
  const auto r = an::ralston_cone(p);
  CHECK(r.h_b == doctest::Approx(3077324.345).epsilon(1e-9));
  CHECK(r.h_r == doctest::Approx(246434.4403).epsilon(1e-9));
  CHECK(r.total == doctest::Approx(3323758.785).epsilon(1e-9));

  // Second point, alpha = 45 deg, mu = 0.1, D_T = 0 (same hand computation): Hb = 1,487,396.348 N,
  // Hr = 101,131.8481 N.
  auto q = p;
  q.cone_angle = an::deg(45.0);
  q.ice_structure_friction = 0.1;
  q.cone_top_diameter = 0.0;
  const auto s = an::ralston_cone(q);
  CHECK(s.h_b == doctest::Approx(1487396.348).epsilon(1e-9));
  CHECK(s.h_r == doctest::Approx(101131.8481).epsilon(1e-9));

  // Limits: Hb grows with sigma_f (but less than linearly, the weight term G falls as 1/sigma_f);
  // ride-up vanishes with no riding ice or when the cone top is as wide as the waterline.
  auto stronger = p;
  stronger.flexural_strength *= 2.0;
  const auto rs = an::ralston_cone(stronger);
  CHECK(rs.h_b > r.h_b);
  CHECK(rs.h_b < 2.0 * r.h_b);
  CHECK(rs.h_r == doctest::Approx(r.h_r).epsilon(1e-14));
  auto no_ride = p;
  no_ride.ride_up_thickness = 0.0;
  CHECK(an::ralston_cone(no_ride).h_r == 0.0);
  no_ride = p;
  no_ride.cone_top_diameter = p.diameter;
  CHECK(an::ralston_cone(no_ride).h_r == 0.0);
  auto thicker = p;
  thicker.ice_thickness = 1.5;
  CHECK(an::ralston_cone(thicker).h_b > r.h_b);

  auto bad = p;
  bad.cone_angle = 0.0;
  CHECK_THROWS_WITH_AS(an::ralston_cone(bad), doctest::Contains("cone_angle"), std::invalid_argument);
  bad = p;
  bad.cone_top_diameter = 6.0;
  CHECK_THROWS_WITH_AS(an::ralston_cone(bad), doctest::Contains("cone_top_diameter"), std::invalid_argument);
  bad = p;
  // 1 - g_r mu = 0 at mu = (pi/2) sin^2 a / (sin a + a / cos a - 2 a cos a) = 0.6158 for 60 deg.
  bad.ice_structure_friction = 0.62;
  CHECK_THROWS_WITH_AS(an::ralston_cone(bad), doctest::Contains("ice_structure_friction"), std::invalid_argument);
}

TEST_CASE("Riska resistance reproduces the Xue Long example") {
  // Source: REFERENCE.md, Riska et al. (1997), Xue Long hull: C1 = 858 kN, C2 = 189 kN s/m,
  // R(2 m/s) = 1236 kN, printed to 1 kN (unrounded: 857.965, 188.919, 1235.80 kN).
  an::RiskaParams p;
  p.length = 167.0;
  p.beam = 22.6;
  p.draft = 9.0;
  p.parallel_length = 80.0;
  p.bow_length = 35.0;
  p.stem_angle = an::deg(30.0);
  p.ice_thickness = 1.0;
  p.speed = 2.0;
  const auto r = an::riska_resistance(p);
  CHECK(r.c1 == doctest::Approx(858.0e3).epsilon(half_last_digit(858.0e3, 1.0e3)));
  CHECK(r.c2 == doctest::Approx(189.0e3).epsilon(half_last_digit(189.0e3, 1.0e3)));
  CHECK(r.total == doctest::Approx(1236.0e3).epsilon(half_last_digit(1236.0e3, 1.0e3)));
  CHECK(r.total == doctest::Approx(r.c1 + 2.0 * r.c2).epsilon(1e-15));

  auto bad = p;
  bad.stem_angle = an::deg(95.0);
  CHECK_THROWS_WITH_AS(an::riska_resistance(bad), doctest::Contains("stem_angle"), std::invalid_argument);
  bad = p;
  bad.speed = -1.0;
  CHECK_THROWS_WITH_AS(an::riska_resistance(bad), doctest::Contains("speed"), std::invalid_argument);
}

TEST_CASE("Lindqvist resistance for the Xue Long hull") {
  // Source: REFERENCE.md: "Lindqvist for the same hull (alpha = 30 deg, sigma_b = 0.5 MPa, mu = 0.1,
  // E = 2 GPa, rho_i = 900) gives about 1314 kN at 2 m/s". The example omits rho_w and nu:
  // sea water rho_w = 1025 kg/m^3 and nu = 0.3 (REFERENCE.md property table) give 1314.33 kN,
  // reproducing the printed 1314 kN; fresh water (999.8) would give 1168 kN, since the submersion
  // term is proportional to rho_w - rho_i. Hand computation (python3): Rc = 192.080 kN,
  // Rb = 126.712 kN, Rs = 485.189 kN.
  an::LindqvistParams p;
  p.length = 167.0;
  p.beam = 22.6;
  p.draft = 9.0;
  p.stem_angle = an::deg(30.0);
  p.entrance_angle = an::deg(30.0);
  p.ice_thickness = 1.0;
  p.bending_strength = 0.5e6;
  p.friction = 0.1;
  p.youngs_modulus = 2.0e9;
  p.poisson_ratio = 0.3;
  p.ice_density = 900.0;
  p.water_density = 1025.0;
  p.speed = 2.0;
  p.gravity = 9.81;
  const auto r = an::lindqvist_resistance(p);
  CHECK(r.total == doctest::Approx(1314.0e3).epsilon(half_last_digit(1314.0e3, 1.0e3)));
  CHECK(r.r_c == doctest::Approx(192.080e3).epsilon(1e-5));
  CHECK(r.r_b == doctest::Approx(126.712e3).epsilon(1e-5));
  CHECK(r.r_s == doctest::Approx(485.189e3).epsilon(1e-5));

  // "The two agree within about 5-10 % at 1-3 m/s" (REFERENCE.md). Computed: +1.2 % at 1 m/s,
  // +6.3 % at 2 m/s, +10.1 % at 3 m/s, so the claim holds up to rounding at the top of the range.
  an::RiskaParams q;  // defaults are the same Xue Long hull
  for (double v : {1.0, 2.0, 3.0}) {
    p.speed = v;
    q.speed = v;
    const double ratio = an::lindqvist_resistance(p).total / an::riska_resistance(q).total;
    CHECK(ratio > 1.0);
    CHECK(ratio < 1.105);
  }

  auto bad = p;
  bad.entrance_angle = 0.0;
  CHECK_THROWS_WITH_AS(an::lindqvist_resistance(bad), doctest::Contains("entrance_angle"), std::invalid_argument);
  bad = p;
  bad.water_density = 800.0;
  CHECK_THROWS_WITH_AS(an::lindqvist_resistance(bad), doctest::Contains("water_density"), std::invalid_argument);
  bad = p;
  bad.ice_thickness = -0.1;
  CHECK_THROWS_WITH_AS(an::lindqvist_resistance(bad), doctest::Contains("ice_thickness"), std::invalid_argument);
}

TEST_CASE("ISO 19906 pile crushing reproduces the worked example") {
  // Source: REFERENCE.md: C_R = 2.2 MPa, h = 1 m, w = 5 m gives F = 8.503 MN
  // (2.2 * 5^-0.16 * 5 = 8.50271 MN).
  an::PileCrushingParams p;
  p.strength_coefficient = 2.2e6;
  p.ice_thickness = 1.0;
  p.width = 5.0;
  const auto r = an::iso19906_pile_crushing(p);
  CHECK(r.exponent_n == doctest::Approx(-0.3).epsilon(1e-15).scale(0));
  CHECK(r.force == doctest::Approx(8.503e6).epsilon(half_last_digit(8.503e6, 1.0e3)));
  CHECK(r.pressure == doctest::Approx(r.force / 5.0).epsilon(1e-15));
  // n is continuous at 1 m: just below, -0.5 + 0.999/5 = -0.3002.
  p.ice_thickness = 0.999;
  CHECK(an::iso19906_pile_crushing(p).exponent_n == doctest::Approx(-0.3002).epsilon(1e-12).scale(0));
  p.ice_thickness = 0.0;
  CHECK_THROWS_WITH_AS(an::iso19906_pile_crushing(p), doctest::Contains("ice_thickness"), std::invalid_argument);
  p.ice_thickness = 1.0;
  p.width = -5.0;
  CHECK_THROWS_WITH_AS(an::iso19906_pile_crushing(p), doctest::Contains("width"), std::invalid_argument);
}
