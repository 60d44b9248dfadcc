// SPDX-License-Identifier: MIT
// The named functors of one step that move elements and evaluate element pairs and bonds;
// the same source runs on the host backends and on CUDA. Walls: engine/wall_pass.hpp; the
// gather and the second half-step: engine/element_pass.hpp.
#pragma once

#include <cstddef>
#include <limits>
#include <type_traits>

#include "icedem/bonds/concepts.hpp"
#include "icedem/contact/concepts.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/views.hpp"
#include "icedem/integrators/concepts.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/neighbor/history.hpp"
#include "icedem/shapes/concepts.hpp"

// Blocks of 256 threads per multiprocessor that the CUDA backend asks of the heavy passes
// (backends/cuda.hpp, __launch_bounds__): it caps their registers at 65536 / (256 x blocks).
// Compiled without a cap (1) BondPass took 106 registers and ElementPass 128, 2 blocks = 25 %
// occupancy, and both ran far below the card's bandwidth (ncu, H200, bench/RESULTS.md).
#ifndef ICEDEM_CUDA_PASS_BLOCKS
#define ICEDEM_CUDA_PASS_BLOCKS 3
#endif

namespace icedem::detail {

inline constexpr int pass_blocks = ICEDEM_CUDA_PASS_BLOCKS;

/// Integrator first half: kick and drift; elements with prescribed motion keep their velocity.
/// It also checks the neighbour lists: an element that has moved more than `reach` from its
/// position at the last rebuild raises `moved` (reach2 < 0: rebuild whatever the motion). This
/// replaces a separate maximum-displacement reduction per step (measured 0.54 ms of a 0.8 ms
/// step of the 183,310-sphere cone on an H200: it ran in too few threads).
template <class Integrator, class T>
struct DriftPass {
  ElementView<T> e;
  T dt;
  const math::Vec3<T>* x_ref;
  T reach2;
  unsigned* moved;
  ICEDEM_HD void operator()(Index i) const {
    const unsigned char fl = e.flags[i];
    if (fl & retired) return;
    if constexpr (integrators::OrientedIntegrator<Integrator>) {
      integrators::OrientedMotion<T> m{e.x[i], e.v[i], e.w[i], e.q[i]};
      if (fl & fixed_rotation) {
        // A prescribed spin turns the body at that spin, whatever its inertia.
        m.v += moving_force(fl, e.f[i]) * (T(0.5) * dt * e.inv_mass[i]);
        m.x += m.v * dt;
        m.q = math::normalized(math::from_rotation_vector(m.w * dt) * m.q);
      } else {
        Integrator::first_half(m, moving_force(fl, e.f[i]), e.t[i], e.inv_mass[i], e.inv_principal[i], dt);
      }
      e.x[i] = m.x;
      e.v[i] = m.v;
      e.w[i] = m.w;
      e.q[i] = m.q;
      if (math::norm2(m.x - x_ref[i]) > reach2) raise_flag(moved);
    } else {
      integrators::Motion<T> m{e.x[i], e.v[i], e.w[i]};
      Integrator::first_half(m, moving_force(fl, e.f[i]), fl & fixed_rotation ? math::Vec3<T>{} : e.t[i], e.inv_mass[i],
                             e.inv_inertia[i], dt);
      e.x[i] = m.x;
      e.v[i] = m.v;
      e.w[i] = m.w;
      if (math::norm2(m.x - x_ref[i]) > reach2) raise_flag(moved);
    }
  }
};

/// Sets the velocity of the elements with prescribed translation.
template <class T>
struct SetPrescribedVelocity {
  math::Vec3<T>* v;
  const unsigned char* flags;
  math::Vec3<T> value;
  unsigned char only = fixed_translation;  // the flag an element must have: dormant = the reservoir alone
  ICEDEM_HD void operator()(Index i) const {
    const unsigned char fl = flags[i];
    if (fl & only) v[i] = fl & free_heave ? math::Vec3<T>{value.x, value.y, v[i].z} : value;
  }
};

/// Contact law of elements i and j, written to slot p of `out` (zero, and history reset, when
/// they are apart). Shared by ContactPass and by BondPass for the pairs of broken bonds.
template <class Shape, class Law, class T>
ICEDEM_HD ICEDEM_INLINE void element_contact(const ElementView<T>& e, Index i, Index j, typename Law::History& history,
                                             const MaterialTable<Law, T>& materials, const Law& law, T dt,
                                             const PairOut<T>& out, PairIndex p) {
  // Bounding spheres apart by more than round-off (the broad phase's own test, the radius bounds
  // the shape): no contact, so skip the narrow phase's square root and divisions. Most
  // candidate pairs of a granular bed are such (2.6 candidates per contact in the peers' settle,
  // bench/NOTES.md); the margin keeps every pair the narrow phase would touch, bit for bit.
  const auto apart = [&] {
    history = {};
    out.force[p] = {};
    out.torque_i[p] = {};
    out.energy[p] = T(0);
  };
  const math::Vec3<T> gap = e.x[j] - e.x[i];
  const T reach = e.radius[i] + e.radius[j];
  if (math::norm2(gap) > reach * reach * (T(1) + T(64) * std::numeric_limits<T>::epsilon())) return apart();
  const auto pc = Shape::pair_contact(e.x[i], e.radius[i], e.mass[i], e.x[j], e.radius[j], e.mass[j]);
  if (pc.geometry.overlap <= T(0)) return apart();
  const math::Vec3<T> ai = pc.point - e.x[i], aj = pc.point - e.x[j];
  const contact::RelativeMotion<T> rel{(e.v[j] + math::cross(e.w[j], aj)) - (e.v[i] + math::cross(e.w[i], ai)),
                                       e.w[j] - e.w[i]};
  const auto& pm = materials(e.material[i], e.material[j]);
  const contact::ContactForce<T> cf = law(pm, pc.geometry, rel, history, dt);
  out.force[p] = cf.force;
  out.torque_i[p] = math::cross(ai, cf.force) + cf.moment;
  out.energy[p] = cf.energy;
}

/// Contact law of elements i and j of a shape that touches in up to K points: each point the
/// shape emits (Shape::pair_contacts, in its fixed order) meets the contact law with the
/// history its key held at the last step (from rest for a new key), and the points' forces,
/// torques and energies are summed in emission order into the pair's slot p: no atomics, the
/// same sum on every backend. The K history slots of the pair are `slots`; a key the shape no
/// longer emits leaves its history behind. A shape emits at most K points (its contract). A
/// shape with a table reads it through `table` (shapes::TabledShape). The shape's PairStatus
/// of the pair (cores intersecting, points dropped beyond K, depth) goes to `status[p]`, one
/// plain store per pair and step, which the run guard's health reduces in a fixed order.
template <class Shape, class Law, class T>
ICEDEM_HD ICEDEM_INLINE void element_contacts(const ElementView<T>& e, const typename Shape::Geometry* geometry,
                                              const shapes::table_view_t<Shape>& table, Index i, Index j,
                                              neighbor::KeyedHistory<typename Law::History>* slots,
                                              const MaterialTable<Law, T>& materials, const Law& law, T dt,
                                              const PairOut<T>& out, shapes::PairStatus<T>* status, PairIndex p) {
  constexpr int K = Shape::max_contacts_per_pair;
  using Slot = neighbor::KeyedHistory<typename Law::History>;
  Slot old[K], next[K];
  for (int k = 0; k < K; ++k) old[k] = slots[k];
  int n = 0;
  math::Vec3<T> force{}, torque_i{};
  T energy = T(0);
  const math::Vec3<T> xi = e.x[i], xj = e.x[j], vi = e.v[i], vj = e.v[j], wi = e.w[i], wj = e.w[j];
  const auto& pm = materials(e.material[i], e.material[j]);
  const shapes::Body<T, typename Shape::Geometry> bi{xi, e.q[i], geometry[i], e.mass[i]},
      bj{xj, e.q[j], geometry[j], e.mass[j]};
  const shapes::PairStatus<T> st = shapes::pair_contacts_of<Shape>(
      table, bi, bj, [&](unsigned key, const contact::ContactGeometry<T>& g, const math::Vec3<T>& point) {
        if (n == K || !(g.overlap > T(0))) return;
        typename Law::History h{};
        for (int k = 0; k < K; ++k)
          if (old[k].key == key + 1u) {
            h = old[k].history;
            break;
          }
        const math::Vec3<T> ai = point - xi, aj = point - xj;
        const contact::RelativeMotion<T> rel{(vj + math::cross(wj, aj)) - (vi + math::cross(wi, ai)), wj - wi};
        const contact::ContactForce<T> cf = law(pm, g, rel, h, dt);
        next[n++] = Slot{h, key + 1u};
        force += cf.force;
        torque_i += math::cross(ai, cf.force) + cf.moment;
        energy += cf.energy;
      });
  for (int k = 0; k < K; ++k) slots[k] = next[k];
  out.force[p] = force;
  out.torque_i[p] = torque_i;
  out.energy[p] = energy;
  status[p] = st;
}

/// Element-element contacts of the pairs that hold no bond: one law evaluation per pair (i < j).
/// The pair list leaves bonded pairs out (neighbor::build_pairs): each is the bond's, through
/// the bond law while it holds and the contact law once it has broken (BondPass). So level ice,
/// whose near pairs are nearly all bonded, keeps a short contact list.
/// Pairs of a shape with several contact points hold K keyed history slots each (p K to p K + K - 1)
/// and read the shape's geometry rows.
template <class Shape, class Law, class T>
struct ContactPass {
  static constexpr int cuda_min_blocks = pass_blocks;
  static constexpr int K = Shape::max_contacts_per_pair;
  using Slot = std::conditional_t<K == 1, typename Law::History, neighbor::KeyedHistory<typename Law::History>>;
  ElementView<T> e;
  PairView<Slot> pairs;
  MaterialTable<Law, T> materials;
  PairOut<T> out;
  T dt;
  Law law;
  const typename Shape::Geometry* geometry = nullptr;  // per element; shapes whose row is not the radius
  shapes::table_view_t<Shape> table{};                 // the shape's table (shapes::TabledShape)
  shapes::PairStatus<T>* status = nullptr;             // per pair, K > 1 only (the run guard's health)

