// SPDX-License-Identifier: MIT
// Parallel bond of Potyondy & Cundall (2004) with the beam-theory failure criterion.
#pragma once

#include <cmath>

#include "icedem/bonds/concepts.hpp"
#include "icedem/math/constants.hpp"

namespace icedem::bonds {

/// Parallel bond between two spheres (Potyondy & Cundall 2004, Int. J. Rock Mech. 41, 1329):
/// a cylinder of radius R = lambda min(Ri, Rj) with normal and shear stiffness per area
/// kn = E_b / L0 (L0 the centre distance at creation, Ri + Rj for touching spheres), ks = kn / (kn/ks); A = pi R^2, I =
/// pi R^4 / 4, J = pi R^4 / 2. Normal force from the current length (no drift), shear force and moments incremental,
/// all carried in the rotating bond frame so that a rigid rotation produces no load. Failure (source paper eq. 1):
/// sigma = Fn/A + |Ms| R / I >= tensile strength, or tau = |Fs|/A + |Mn| R / J >= shear strength, with Fn > 0 in
/// tension.
template <class T>
struct ParallelBond {
  using scalar = T;
  static constexpr bool enabled = true;

  /// Bond law parameters, SI.
  struct Params {
    T modulus = T(1e9);           ///< bond Young's modulus E_b, Pa
    T stiffness_ratio = T(2.5);   ///< kn / ks, -
    T radius_multiplier = T(1);   ///< lambda, -
    T tensile_strength = T(1e6);  ///< Pa
    T shear_strength = T(1e6);    ///< Pa
    /// Dashpots in parallel with the bond's springs, as critical damping ratios of the bonded
    /// pair's mode: c = 2 zeta sqrt(k m*) with m* the reduced mass (normal, shear) or reduced
    /// moment of inertia (twist, bending) and k the bond's stiffness in that mode (Kelvin-Voigt
    /// bonds; Potyondy & Cundall 2004 sec. 2 use the same ratio per direction on the contact).
    /// Their force is viscous and is not part of the stresses of eq. (1): strength is compared
    /// with the elastic load. A damping proportional to stiffness damps a mode of frequency w
    /// by zeta w / w_pair: it calms the sheet's lattice vibrations and leaves its flexural
    /// waves (far below w_pair) nearly alone. [0, 1) each.
    T damping_normal = T(0);
    T damping_shear = T(0);
    T damping_twist = T(0);
    T damping_bending = T(0);
  };

  /// Per-bond state: geometry at creation and the incremental loads, SI.
  struct State {
    T length0 = T(0);           ///< centre distance at creation, m
    T radius = T(0);            ///< bond radius, m
    math::Vec3<T> normal;       ///< bond axis at the last step, from i to j
    math::Vec3<T> shear_force;  ///< N, on i
    math::Vec3<T> moment;       ///< N m, twisting + bending couple on i
    BreakMode mode = BreakMode::intact;
    /// True if every number is finite (a checkpoint's state is checked before a step reads it).
    ICEDEM_HD bool finite() const {
      using std::isfinite;
      const math::Vec3<T> v[3] = {normal, shear_force, moment};
      bool ok = isfinite(length0) && isfinite(radius);
      for (const auto& u : v) ok = ok && isfinite(u.x) && isfinite(u.y) && isfinite(u.z);
      return ok;
    }
  };

  /// Whether the law needs the elements' masses (BondKinematics::mi .. ij): any dashpot on.
  ICEDEM_HD static bool damped(const Params& p) {
    return p.damping_normal > T(0) || p.damping_shear > T(0) || p.damping_twist > T(0) || p.damping_bending > T(0);
  }

