// SPDX-License-Identifier: MIT
// Linear spring-dashpot normal law with a tangential spring and Coulomb limit.
#pragma once

#include <cmath>

#include "icedem/contact/hertz_mindlin.hpp"

namespace icedem::contact {

/// What the linear spring-dashpot reads of one ordered material pair: mixed on the host
/// (LinearSpringDashpot::mix), read in kernels.
template <class T>
struct LinearSpringDashpotPair {
  T e_star;     ///< effective modulus E*, Pa: kn = 4 E* R* where kn_linear is 0
  T kn_linear;  ///< normal spring, N/m; 0: 4 E* R*
  T kt_ratio;   ///< kt / kn, -
  T friction;   ///< Coulomb coefficient, -
  T rolling;    ///< rolling resistance coefficient, -
  T damping;    ///< dimensionless damping c of the reduced linear equation, from restitution

  /// The same constants in scalar U, each converted alone.
  template <class U>
  ICEDEM_HD LinearSpringDashpotPair<U> as() const {
    return {U(e_star), U(kn_linear), U(kt_ratio), U(friction), U(rolling), U(damping)};
  }
};

/// Fn = kn d + c sqrt(m* kn) approach speed, Ft = kt xi + c sqrt(m* kt) vt, |Ft| <= mu Fn
/// (Cundall & Strack 1979). kn is the series combination of the materials' linear_stiffness,
/// or 4 E* R* when none is given (E r / (1 - nu^2) for two equal spheres of radius r, the
/// usual kn ~ E r of bonded-particle codes); kt = ratio * kn.
template <class T>
struct LinearSpringDashpot {
  using scalar = T;
  using History = TangentialHistory<T>;
  /// The law's constants of a material pair.
  template <class U>
  using Pair = LinearSpringDashpotPair<U>;

  /// Mixes the pair constants of materials a and b (host): the two normal springs in series,
  /// kn = ka kb / (ka + kb), or 0 (4 E* R*) unless both are given; E* exact for two elastic
  /// spheres (Johnson 1985, Contact Mechanics, sec. 4.2); kt / kn, and the rolling resistance,
  /// the arithmetic means; friction the pair's choice (geometric mean or override); the damping
  /// constant that reproduces the chosen restitution exactly.
  static Pair<double> mix(const Material& a, const Material& b, const PairChoice& c) {
    double kn = 0;
    if (a.linear_stiffness > 0 && b.linear_stiffness > 0)
      kn = a.linear_stiffness * b.linear_stiffness / (a.linear_stiffness + b.linear_stiffness);
    return {effective_modulus(a, b),
            kn,
            0.5 * (a.linear_shear_ratio + b.linear_shear_ratio),
            c.friction,
            mixed_rolling_friction(a, b),
            damping_for_restitution(c.restitution)};
  }

  /// Normal spring of the pair at effective radius R*, N/m.
  template <class U>
  ICEDEM_HD static U normal_stiffness(const Pair<U>& pm, U radius) {
    return pm.kn_linear > U(0) ? pm.kn_linear : U(4) * pm.e_star * radius;
  }

  ICEDEM_HD ContactForce<T> operator()(const Pair<T>& pm, const ContactGeometry<T>& g, const RelativeMotion<T>& m,
                                       History& h, T dt) const {
    const math::Vec3<T>& n = g.normal;
    const T kn = normal_stiffness(pm, g.radius);
    const T kt = pm.kt_ratio * kn;
    const T vn = math::dot(m.velocity, n);
    T fn = kn * g.overlap - pm.damping * std::sqrt(g.mass * kn) * vn;
    if (fn < T(0)) fn = T(0);
    const math::Vec3<T> vt = math::tangential(m.velocity, n);
    h.shear = rotate_into_plane(h.shear, n);
    h.shear += vt * dt;
    math::Vec3<T> ft = kt * h.shear + pm.damping * std::sqrt(g.mass * kt) * vt;
    const T limit = pm.friction * fn, mag = math::norm(ft);
    if (mag > limit) {
      ft = mag > T(0) ? ft * (limit / mag) : math::Vec3<T>{};
      h.shear = ft / kt;
    }
    const math::Vec3<T> roll = rolling_moment(pm.rolling, kn, g.radius, fn, m.spin, n, h.rolling, dt);
    const T energy = T(0.5) * kn * g.overlap * g.overlap + T(0.5) * kt * math::norm2(h.shear);
    return {ft - fn * n, roll, fn, energy};
  }

  /// 2 sqrt(m* / kn) (REFERENCE.md) with m* = m/2, R* = r/2 against a like element and
  /// m* = m, R* = r against a wall, s.
  static double critical_time_step(const Material&, const Pair<double>& pm, double radius, double mass, bool wall) {
    const double m_eff = wall ? mass : mass / 2, r_eff = wall ? radius : radius / 2;
    return 2 * std::sqrt(m_eff / normal_stiffness(pm, r_eff));
  }
  static double damping_for_restitution(double e) { return detail::solve_damping(e, 1.0, 0.0); }
  /// The dashpot c sqrt(m* k) of the spring k: zeta = c / 2, normal and tangential; it equals
  /// -ln e / sqrt(pi^2 + ln^2 e) for the restitution e that c reproduces.
  static double damping_ratio(const Pair<double>& pm) { return pm.damping / 2; }
};
static_assert(ContactModel<LinearSpringDashpot<double>>);

}  // namespace icedem::contact
