// SPDX-License-Identifier: MIT
// Hertz normal force, Mindlin tangential spring with Coulomb limit, restitution damping.
#pragma once

#include <cmath>

#include "icedem/contact/concepts.hpp"
#include "icedem/contact/damping.hpp"
#include "icedem/math/constants.hpp"

namespace icedem::contact {

/// Tangential spring displacement and rolling spring moment carried between steps.
template <class T>
struct TangentialHistory {
  math::Vec3<T> shear;    ///< accumulated tangential displacement of j relative to i, m
  math::Vec3<T> rolling;  ///< rolling spring moment on i, N m
  /// True if every number is finite (a checkpoint's history is checked before a step reads it).
  ICEDEM_HD bool finite() const {
    using std::isfinite;
    return isfinite(shear.x) && isfinite(shear.y) && isfinite(shear.z) && isfinite(rolling.x) && isfinite(rolling.y) &&
           isfinite(rolling.z);
  }
};

/// Rotates a history vector into the current tangent plane, keeping its length (objectivity
/// of the spring when the contact normal turns).
template <class T>
ICEDEM_HD ICEDEM_INLINE math::Vec3<T> rotate_into_plane(const math::Vec3<T>& s, const math::Vec3<T>& n) {
  const T before = math::norm2(s);
  if (before == T(0)) return s;
  const math::Vec3<T> p = math::tangential(s, n);
  const T after = math::norm2(p);
  return after > T(0) ? p * std::sqrt(before / after) : math::Vec3<T>{};
}

/// Elastic-plastic spring rolling resistance (Ai et al. 2011, Powder Technol. 206, model C
/// without damping): k_r = 2.25 kn mu_r^2 R*^2, |M_r| <= mu_r R* Fn.
/// mu_r is the pair's rolling resistance coefficient, -.
template <class T>
ICEDEM_HD ICEDEM_INLINE math::Vec3<T> rolling_moment(T mu_r, T kn, T r, T fn, const math::Vec3<T>& spin,
                                                     const math::Vec3<T>& n, math::Vec3<T>& m, T dt) {
  if (mu_r == T(0)) return {};
  const T kr = T(2.25) * kn * mu_r * mu_r * r * r;
  m = rotate_into_plane(m, n);
  m += kr * dt * math::tangential(spin, n);
  const T limit = mu_r * r * fn, mag = math::norm(m);
  if (mag > limit) m *= limit / mag;
  return m;
}

/// What Hertz-Mindlin reads of one ordered material pair: mixed on the host
/// (HertzMindlin::mix), read in kernels.
template <class T>
struct HertzMindlinPair {
  T e_star;    ///< effective modulus E*, Pa
  T g_star;    ///< effective shear modulus G* of Mindlin's tangential spring, Pa
  T friction;  ///< Coulomb coefficient, -
  T rolling;   ///< rolling resistance coefficient, -
  T damping;   ///< dimensionless damping c of the reduced Hertz equation, from restitution

  /// The same constants in scalar U, each converted alone.
  template <class U>
  ICEDEM_HD HertzMindlinPair<U> as() const {
    return {U(e_star), U(g_star), U(friction), U(rolling), U(damping)};
  }
};

/// Hertz-Mindlin with restitution damping. Normal: Fn = 4/3 E* sqrt(R*) d^(3/2) + c sqrt(m* K)
/// d^(1/4) approach speed, K = 4/3 E* sqrt(R*) (Tsuji et al. 1992 form; c solved so that the
/// restitution equals the pair value exactly). Tangential: Mindlin kt = 8 G* sqrt(R* d) on the
/// accumulated displacement, damping of the same reduced constant, Coulomb limit mu Fn.
template <class T>
struct HertzMindlin {
  using scalar = T;
  using History = TangentialHistory<T>;
  /// The law's constants of a material pair.
  template <class U>
  using Pair = HertzMindlinPair<U>;