  ICEDEM_HD void operator()(PairIndex p) const {
    if constexpr (K == 1)
      element_contact<Shape>(e, pairs.i[p], pairs.j[p], pairs.history[p], materials, law, dt, out, p);
    else
      element_contacts<Shape>(e, geometry, table, pairs.i[p], pairs.j[p], pairs.history + std::size_t(p) * K, materials,
                              law, dt, out, status, p);
  }
};

/// Bonds: one bond-law evaluation per intact bond, the step of failure and its place recorded;
/// the pair of a broken bond touches through the contact law, its history kept per bond (a
/// bond never heals, so the pair is the bond's for good). The contact energy slot of a bond is
/// written only once it has broken (zero before: the bond's elastic energy is BondLaw::energy).
template <class BondLaw, class Shape, class Law, class T>
struct BondPass {
  static constexpr int cuda_min_blocks = pass_blocks;
  ElementView<T> e;
  BondView<typename BondLaw::State, typename Law::History, T> bonds;
  typename BondLaw::Params params;
  MaterialTable<Law, T> materials;
  PairOut<T> out;
  std::uint32_t step;
  T dt;
  BondLaw law;
  Law contact_law;
  bool form_at_release = false;  // Settings::bonds_form_at_release
  const unsigned char* loose;    // with it: LoosePass's, per element

