// SPDX-License-Identifier: MIT
// Linear spring-dashpot normal law with a tangential spring and Coulomb limit.
#pragma once

#include <cmath>

#include "icedem/contact/hertz_mindlin.hpp"

namespace icedem::contact {

/// Fn = kn d + c sqrt(m* kn) approach speed, Ft = kt xi + c sqrt(m* kt) vt, |Ft| <= mu Fn
/// (Cundall & Strack 1979). kn is the series combination of the materials' linear_stiffness,
/// or 4 E* R* when none is given (E r / (1 - nu^2) for two equal spheres of radius r, the
/// usual kn ~ E r of bonded-particle codes); kt = ratio * kn.
template <class T>
struct LinearSpringDashpot {
  using scalar = T;
  using History = TangentialHistory<T>;

  ICEDEM_HD static T normal_stiffness(const PairMaterial<T>& pm, T radius) {
    return pm.kn_linear > T(0) ? pm.kn_linear : T(4) * pm.e_star * radius;
  }

  ICEDEM_HD ContactForce<T> operator()(const PairMaterial<T>& pm, const ContactGeometry<T>& g,
                                       const RelativeMotion<T>& m, History& h, T dt) const {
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
    const math::Vec3<T> roll = rolling_moment(pm, kn, g.radius, fn, m.spin, n, h.rolling, dt);
    const T energy = T(0.5) * kn * g.overlap * g.overlap + T(0.5) * kt * math::norm2(h.shear);
    return {ft - fn * n, roll, fn, energy};
  }

  /// 2 sqrt(m* / kn) (REFERENCE.md) with m* = m/2, R* = r/2 against a like element and
  /// m* = m, R* = r against a wall, s.
  static double critical_time_step(const Material&, const PairMaterial<double>& pm, double radius, double mass,
                                   bool wall) {
    const double m_eff = wall ? mass : mass / 2, r_eff = wall ? radius : radius / 2;
    return 2 * std::sqrt(m_eff / LinearSpringDashpot<double>::normal_stiffness(pm, r_eff));
  }
  static double damping_for_restitution(double e) { return detail::solve_damping(e, 1.0, 0.0); }
  /// The dashpot c sqrt(m* k) of the spring k: zeta = c / 2, normal and tangential; it equals
  /// -ln e / sqrt(pi^2 + ln^2 e) for the restitution e that c reproduces.
  static double damping_ratio(const PairMaterial<double>& pm) { return pm.damping / 2; }
};
static_assert(ContactModel<LinearSpringDashpot<double>>);

}  // namespace icedem::contact