  /// Mixes the pair constants of materials a and b (host): E* and G* exact for two elastic
  /// spheres (Hertz 1882; Mindlin 1949; Johnson 1985, Contact Mechanics, secs. 4.2 and 7.2),
  /// friction the pair's choice (geometric mean or override), rolling resistance the arithmetic
  /// mean, and the damping constant that reproduces the chosen restitution exactly.
  static Pair<double> mix(const Material& a, const Material& b, const PairChoice& c) {
    return {effective_modulus(a, b), effective_shear_modulus(a, b), c.friction, mixed_rolling_friction(a, b),
            damping_for_restitution(c.restitution)};
  }

  ICEDEM_HD ContactForce<T> operator()(const Pair<T>& pm, const ContactGeometry<T>& g, const RelativeMotion<T>& m,
                                       History& h, T dt) const {
    const math::Vec3<T>& n = g.normal;
    const T d = g.overlap;
    const T sqrt_rd = std::sqrt(g.radius * d);
    const T k_hertz = T(4) / T(3) * pm.e_star * std::sqrt(g.radius);
    const T vn = math::dot(m.velocity, n);  // > 0: separating
    const T elastic = T(4) / T(3) * pm.e_star * sqrt_rd * d;
    const T damp_n = pm.damping * std::sqrt(g.mass * k_hertz) * std::sqrt(std::sqrt(d));
    T fn = elastic - damp_n * vn;
    if (fn < T(0)) fn = T(0);

    const T kt = T(8) * pm.g_star * sqrt_rd;
    // Same reduced constant on the tangential spring: gamma = c / sqrt(1.5) sqrt(m* S), with
    // S the tangent stiffness (Sn = 1.5 K d^(1/2) links it to the normal form above).
    const T damp_t = pm.damping * std::sqrt(g.mass * kt / T(1.5));
    const math::Vec3<T> vt = math::tangential(m.velocity, n);
    h.shear = rotate_into_plane(h.shear, n);
    h.shear += vt * dt;
    math::Vec3<T> ft = kt * h.shear + damp_t * vt;
    const T limit = pm.friction * fn, mag = math::norm(ft);
    if (mag > limit) {
      ft = mag > T(0) ? ft * (limit / mag) : math::Vec3<T>{};
      h.shear = kt > T(0) ? ft / kt : math::Vec3<T>{};
    }
    const T kn_tangent = T(1.5) * k_hertz * std::sqrt(d);
    const math::Vec3<T> roll = rolling_moment(pm.rolling, kn_tangent, g.radius, fn, m.spin, n, h.rolling, dt);
    const T energy = T(0.4) * elastic * d + (kt > T(0) ? T(0.5) * math::norm2(h.shear) * kt : T(0));
    return {ft - fn * n, roll, fn, energy};
  }

  /// Rayleigh time pi r sqrt(rho/G) / (0.1631 nu + 0.8766), s (REFERENCE.md).
  static double critical_time_step(const Material& mat, const Pair<double>&, double radius, double, bool) {
    const double g = mat.youngs_modulus / (2 * (1 + mat.poisson_ratio));
    return math::pi<double> * radius * std::sqrt(mat.density / g) / (0.1631 * mat.poisson_ratio + 0.8766);
  }
  static double damping_for_restitution(double e) { return detail::solve_damping(e, 1.5, 0.25); }
  /// Linearised about overlap d, the normal law has the tangent stiffness k = 1.5 K d^(1/2) and
  /// the dashpot c sqrt(m* K) d^(1/4): zeta = c / (2 sqrt(1.5)) at every overlap, and the same
  /// for the tangential spring (its dashpot c sqrt(m* kt / 1.5)).
  static double damping_ratio(const Pair<double>& pm) { return pm.damping / (2 * std::sqrt(1.5)); }
};
static_assert(ContactModel<HertzMindlin<double>>);
static_assert(ContactModel<HertzMindlin<float>>);

}  // namespace icedem::contact
