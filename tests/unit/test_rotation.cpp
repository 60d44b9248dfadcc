// SPDX-License-Identifier: MIT
// The small-angle rotation that carries bond and contact frames, against Rodrigues' formula.
#include "support/doctest_config.hpp"

#include <cmath>

#include "icedem/math/vec3.hpp"

namespace m = icedem::math;

TEST_CASE("rotate_small: second-order series of the rotation, length error |b|^2 exactly") {
  const m::Vec3<double> v{0.3, -1.2, 0.7};
  const m::Vec3<double> axis = m::normalized_or_zero(m::Vec3<double>{1.0, 2.0, -0.5});
  for (const double angle : {1e-1, 1e-2, 1e-3}) {
    CAPTURE(angle);
    const m::Vec3<double> phi = axis * angle;
    const m::Vec3<double> r = m::rotate_small(v, phi), exact = m::rotate(v, phi);
    // The series v + phi x v + (phi x (phi x v)) / 2 drops the cubic term -|phi|^2 (phi x v) / 6:
    // its error is at most |phi|^3 |v| / 6 (+ higher orders, 1 % margin at 0.1 rad).
    CHECK(m::norm(r - exact) <= 1.01 * std::pow(angle, 3) / 6 * m::norm(v));
    // ... and it is of that order (the test would pass for an exact rotation otherwise).
    CHECK(m::norm(r - exact) >= 0.5 * std::pow(angle, 3) / 6 * m::norm(m::cross(axis, v)));
    // |r|^2 = |v|^2 + |b|^2 with b = phi x (phi x v) / 2 (v.(phi x v) = 0, v.b = -|phi x v|^2 / 2).
    const double b2 = m::norm2(m::cross(phi, m::cross(phi, v))) / 4;
    // Tolerance: the round-off of two squared norms, a few ulp of |v|^2.
    CHECK(std::abs(m::norm2(r) - m::norm2(v) - b2) <= 8 * 2.2e-16 * m::norm2(v));
  }
  // At the per-step turn of a bond frame the growth is below double round-off.
  const m::Vec3<double> r = m::rotate_small(v, axis * 1e-5);
  CHECK(std::abs(m::norm2(r) / m::norm2(v) - 1.0) <= 4e-16);
}