  /// Stiffness-proportional damping of the bond's modes: the largest c / k over the four, s.
  /// A network of such bonds damps its mode of frequency w at about beta w / 2 (Rayleigh
  /// damping C = beta K), which sets the explicit step's damped limit (engine/stability.hpp).
  ICEDEM_HD static T damping_beta(const Params& p, const State& s, T mi, T mj, T ii, T ij) {
    if (!damped(p)) return T(0);
    const T r2 = s.radius * s.radius, a = math::pi<T> * r2;
    const T kn_a = p.modulus * a / s.length0, ks_a = kn_a / p.stiffness_ratio;
    const T m = mi * mj / (mi + mj), in = ii * ij / (ii + ij);
    // c / k = 2 zeta sqrt(m* / k) for each mode.
    const T b[4] = {T(2) * p.damping_normal * std::sqrt(m / kn_a), T(2) * p.damping_shear * std::sqrt(m / ks_a),
                    T(2) * p.damping_twist * std::sqrt(in / (ks_a * r2 * T(0.5))),
                    T(2) * p.damping_bending * std::sqrt(in / (kn_a * r2 * T(0.25)))};
    T beta = T(0);
    for (const T v : b) beta = v > beta ? v : beta;
    return beta;
  }

  ICEDEM_HD static T area(T r) { return math::pi<T> * r * r; }
  ICEDEM_HD static T inertia(T r) { return math::pi<T> * r * r * r * r / T(4); }
  ICEDEM_HD static T polar(T r) { return math::pi<T> * r * r * r * r / T(2); }
  ICEDEM_HD static T kn(const Params& p, const State& s) { return p.modulus / s.length0; }
  ICEDEM_HD static T ks(const Params& p, const State& s) { return kn(p, s) / p.stiffness_ratio; }

  /// State of a new bond between spheres at xi, xj.
  ICEDEM_HD static State create(const Params& p, const math::Vec3<T>& xi, const math::Vec3<T>& xj, T ri, T rj) {
    State s;
    const math::Vec3<T> d = xj - xi;
    s.length0 = math::norm(d);
    s.radius = p.radius_multiplier * (ri < rj ? ri : rj);
    s.normal = d / s.length0;
    return s;
  }

