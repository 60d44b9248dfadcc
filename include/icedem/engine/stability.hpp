// SPDX-License-Identifier: MIT
// The highest natural frequency of a bonded network, for the explicit time step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "icedem/bonds/concepts.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::detail {

template <class U, class T>
math::Vec3<U> vec_cast(const math::Vec3<T>& a) {
  return {U(a.x), U(a.y), U(a.z)};
}

/// Calls f(begin, end) on consecutive index ranges covering [0, n), on up to all host cores
/// (a set-up pass on the host, also where the step runs on a GPU). Each range writes only its
/// own outputs, so results do not depend on the thread count.
template <class F>
void host_parallel_ranges(std::size_t n, const F& f) {
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t parts = std::min(cores, std::max<std::size_t>(1, n / 16384));
  if (parts <= 1) {
    f(std::size_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(parts - 1);
  std::size_t started = 1;
  try {
    for (; started < parts; ++started)
      pool.emplace_back([&, started] { f(n * started / parts, n * (started + 1) / parts); });
  } catch (const std::system_error&) {
    // No more threads to be had: this thread takes the ranges that found none.
  }
  f(std::size_t{0}, n / parts);
  for (std::size_t p = started; p < parts; ++p) f(n * p / parts, n * (p + 1) / parts);
  for (auto& t : pool) t.join();
}

/// Largest eigenvalue lambda_max (1/s^2) of M^-1 K for the bonds' linear stiffness K about the
/// initial configuration, 6 degrees of freedom per element (translation, rotation) and M the
/// masses and moments of inertia. Velocity Verlet is stable for dt < 2 / sqrt(lambda_max).
///
/// K u is not written out by hand: it is the bond law itself, evaluated for a virtual
/// displacement eps u (positions moved, velocities u, step eps, no failure), so the estimate
/// follows whatever law the policy names and every coupling in it (shear springs turning the
/// spheres, bending and twisting couples). Power iteration with the Rayleigh quotient
/// u.Ku / u.Mu, which rises monotonically towards lambda_max from below; it stops when the
/// quotient changes by less than `tolerance` (relative) over `window` iterations. The lattices
/// of bonded ice have a cluster of top eigenvalues, so the quotient is near lambda_max long
/// before the vector converges. A Gershgorin-type row sum over-estimated lambda_max of a 4-layer
/// HCP sheet by 2.2 (its dt 1.48x too small); with this estimate a sheet runs stably at 0.95 of
/// the critical step and diverges at 1.05 (tests/physics/test_time_step_and_rolling.cpp).
///
/// Degrees of freedom with prescribed motion (flags bit 1: translation, bit 2: rotation; bit 4
/// frees the vertical translation of a prescribed one) are held fixed; bonds between two
/// dormant elements (bit 8: a driven reservoir, all held) are skipped. Deterministic: the start vector comes from a
/// fixed integer hash.
template <class BondLaw, class T>
double bonded_max_eigenvalue(const typename BondLaw::Params& params, const std::vector<math::Vec3<T>>& x,
                             const std::vector<T>& radius,
                             const std::vector<std::pair<std::uint32_t, std::uint32_t>>& bonds,
                             const std::vector<T>& mass, const std::vector<T>& inv_inertia,
                             const std::vector<unsigned char>& flags, int max_iterations = 400, double tolerance = 1e-4,
                             int window = 10) {
  using V = math::Vec3<double>;
  const std::size_t n = x.size();
  if (bonds.empty() || n == 0) return 0.0;
  typename BondLaw::Params elastic = params;
  elastic.tensile_strength = std::numeric_limits<T>::max();
  elastic.shear_strength = std::numeric_limits<T>::max();
  // K alone: the virtual velocities below are displacement directions, not motion.
  if constexpr (requires { elastic.damping_normal; }) {
    elastic.damping_normal = elastic.damping_shear = elastic.damping_twist = elastic.damping_bending = T(0);
  }
  const BondLaw law{};

  std::vector<V> u(n), th(n), fu(n), ft(n);
  std::vector<V> bond_force(bonds.size()), bond_moment(bonds.size()), bond_point(bonds.size());
  // Free translation components of element k (1) and held ones (0).
  auto t_mask = [&](std::size_t k) { return !(flags[k] & 1u) ? V{1, 1, 1} : (flags[k] & 4u ? V{0, 0, 1} : V{}); };
  auto masked = [](const V& a, const V& m) { return V{a.x * m.x, a.y * m.y, a.z * m.z}; };
  auto any_t = [&](std::size_t k) { return !(flags[k] & 1u) || (flags[k] & 4u); };
  auto free_r = [&](std::size_t k) { return !(flags[k] & 2u); };
  // Start: a fixed pseudo-random vector (splitmix64), so the result is reproducible.
  std::uint64_t seed = 0x9e3779b97f4a7c15ull;
  auto next = [&seed] {
    std::uint64_t z = (seed += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) / double(1ull << 53) - 0.5;
  };
  for (std::size_t k = 0; k < n; ++k) {
    u[k] = any_t(k) ? masked(V{next(), next(), next()}, t_mask(k)) : V{};
    // Rotations scaled by 1/r so both parts displace the bond ends alike.
    th[k] = free_r(k) ? V{next(), next(), next()} / double(radius[k]) : V{};
  }
  double r_min = double(radius[0]);
  for (const T r : radius) r_min = std::min(r_min, double(r));

  double lambda = 0, history_start = 0;
  for (int it = 0; it < max_iterations; ++it) {
    // Normalise in the mass norm: u.Mu = 1.
    double norm2 = 0, umax = 0;
    for (std::size_t k = 0; k < n; ++k) {
      norm2 += double(mass[k]) * math::norm2(u[k]) + math::norm2(th[k]) / double(inv_inertia[k]);
      umax = std::max({umax, math::norm(u[k]), math::norm(th[k]) * double(radius[k])});
    }
    if (!(norm2 > 0)) return 0.0;
    const double s = 1 / std::sqrt(norm2);
    for (std::size_t k = 0; k < n; ++k) {
      u[k] = u[k] * s;
      th[k] = th[k] * s;
      fu[k] = {};
      ft[k] = {};
    }
    // The virtual displacement is sqrt(epsilon) of the smallest radius: far below any strain
    // that the law's geometric terms would bend, far above round-off in the length change. The
    // bond is evaluated in coordinates centred on x_i, so the scale of the domain costs no digits.
    const double eps = std::sqrt(double(std::numeric_limits<T>::epsilon())) * r_min / (umax * s);
    // The bond loads are independent: evaluated in parallel, summed below in bond order.
    host_parallel_ranges(bonds.size(), [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b) {
        const auto [i, j] = bonds[b];
        if ((flags[i] & 8u) && (flags[j] & 8u)) {  // both in a dormant reservoir: all held
          bond_force[b] = bond_moment[b] = bond_point[b] = V{};
          continue;
        }
        const math::Vec3<T> dij = x[j] - x[i];
        typename BondLaw::State st = BondLaw::create(elastic, math::Vec3<T>{}, dij, radius[i], radius[j]);
        const bonds::BondKinematics<T> kin{vec_cast<T>(u[i] * eps),
                                           dij + vec_cast<T>(u[j] * eps),
                                           vec_cast<T>(u[i]),
                                           vec_cast<T>(u[j]),
                                           vec_cast<T>(th[i]),
                                           vec_cast<T>(th[j]),
                                           radius[i],
                                           radius[j]};
        const bonds::BondLoad<T> load = law.update(elastic, kin, st, T(eps));
        bond_force[b] = vec_cast<double>(load.force) / eps;
        bond_moment[b] = vec_cast<double>(load.moment) / eps;
        bond_point[b] = vec_cast<double>(load.point);
      }
    });
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      const auto [i, j] = bonds[b];
      const V f = bond_force[b], m = bond_moment[b];
      const V ci = bond_point[b], cj = ci - vec_cast<double>(x[j] - x[i]);  // arms from i and j
      // K u = minus the restoring load, on i and on j (BondPass's arms and signs).
      fu[i] -= f;
      ft[i] -= math::cross(ci, f) + m;
      fu[j] += f;
      ft[j] -= math::cross(cj, -f) - m;
    }
    double uku = 0;
    for (std::size_t k = 0; k < n; ++k) {
      fu[k] = masked(fu[k], t_mask(k));
      if (!free_r(k)) ft[k] = {};
      uku += math::dot(u[k], fu[k]) + math::dot(th[k], ft[k]);
      u[k] = fu[k] / double(mass[k]);
      th[k] = ft[k] * double(inv_inertia[k]);
    }
    lambda = std::max(lambda, uku);
    if (it % window == 0) {
      if (it > 0 && lambda - history_start <= tolerance * lambda) break;
      history_start = lambda;
    }
  }
  return lambda;
}

/// Critical step of velocity Verlet for an undamped frequency omega (rad/s) whose mode has the
/// damping ratio zeta: omega dt <= 2 (sqrt(1 + zeta^2) - zeta), the central-difference limit
/// (Hughes 1987, The Finite Element Method, sec. 9.1; the half-step velocities that our passes
/// feed to velocity-dependent forces give the same limit, checked by iterating the scheme).
inline double damped_critical_step(double omega, double zeta) {
  return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
}

}  // namespace icedem::detail