  ICEDEM_HD void operator()(PairIndex b) const {
    const Index i = bonds.i[b], j = bonds.j[b];
    const unsigned char fi = e.flags[i], fj = e.flags[j];
    if ((fi & fj) & dormant) return;  // at rest in the rigid reservoir: its outputs stay zero
    // Between the reservoir and the live ice: no bond until release forms it (FormAtRelease).
    // Nor a contact with the domain's intact rear, which heaves and pitches while the reservoir
    // only translates: touching it, the rigid reservoir would clamp it (issue 10: breaks ahead
    // of the feed line). But a loose piece (no intact bond to live ice) that the reservoir
    // catches up with is pushed by it through the contact law, as ice on ice: a bonded pair is
    // not in the contact list, and without this the piece sank into the reservoir unopposed (a
    // run guard trip at 0.53 r of overlap).
    if (form_at_release && ((fi | fj) & dormant)) {
      if (loose[(fi & dormant) ? j : i]) {
        element_contact<Shape>(e, i, j, bonds.history[b], materials, contact_law, dt, out, b);
      } else {
        bonds.history[b] = {};
        out.force[b] = {};
        out.torque_i[b] = {};
        out.energy[b] = T(0);
      }
      return;
    }
    if ((fi | fj) & retired) {
      out.force[b] = {};
      out.torque_i[b] = {};
      out.energy[b] = T(0);
      return;
    }
    typename BondLaw::State& state = bonds.state[b];
    if (state.mode == bonds::BreakMode::intact) {
      bonds::BondKinematics<T> k{e.x[i], e.x[j], e.v[i], e.v[j], e.w[i], e.w[j], e.radius[i], e.radius[j]};
      if (BondLaw::damped(params)) {
        k.mi = e.mass[i];
        k.mj = e.mass[j];
        k.ii = T(1) / e.inv_inertia[i];
        k.ij = T(1) / e.inv_inertia[j];
      }
      const bonds::BondLoad<T> load = law.update(params, k, state, dt);
      if (state.mode == bonds::BreakMode::intact) {
        out.force[b] = load.force;
        out.torque_i[b] = math::cross(load.point - k.xi, load.force) + load.moment;
        return;
      }
      bonds.break_step[b] = step;
      bonds.break_point[b] = load.point;
    }
    // Broken, now or before: the contact law acts from the step of the break on (a pair sheared
    // apart while pressed together feels no gap in its load). One call site, one inlined copy.
    element_contact<Shape>(e, i, j, bonds.history[b], materials, contact_law, dt, out, b);
  }
};
/// Whether centre p lies in the box [lo, hi].
template <class T>
ICEDEM_HD inline bool in_box(const math::Vec3<T>& p, const math::Vec3<T>& lo, const math::Vec3<T>& hi) {
  return p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x && p.y <= hi.y && p.z <= hi.z;
}

/// Forms afresh (BondLaw::create at the current geometry) each intact bond from a live element
/// to a dormant one that ReleaseInBox is about to free: with Settings::bonds_form_at_release
/// such a bond has carried nothing while the reservoir moved, and the new ice freezes onto the
/// domain where it meets it. A bond between two freed elements keeps its state: the reservoir
/// moved them rigidly, their bond is still at rest. Run before ReleaseInBox.
template <class BondLaw, class History, class T>
struct FormAtRelease {
  const math::Vec3<T>* x;
  const T* radius;
  const unsigned char* flags;
  const Index* bi;
  const Index* bj;
  typename BondLaw::State* state;
  History* history;  // a loose piece's contact with the reservoir, which the bond replaces
  typename BondLaw::Params params;
  math::Vec3<T> lo, hi;
  ICEDEM_HD void operator()(PairIndex b) const {
    const Index i = bi[b], j = bj[b];
    const unsigned char fi = flags[i], fj = flags[j];
    if (!((fi ^ fj) & dormant) || ((fi | fj) & retired)) return;  // not one dormant end and one live
    const Index d = (fi & dormant) ? i : j;
    if (!in_box(x[d], lo, hi) || state[b].mode != bonds::BreakMode::intact) return;
    state[b] = BondLaw::create(params, x[i], x[j], radius[i], radius[j]);
    history[b] = {};
  }
};

/// An element's intact bonds to live elements (neither dormant nor retired), as LoosePass and
/// MatchReleasedMotion read them: its rows by lower end, then by upper end, from the last
/// step's breaks.
struct LiveBonds {
  Rows rows;
  const Index* bi;
  const Index* bj;
  const std::uint32_t* break_step;  // all ones while intact
  const unsigned char* flags;
  /// Calls f(bond, partner) for each, in row order, while f returns true.
  template <class F>
  ICEDEM_HD void each(Index k, F&& f) const {
    const auto live = [&](PairIndex b, Index p) {
      return break_step[b] == 0xffffffffu && !(flags[p] & (dormant | retired));
    };
    for (PairIndex q = rows.offset[k]; q < rows.offset[k + 1]; ++q)
      if (live(q, bj[q]) && !f(q, bj[q])) return;
    for (PairIndex q = rows.offset_j[k]; q < rows.offset_j[k + 1]; ++q) {
      const PairIndex b = rows.by_j[q];
      if (live(b, bi[b]) && !f(b, bi[b])) return;
    }
  }
};

/// Whether each element is a loose piece (Settings::bonds_form_at_release): live, and without
/// an intact bond to another live element (its bonds broken, or only waiting ones to the
/// reservoir). Read from the last step's breaks before BondPass, so that no bond pass reads
/// what another writes.
struct LoosePass {
  LiveBonds bonds;
  unsigned char* loose;
  ICEDEM_HD void operator()(Index k) const {
    bool out = !(bonds.flags[k] & (dormant | retired));
    if (out) bonds.each(k, [&](PairIndex, Index) { return out = false; });
    loose[k] = out ? 1 : 0;
  }
};

/// The motion a freed element takes with Settings::bonds_form_at_release. The reservoir stands
/// for the far field's drift: it moves in x and y only (following the viscous band), and has no
/// heave and no pitch, which are the domain's rear face's own. So a freed element keeps the
/// reservoir's horizontal velocity and takes the vertical velocity and the spin of the live ice
/// it freezes onto: the mean over its intact bonds to live elements of each partner's rigid
/// motion carried to it, (v_p + w_p x (x_k - x_p)).z and w_p. FormAtRelease makes the junction's
/// displacement continuous (the bond formed at the current geometry); this makes its velocity
/// continuous too. Left at the reservoir's motion, a freed element met its new bond with the
/// face's heave as a jump dv, a jolt of about sqrt(k m) dv: 24 N for 0.078 m/s at the feed
/// line's corner, the bond's strength, broken 0.3 ms after release (issue 10). An element freed
/// without a live partner keeps the reservoir's motion. Element-indexed: it writes only dormant
/// elements in the box and reads only live ones. Run after FormAtRelease, before ReleaseInBox.
template <class T>
struct MatchReleasedMotion {
  LiveBonds bonds;
  const math::Vec3<T>* x;
  math::Vec3<T>* v;
  math::Vec3<T>* w;
  math::Vec3<T> lo, hi;
  ICEDEM_HD void operator()(Index k) const {
    if (!(bonds.flags[k] & dormant) || !in_box(x[k], lo, hi)) return;
    math::Vec3<T> sum_v{}, sum_w{};
    unsigned n = 0;
    bonds.each(k, [&](PairIndex, Index p) {
      sum_v += v[p] + math::cross(w[p], x[k] - x[p]);
      sum_w += w[p];
      ++n;
      return true;
    });
    if (n == 0) return;
    v[k].z = sum_v.z / T(n);
    w[k] = sum_w / T(n);
  }
};

/// Frees the dormant elements whose centres lie in [lo, hi]: they leave the reservoir at the
/// velocity it drove them with (with Settings::bonds_form_at_release, at that of the live ice
/// they freeze onto: MatchReleasedMotion).
template <class T>
struct ReleaseInBox {
  const math::Vec3<T>* x;
  unsigned char* flags;
  math::Vec3<T> lo, hi;
  ICEDEM_HD void operator()(Index i) const {
    if (!(flags[i] & dormant)) return;
    if (in_box(x[i], lo, hi)) flags[i] = 0;
  }
};

/// Makes the viscous band (Settings::boundary) the free elements whose centres lie in [lo, hi],
/// and only those: a band fixed in space that the drifting ice passes through, as at a fed
/// sheet's feed line. Prescribed, dormant and retired elements are left alone.
template <class T>
struct ViscousBandInBox {
  const math::Vec3<T>* x;
  unsigned char* flags;
  math::Vec3<T> lo, hi;
  ICEDEM_HD void operator()(Index i) const {
    if (flags[i] & ~viscous_boundary) return;
    flags[i] = in_box(x[i], lo, hi) ? viscous_boundary : 0;
  }
};

/// Retires the live elements whose centres lie outside [lo, hi]: they stop where they are.
template <class T>
struct RetireOutside {
  ElementView<T> e;
  unsigned char* flags;
  math::Vec3<T> lo, hi;
  ICEDEM_HD void operator()(Index i) const {
    if (flags[i] & (dormant | retired)) return;
    if (in_box(e.x[i], lo, hi)) return;
    flags[i] = retired_flags;
    e.v[i] = {};
    e.w[i] = {};
    e.f[i] = {};
    e.t[i] = {};
  }
};
}  // namespace icedem::detail
