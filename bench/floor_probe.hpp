// SPDX-License-Identifier: MIT
// The floor probe (issue 14, item 1): what the bonded step's data layout can reach on a backend.
// It runs only the bare bond update and the per-element gather on the slab's own bonds, in the
// engine's layout (bond ends as two index columns, the bond law's State array, one force and one
// torque per bond, rows by lower end and by upper end, Vec3 element columns), with none of the
// step's other work: no failure test, no flags, no water, no walls, no contact list, no rebuild
// check. Its rate is the most a step of this layout can do on the card; bonded_slab prints the
// real step's rate as a fraction of it. The probe's forces are a linear spring on the centre
// distance and on the increments of shear and rotation (the arithmetic of a parallel bond, less
// its moments' lever arms and its failure test), so the compiler cannot drop any load or store.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/core/types.hpp"
#include "icedem/engine/state.hpp"
#include "icedem/math/vec3.hpp"
#include "icedem/neighbor/pair_list.hpp"

namespace icedem::bench {

/// The bare bond update: state read and written, force and torque on the lower end written.
template <class State, class T>
struct ProbeBondPass {
  const Index* i;
  const Index* j;
  const math::Vec3<T>* x;
  const math::Vec3<T>* v;
  const math::Vec3<T>* w;
  State* state;
  math::Vec3<T>* force;
  math::Vec3<T>* torque;
  T kn, ks, kr, dt;

  ICEDEM_HD void operator()(PairIndex b) const {
    const Index a = i[b], c = j[b];
    State s = state[b];
    const math::Vec3<T> d = x[c] - x[a];
    const T len = math::norm(d);
    const math::Vec3<T> n = d / len;
    const math::Vec3<T> dv = v[c] - v[a] - math::cross(w[a] + w[c], d) * T(0.5);
    s.shear_force += math::tangential(dv, n) * (ks * dt);
    s.moment += (w[c] - w[a]) * (kr * dt);
    s.normal = n;
    state[b] = s;
    const math::Vec3<T> f = n * (kn * (len - s.length0)) + s.shear_force;
    force[b] = f;
    torque[b] = math::cross(d * T(0.5), f) + s.moment;
  }
};

/// The per-element gather (rows by lower end, then by upper end, as ElementPass::gather) and a
/// symplectic Euler update of v, w and x.
template <class T>
struct ProbeElementPass {
  const PairIndex* offset;
  const PairIndex* by_j;
  const PairIndex* offset_j;
  const Index* lower;
  const math::Vec3<T>* force;
  const math::Vec3<T>* torque;
  math::Vec3<T>* x;
  math::Vec3<T>* v;
  math::Vec3<T>* w;
  const T* inv_mass;
  const T* inv_inertia;
  T dt;

  ICEDEM_HD void operator()(Index e) const {
    const math::Vec3<T> xe = x[e];
    math::Vec3<T> f{}, t{};
    for (PairIndex q = offset[e]; q < offset[e + 1]; ++q) {
      f += force[q];
      t += torque[q];
    }
    for (PairIndex q = offset_j[e]; q < offset_j[e + 1]; ++q) {
      const PairIndex p = by_j[q];
      const math::Vec3<T> fp = force[p];
      f -= fp;
      t += math::cross(xe - x[lower[p]], fp) - torque[p];
    }
    const math::Vec3<T> ve = v[e] + f * (inv_mass[e] * dt);
    v[e] = ve;
    w[e] = w[e] + t * (inv_inertia[e] * dt);
    x[e] = xe + ve * dt;
  }
};

struct ProbeResult {
  int steps;
  double seconds;
  double particle_steps_per_s;
  double modelled_bytes_per_step;  // B, counted as bonded_slab's modelled_bytes counts
};

/// Least bytes one probe step moves: each array touched once, gathered neighbour reads cached.
template <class State, class T>
constexpr double probe_bytes(double n, double nb) {
  const double v3 = 3 * sizeof(T), s = sizeof(T);
  const double bond = nb * (2 * sizeof(Index) + 2 * sizeof(State) + 2 * v3);
  const double element =
      n * (4 * sizeof(PairIndex) + (3 * v3 + 2 * s) + 3 * v3) + nb * (2 * 2 * v3 + sizeof(PairIndex) + sizeof(Index));
  return bond + element;
}

/// Times `steps` probe steps on Backend over the bonds `ends` (lower end first, as the engine
/// stores them: sorted by lower end) between the elements at `x`, whose first bond states come
/// from `states`.
template <class Backend, class State, class T>
ProbeResult run_floor_probe(const std::vector<math::Vec3<T>>& x0, const std::vector<std::pair<Index, Index>>& ends,
                            const std::vector<State>& states, int steps) {
  using detail::raw;
  const std::size_t n = x0.size(), nb = ends.size();
  // The rows as the engine builds its bonds' (Simulation::upload_bonds): by lower end from the
  // counts, by upper end through neighbor::PairRows::index_by_j.
  std::vector<Index> hi(nb), hj(nb);
  std::vector<PairIndex> off(n + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    if (b > 0 && ends[b].first < ends[b - 1].first)
      throw std::invalid_argument("run_floor_probe: bonds not sorted by their lower end (bond " + std::to_string(b) +
                                  ")");
    hi[b] = ends[b].first;
    hj[b] = ends[b].second;
    ++off[hi[b] + 1];
  }
  std::partial_sum(off.begin(), off.end(), off.begin());
  neighbor::PairRows<Backend> rows;
  rows.i.assign(hi.begin(), hi.end());
  rows.j.assign(hj.begin(), hj.end());
  rows.offset.assign(off.begin(), off.end());
  rows.index_by_j(static_cast<Index>(n));
  using V3 = typename Backend::template vector<math::Vec3<T>>;
  using VT = typename Backend::template vector<T>;
  using VS = typename Backend::template vector<State>;
  V3 dx(x0.begin(), x0.end()), dv(n), dw(n), df(nb), dt_(nb);
  VT dinv_m(n, T(1) / T(3e-2)), dinv_i(n, T(1) / T(5e-6));
  VS ds(states.begin(), states.end());
  // Sea-ice bond of the slab (E 1 GPa on a 0.02 m sphere): k ~ E pi r^2 / (2 r), N/m.
  const T kn = T(6.3e7), ks = kn / T(2.5), kr = kn * T(4e-4), dt = T(1e-7);
  const ProbeBondPass<State, T> bond{raw(rows.i), raw(rows.j), raw(dx), raw(dv), raw(dw), raw(ds),
                                     raw(df),     raw(dt_),    kn,      ks,      kr,      dt};
  const ProbeElementPass<T> element{
      raw(rows.offset), raw(rows.by_j), raw(rows.offset_j), raw(rows.i), raw(df), raw(dt_), raw(dx),
      raw(dv),          raw(dw),        raw(dinv_m),        raw(dinv_i), dt};
  const auto step = [&] {
    Backend::for_each(nb, bond);
    Backend::for_each(n, element);
  };
  for (int k = 0; k < 10; ++k) step();  // warm-up: kernel loads, first touch
  Backend::synchronize();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) step();
  Backend::synchronize();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {steps, sec, double(n) * steps / sec, probe_bytes<State, T>(double(n), double(nb))};
}

}  // namespace icedem::bench
