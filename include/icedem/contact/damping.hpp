// SPDX-License-Identifier: MIT
// Damping constants that reproduce a coefficient of restitution exactly (host-only).
#pragma once

#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace icedem::contact::detail {

/// Restitution of the reduced collision x'' = -max(0, x^p + c x^q x'), x(0) = 0, x'(0) = 1,
/// integrated with RK4 until the overlap x returns to zero. The clamp forbids attraction, as
/// the laws do. For Hertz (p = 3/2, q = 1/4) the result is independent of impact velocity
/// (Tsuji et al. 1992), for the linear law (p = 1, q = 0) too; so one c per pair suffices.
inline double reduced_restitution(double c, double p, double q) {
  auto acc = [&](double x, double v) {
    if (x <= 0) return 0.0;
    const double f = std::pow(x, p) + c * std::pow(x, q) * v;
    return f > 0 ? -f : 0.0;
  };
  const double h = 2e-4;  // reduced time; contact lasts about 3.2 (Hertz) or pi (linear)
  double x = 0, v = 1;
  for (int n = 0; n < 2000000; ++n) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (n > 0 && xn <= 0) {
      // Interpolate the exit velocity at the zero crossing.
      const double s = x / (x - xn);
      return -(v + s * (vn - v));
    }
    x = xn;
    v = vn;
  }
  return 0.0;  // never separated: fully damped
}

/// Damping constant c with reduced_restitution(c) = e, by bisection (monotone in c).
inline double solve_damping(double e, double p, double q) {
  if (!(e > 0 && e <= 1)) throw std::invalid_argument("restitution must lie in (0, 1]");
  if (e == 1) return 0.0;
  // Each solve costs ~0.2 s; simulations with many material pairs share few restitutions.
  thread_local std::map<std::tuple<double, double, double>, double> cache;
  const auto key = std::make_tuple(e, p, q);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  double lo = 0, hi = 1;
  while (reduced_restitution(hi, p, q) > e) hi *= 2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (reduced_restitution(mid, p, q) > e ? lo : hi) = mid;
  }
  return cache[key] = 0.5 * (lo + hi);
}

}  // namespace icedem::contact::detail