  /// One step of the bond. Written for the GPU: one square root and four divisions per bond
  /// (long instruction sequences in double precision; the textbook form took 6 square roots
  /// and 17 divisions), the failure tests multiplied through by A R > 0 and squared where that
  /// removes a root.
  ICEDEM_HD BondLoad<T> update(const Params& p, const BondKinematics<T>& k, State& s, T dt) const {
    if (s.mode != BreakMode::intact) return {};
    const math::Vec3<T> d = k.xj - k.xi;
    // |d| as create() measured length0 (norm), so that a bond at rest carries exactly nothing.
    const T len = math::norm(d);
    const T inv_len = T(1) / len;
    const math::Vec3<T> n = d * inv_len;
    // The bond centre divides the gap in proportion to the radii: c - xi = ri + (len - ri - rj)
    // ri / (ri + rj) along n, which is d ri / (ri + rj).
    const math::Vec3<T> arm_i = d * (k.ri / (k.ri + k.rj));  // c - xi
    const math::Vec3<T> arm_j = arm_i - d;                   // c - xj
    // Carry the stored vectors along with the bond frame: the turn of the axis plus the mean
    // spin about the mid-step axis m / |m|, m = n_old + n (second order); n_old x n is the
    // turn's rotation vector to within O(angle^3).
    const math::Vec3<T> m = s.normal + n;
    const T m2 = math::norm2(m);
    const T spin = m2 > T(0) ? math::dot(k.wi + k.wj, m) * T(0.5) * dt / m2 : T(0);
    const math::Vec3<T> phi = m * spin + math::cross(s.normal, n);
    s.shear_force = math::tangential(math::rotate_small(s.shear_force, phi), n);
    s.moment = math::rotate_small(s.moment, phi);
    s.normal = n;

    // kn = E / L0, ks = kn / ratio; A = pi R^2, I = A R^2 / 4, J = A R^2 / 2.
    const T r = s.radius, r2 = r * r, a = math::pi<T> * r2;
    const T ks_a = p.modulus * a / (s.length0 * p.stiffness_ratio);  // N/m
    const T kn_a = ks_a * p.stiffness_ratio;
    // Velocity of j relative to i at the bond centre; zero for a rigid motion.
    const math::Vec3<T> vrel = (k.vj + math::cross(k.wj, arm_j)) - (k.vi + math::cross(k.wi, arm_i));
    s.shear_force += (ks_a * dt) * math::tangential(vrel, n);
    const math::Vec3<T> dtheta = (k.wj - k.wi) * dt;
    const T dtheta_n = math::dot(dtheta, n);
    s.moment += (ks_a * r2 * T(0.5) * dtheta_n) * n + (kn_a * r2 * T(0.25)) * (dtheta - dtheta_n * n);

    const T fn = kn_a * (len - s.length0);  // > 0 in tension
    const T mn = math::dot(s.moment, n);
    const math::Vec3<T> ms = s.moment - mn * n;
    // sigma = Fn/A + |Ms| R/I >= st  <=>  4 |Ms| >= (st A - Fn) R;
    // tau = |Fs|/A + |Mn| R/J >= ss  <=>  |Fs| R >= ss A R - 2 |Mn|.
    const T q_t = (p.tensile_strength * a - fn) * r;
    const T q_s = (p.shear_strength * a * r - T(2) * std::abs(mn));
    const bool tension = q_t <= T(0) || T(16) * math::norm2(ms) >= q_t * q_t;
    const bool shear = q_s <= T(0) || math::norm2(s.shear_force) * r2 >= q_s * q_s;
    if (tension || shear) {
      // Both at once: the criterion exceeded by the larger ratio names the mode.
      const T sigma = fn / a + T(4) * math::norm(ms) / (a * r);
      const T tau = math::norm(s.shear_force) / a + T(2) * std::abs(mn) / (a * r);
      s.mode = (tension && (!shear || sigma / p.tensile_strength >= tau / p.shear_strength)) ? BreakMode::tension
                                                                                             : BreakMode::shear;
      s.shear_force = {};
      s.moment = {};
      return {{}, {}, k.xi + arm_i};
    }
    if (!damped(p)) return {fn * n + s.shear_force, s.moment, k.xi + arm_i};
    // Dashpots on the relative motion at the bond centre: two square roots per bond, the other
    // modes scaled from them (ks = kn / ratio; twist k = ks_a r^2 / 2, bending kn_a r^2 / 4).
    const T m_red = k.mi * k.mj / (k.mi + k.mj), i_red = k.ii * k.ij / (k.ii + k.ij);
    const T root_t = std::sqrt(kn_a * m_red), root_r = std::sqrt(kn_a * r2 * i_red);
    const T inv_ratio = T(1) / std::sqrt(p.stiffness_ratio);
    const T c_n = T(2) * p.damping_normal * root_t, c_s = T(2) * p.damping_shear * root_t * inv_ratio;
    const T c_t = T(2) * p.damping_twist * root_r * inv_ratio * T(0.7071067811865476);  // sqrt(1/2)
    const T c_b = p.damping_bending * root_r;                                           // 2 sqrt(1/4)
    const T vn = math::dot(vrel, n);
    const math::Vec3<T> dw = k.wj - k.wi;
    const T dwn = math::dot(dw, n);
    const math::Vec3<T> f_damp = (c_n * vn) * n + c_s * (vrel - vn * n);
    const math::Vec3<T> m_damp = (c_t * dwn) * n + c_b * (dw - dwn * n);
    return {fn * n + s.shear_force + f_damp, s.moment + m_damp, k.xi + arm_i};
  }

  /// Elastic energy held by the bond, J.
  ICEDEM_HD static T energy(const Params& p, const State& s, T len) {
    if (s.mode != BreakMode::intact) return T(0);
    const T r = s.radius, a = area(r);
    const T k_n = kn(p, s), k_s = ks(p, s);
    const T mn = math::dot(s.moment, s.normal);
    const T ms2 = math::norm2(s.moment) - mn * mn;
    const T stretch = len - s.length0;
    return T(0.5) * k_n * a * stretch * stretch + T(0.5) * math::norm2(s.shear_force) / (k_s * a) +
           T(0.5) * mn * mn / (k_s * polar(r)) + T(0.5) * ms2 / (k_n * inertia(r));
  }
};
static_assert(BondModel<ParallelBond<double>>);
static_assert(BondModel<ParallelBond<float>>);

}  // namespace icedem::bonds
