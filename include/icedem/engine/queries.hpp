// SPDX-License-Identifier: MIT
// The backend state of a Simulation and what its results read of it: time and counts, element
// columns, contact pairs and forces, bonds and their break records, wall loads, energies,
// health, device bytes. Simulation (engine/simulation.hpp) derives from it and is the only one
// that writes the state (building, initialize, the step loop); a base of its own so that the
// simulation's file stays under 600 lines and the read side can be read apart from the step.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <thrust/copy.h>
#include <thrust/count.h>
#include <thrust/gather.h>
#include <thrust/iterator/counting_iterator.h>

#include "icedem/contact/material.hpp"
#include "icedem/core/types.hpp"
#include "icedem/engine/memory.hpp"
#include "icedem/engine/model.hpp"
#include "icedem/engine/reduce.hpp"
#include "icedem/engine/reductions.hpp"
#include "icedem/engine/results.hpp"
#include "icedem/engine/settings.hpp"
#include "icedem/engine/state.hpp"
#include "icedem/engine/walls.hpp"
#include "icedem/neighbor/history.hpp"
#include "icedem/neighbor/pair_list.hpp"
#include "icedem/shapes/concepts.hpp"

namespace icedem {

/// The state of a Simulation of policy bundle P on the backend (engine/state.hpp) and its
/// queries; Simulation derives from it, and it from Model (the host-side building).
template <class P>
class SimulationQueries : public Model<typename P::scalar, typename P::bond> {
  using ModelBase = Model<typename P::scalar, typename P::bond>;

 public:
  using Shape = typename P::shape;
  using Law = typename P::contact;
  using BondLaw = typename P::bond;
  using Integrator = typename P::integrator;
  using Backend = typename P::backend;
  using T = typename P::scalar;
  using V3 = math::Vec3<T>;
  using History = typename Law::History;
  /// The shape's per-element geometry row (a sphere's is its radius, stored once as `radius`).
  using Geometry = typename Shape::Geometry;
  static constexpr bool geometry_row = !std::is_same_v<Geometry, T>;
  /// Contact points of one element pair, each with its own history slot (keyed when K > 1).
  static constexpr int contacts_per_pair = Shape::max_contacts_per_pair;
  using PairSlot = std::conditional_t<contacts_per_pair == 1, History, neighbor::KeyedHistory<History>>;
  /// History slots per element-wall row (shapes::wall_slots_of): one per wall sphere of the
  /// shape, or K keyed slots of a shape that meets walls by its features (a polyhedron).
  static constexpr int wall_slots = shapes::wall_slots_of<Shape>();
  using WallSlot = std::conditional_t<shapes::wall_features_of<Shape>(), neighbor::KeyedHistory<History>, History>;
  using BondState = typename BondLaw::State;
  using BondParams = typename BondLaw::Params;
  template <class U>
  using vec = typename Backend::template vector<U>;
  /// Whether the shape has a table shared by its elements (shapes::TabledShape: a polyhedron's
  /// cores), and the view of it that its functions read (shapes::NoTable for the others).
  static constexpr bool tabled = shapes::TabledShape<Shape>;
  using TableView = shapes::table_view_t<Shape>;

  // ---- results -----------------------------------------------------------------------------

  T time() const { return time_; }
  T dt() const { return dt_; }
  T critical_time_step() const { return dt_critical_; }
  const std::string& time_step_limit() const { return dt_limit_; }
  std::uint64_t step_count() const { return step_; }
  Index size() const { return n_; }
  std::size_t bond_count() const { return bonds_.i.size(); }
  std::size_t pair_count() const { return contacts_.rows.size(); }
  /// Element-wall candidate rows of the last rebuild.
  std::size_t wall_row_count() const { return walls_.triangle.size(); }
  std::uint64_t rebuild_count() const { return rebuilds_; }
  unsigned wall_count() const { return static_cast<unsigned>(wall_info_.size()); }
  const Settings<T>& settings() const { return settings_; }
  const std::vector<contact::Material>& materials() const { return materials_; }
  const BondParams& bond_params() const { return bond_params_; }

  HostState<T> state() const {
    HostState<T> s;
    s.x = detail::to_host(elements_.x);
    s.v = detail::to_host(elements_.v);
    s.w = detail::to_host(elements_.w);
    s.f = detail::to_host(elements_.f);
    s.t = detail::to_host(elements_.t);
    s.radius = detail::to_host(elements_.radius);
    return s;
  }
  V3 position(Index i) const { return elements_.x[i]; }
  V3 velocity(Index i) const { return elements_.v[i]; }
  V3 spin(Index i) const { return elements_.w[i]; }
  V3 force(Index i) const { return elements_.f[i]; }
  V3 torque(Index i) const { return elements_.t[i]; }
  /// Orientation of element i, body to world (oriented shapes).
  math::Quat<T> orientation(Index i) const requires(Shape::oriented) { return elements_.q[i]; }
  /// Every element's orientation, body to world, copied to the host once (oriented shapes).
  std::vector<math::Quat<T>> orientations() const requires(Shape::oriented) { return detail::to_host(elements_.q); }
  T mass(Index i) const { return elements_.mass[i]; }

  /// Current contact candidate pairs (i < j, within ri + rj + skin at the last rebuild, no bond
  /// between them: the pair of a bond, broken or not, is the bond's, see BondPass).
  std::vector<std::pair<Index, Index>> contact_pairs() const {
    const auto a = detail::to_host(contacts_.rows.i), b = detail::to_host(contacts_.rows.j);
    std::vector<std::pair<Index, Index>> out(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = {a[k], b[k]};
    return out;
  }
  /// Contact force on the lower element of each candidate pair, N (zero when apart); the
  /// contacts of broken bonds' pairs are in bond_forces().
  std::vector<V3> contact_forces() const { return detail::to_host(contacts_.out.force); }
  /// Force on the lower element of each bond, N: the bond's while it holds, then the contact
  /// law's between its two elements (zero when apart).
  std::vector<V3> bond_forces() const { return detail::to_host(bonds_.out.force); }

  /// Bond ends (host copy).
  std::vector<std::pair<Index, Index>> bond_ends() const {
    const auto a = detail::to_host(bonds_.i), b = detail::to_host(bonds_.j);
    std::vector<std::pair<Index, Index>> out(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = {a[k], b[k]};
    return out;
  }
  /// Bond states (host copy).
  std::vector<BondState> bond_states() const { return detail::to_host(bonds_.state); }
  std::size_t broken_bond_count() const {
    if constexpr (!BondLaw::enabled) return 0;
    return static_cast<std::size_t>(
        thrust::count_if(Backend::policy(), bonds_.break_step.begin(), bonds_.break_step.end(), detail::NotIntact{}));
  }
  /// Bonds broken at or after step `since`, in bond order. Found and gathered on the backend,
  /// then copied back in one piece per field (a burst of breaks costs no copy per break).
  std::vector<BreakEvent<T>> breaks_since(std::uint64_t since) const {
    std::vector<BreakEvent<T>> out;
    if constexpr (BondLaw::enabled) {
      const PairIndex nb = static_cast<PairIndex>(bonds_.i.size());
      break_ids_.resize(nb);
      auto end = thrust::copy_if(
          Backend::policy(), thrust::counting_iterator<PairIndex>(0), thrust::counting_iterator<PairIndex>(nb),
          break_ids_.begin(), detail::BrokenSince{detail::raw(bonds_.break_step), static_cast<std::uint32_t>(since)});
      const auto count = static_cast<std::size_t>(end - break_ids_.begin());
      if (count == 0) return out;
      auto gathered = [&](const auto& field) {
        vec<typename std::decay_t<decltype(field)>::value_type> g(count);
        thrust::gather(Backend::policy(), break_ids_.begin(), end, field.begin(), g.begin());
        return detail::to_host(g);
      };
      const auto step = gathered(bonds_.break_step);
      const auto state = gathered(bonds_.state);
      const auto point = gathered(bonds_.break_point);
      const auto i = gathered(bonds_.i), j = gathered(bonds_.j);
      out.reserve(count);
      for (std::size_t k = 0; k < count; ++k)
        out.push_back({step[k], T(step[k]) * dt_, point[k], state[k].mode, i[k], j[k]});
    }
    return out;
  }

  /// Load on wall `wall` at the current step: the sum over its contacts in row order.
  WallLoad<T> wall_load(unsigned wall) const {
    const PairIndex nq = static_cast<PairIndex>(walls_.triangle.size());
    detail::WallLoadOf<T> src{detail::raw(walls_.force), detail::raw(walls_.moment), detail::raw(walls_.triangle),
                              detail::raw(walls_.wall_of), wall};
    return detail::deterministic_reduce<Backend>(src, nq, WallLoad<T>{}, detail::AddWallLoads<T>{}, wall_scratch_);
  }
  const std::string& wall_name(unsigned wall) const { return wall_info_.at(wall).name; }
  /// Element-wall contact points held at the last force pass (the keyed wall slots of a shape
  /// that meets walls by its features, shapes::wall_features_of; a host copy: tests, probes).
  std::size_t wall_contact_points() const requires(shapes::wall_features_of<Shape>()) {
    const auto h = detail::to_host(walls_.history);
    std::size_t n = 0;
    for (const auto& s : h) n += s.key != 0u ? 1u : 0u;
    return n;
  }
  /// Current placement of a wall's triangles (output). A step places only the triangles that
  /// elements are near: the rest are placed here, on the backend, as a rebuild would.
  std::vector<Triangle<T>> wall_triangles(unsigned wall) const {
    vec<Triangle<T>> placed(walls_.reference.size());
    Backend::for_each(placed.size(), wall_placement(detail::raw(placed)));
    const auto all = detail::to_host(placed);
    const auto& w = wall_info_.at(wall);
    const unsigned last = wall + 1 < wall_info_.size() ? wall_info_[wall + 1].first : static_cast<unsigned>(all.size());
    return std::vector<Triangle<T>>(all.begin() + w.first, all.begin() + last);
  }

  Energies<T> energies() const {
    detail::KineticEnergy<T> ke{detail::raw(elements_.v),
                                detail::raw(elements_.w),
                                detail::raw(elements_.x),
                                detail::raw(elements_.mass),
                                detail::raw(elements_.inv_inertia),
                                detail::raw(elements_.flags),
                                settings_.gravity,
                                elements_.q.empty() ? nullptr : detail::raw(elements_.q),
                                elements_.inv_principal.empty() ? nullptr : detail::raw(elements_.inv_principal)};
    Energies<T> e =
        detail::deterministic_reduce<Backend>(ke, n_, Energies<T>{}, detail::AddEnergies<T>{}, energy_scratch_);
    e.contact = detail::deterministic_reduce<Backend>(detail::ReadScalar<T>{detail::raw(contacts_.out.energy)},
                                                      contacts_.rows.size(), T(0), detail::Plus{}, scalar_scratch_);
    if constexpr (BondLaw::enabled) {
      // The pairs of broken bonds touch through the contact law too (BondPass).
      e.contact += detail::deterministic_reduce<Backend>(detail::ReadScalar<T>{detail::raw(bonds_.out.energy)},
                                                         static_cast<PairIndex>(bonds_.i.size()), T(0), detail::Plus{},
                                                         scalar_scratch_);
      detail::BondEnergy<BondLaw, T> be{detail::raw(elements_.x), detail::raw(bonds_.i), detail::raw(bonds_.j),
                                        detail::raw(bonds_.state), bond_params_};
      e.bond = detail::deterministic_reduce<Backend>(be, static_cast<Index>(bonds_.i.size()), T(0), detail::Plus{},
                                                     scalar_scratch_);
    }
    return e;
  }

  /// The state's health now (Health: non-finite elements, the fastest, the live box, the
  /// deepest overlap over the contact pairs and the bonds; for a shape of several points per
  /// pair the depth, intersecting cores and dropped points its contact pass recorded at the
  /// last step): deterministic reductions, for the run guards (probes/guard.hpp) at their
  /// sample times.
  Health<T> health() const {
    require_initialized();
    const Health<T> none = Health<T>::none();
    Health<T> h = detail::deterministic_reduce<Backend>(
        detail::ElementHealth<T>{detail::raw(elements_.x), detail::raw(elements_.v), detail::raw(elements_.w),
                                 detail::raw(elements_.flags)},
        n_, none, detail::CombineHealth<T>{}, health_scratch_);
    if constexpr (!Shape::oriented) {
      const detail::CombineHealth<T> combine;
      h = combine(h, detail::deterministic_reduce<Backend>(
                         detail::PairOverlap<T>{detail::raw(contacts_.rows.i), detail::raw(contacts_.rows.j),
                                                detail::raw(elements_.x), detail::raw(elements_.radius),
                                                detail::raw(elements_.flags)},
                         contacts_.rows.size(), none, combine, health_scratch_));
      if constexpr (BondLaw::enabled)
        h = combine(h,
                    detail::deterministic_reduce<Backend>(
                        detail::PairOverlap<T>{detail::raw(bonds_.i), detail::raw(bonds_.j), detail::raw(elements_.x),
                                               detail::raw(elements_.radius), detail::raw(elements_.flags)},
                        static_cast<Index>(bonds_.i.size()), none, combine, health_scratch_));
    } else if constexpr (contacts_per_pair > 1) {
      // The pass's record of each pair (shapes::PairStatus), not a new narrow phase: the same
      // numbers the step's forces came from, reduced in the pairs' order.
      h = detail::CombineHealth<T>{}(
          h, detail::deterministic_reduce<Backend>(
                 detail::PairStatusHealth<T>{detail::raw(contacts_.rows.i), detail::raw(contacts_.rows.j),
                                             detail::raw(contacts_.status), detail::raw(elements_.flags)},
                 contacts_.rows.size(), none, detail::CombineHealth<T>{}, health_scratch_));
    }
    if constexpr (shapes::wall_features_of<Shape>()) {
      // The wall pass's record of each row: the points dropped beyond K there.
      h = detail::CombineHealth<T>{}(
          h, detail::deterministic_reduce<Backend>(detail::WallStatusHealth<T>{detail::raw(walls_.status)},
                                                   static_cast<Index>(walls_.status.size()), none,
                                                   detail::CombineHealth<T>{}, health_scratch_));
    }
    return h;
  }

  /// Bytes held on the backend by the state's columns (engine/state.hpp, neighbor/pair_list.hpp)
  /// at their capacity, the lists of the previous rebuild included: what engine/memory.hpp's
  /// ColumnBytes estimates (tests/unit/test_limits.cpp compares them). Not counted: the shape's
  /// table, the pair-material table, the reductions' scratch (about a value per 16 rows).
  /// Benchmarks report it per element.
  std::size_t device_bytes() const {
    std::size_t b = 0;
    auto add = [&](const auto& v) { b += v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
    add(elements_.x);
    add(elements_.v);
    add(elements_.w);
    add(elements_.f);
    add(elements_.t);
    add(elements_.f_ext);
    add(elements_.x_ref);
    add(elements_.radius);
    add(elements_.mass);
    add(elements_.inv_mass);
    add(elements_.inv_inertia);
    add(elements_.material);
    add(elements_.flags);
    add(elements_.q);
    add(elements_.inv_principal);
    add(elements_.water_cell);
    add(geometry_);
    add(contacts_.rows.i);
    add(contacts_.rows.j);
    add(contacts_.rows.offset);
    add(contacts_.rows.by_j);
    add(contacts_.rows.offset_j);
    add(contacts_.old_rows.i);
    add(contacts_.old_rows.j);
    add(contacts_.old_rows.offset);
    add(contacts_.old_rows.by_j);
    add(contacts_.old_rows.offset_j);
    add(contacts_.history);
    add(contacts_.old_history);
    add(contacts_.out.force);
    add(contacts_.out.torque_i);
    add(contacts_.out.energy);
    add(contacts_.status);
    add(bonds_.i);
    add(bonds_.j);
    add(bonds_.offset);
    add(bonds_.by_j);
    add(bonds_.offset_j);
    add(bonds_.state);
    add(bonds_.out.force);
    add(bonds_.out.torque_i);
    add(bonds_.out.energy);
    add(bonds_.history);
    add(bonds_.break_step);
    add(bonds_.break_point);
    add(bonds_.loose);
    add(cells_.keys);
    add(cells_.sorted);
    add(cells_.begin);
    add(cells_.end);
    add(walls_.reference);
    add(walls_.current);
    add(walls_.listed);
    add(walls_.wall_of);
    add(walls_.material);
    add(walls_.begin);
    add(walls_.motion);
    add(walls_.grid);
    add(walls_.grid_cell_begin);
    add(walls_.grid_cell_triangles);
    add(walls_.box_lo);
    add(walls_.box_hi);
    add(walls_.offset);
    add(walls_.old_offset);
    add(walls_.triangle);
    add(walls_.old_triangle);
    add(walls_.history);
    add(walls_.old_history);
    add(walls_.force);
    add(walls_.moment);
    add(walls_.torque);
    add(walls_.status);
    return b;
  }
  /// Bytes of the shape's table on the backend (a polyhedron's cores; none for a shape without
  /// one), which device_bytes() leaves out: engine/memory.hpp's estimate counts it.
  std::size_t table_bytes() const { return std::size_t(shape_table_bytes(table_)); }

 protected:
  explicit SimulationQueries(Settings<T> settings) : settings_(settings) {}

  /// The wall triangles' placement at the current time, written to `into` (one slot per triangle).
  detail::PlaceTriangles<T> wall_placement(Triangle<T>* into) const {
    return {.reference = detail::raw(walls_.reference),
            .wall_of = detail::raw(walls_.wall_of),
            .motion = detail::raw(walls_.motion),
            .current = into,
            .t = time_};
  }

  using ModelBase::built_, ModelBase::materials_, ModelBase::bond_params_, ModelBase::wall_info_;

  void require_initialized() const {
    if (!built_) throw std::logic_error("call initialize() before stepping");
  }

  Settings<T> settings_;
  Index n_ = 0;
  T r_max_ = 0;
  T dt_ = 0, dt_critical_ = 0;
  std::string dt_limit_;
  T time_ = 0, t_build_ = 0;
  std::uint64_t step_ = 0, rebuilds_ = 0;

  // state on the backend (engine/state.hpp)
  detail::ElementColumns<Backend, T> elements_;
  // host staging of the shape rows (add_element with a geometry)
  std::vector<Geometry> h_geometry_;
  std::vector<math::Quat<T>> h_q_;
  std::size_t geometry_rows_ = 0;
  vec<unsigned> moved_ = vec<unsigned>(1, 0u);      // raised by DriftPass: lists need a rebuild
  vec<typename Law::template Pair<T>> pair_table_;  // the contact law's constants per material pair
  unsigned n_materials_ = 0;
  neighbor::CellIndex<Backend, T> cells_;
  detail::ContactColumns<Backend, PairSlot, T> contacts_;
  vec<Geometry> geometry_;  // the shape's row of each element, when it is not the radius
  // the shape's table (shapes::TabledShape): as handed over, and its copy on the backend
  struct NoColumns {
    template <class Other, class F>
    void zip(Other&, F&&) const {}
  };
  template <class S, bool = shapes::TabledShape<S>>
  struct ColumnsOf {
    using host = NoColumns;
    using backend = NoColumns;
  };
  template <class S>
  struct ColumnsOf<S, true> {
    using host = typename S::Table;
    using backend = typename S::template Columns<vec>;
  };
  typename ColumnsOf<Shape>::host h_table_;
  typename ColumnsOf<Shape>::backend table_;
  detail::BondColumns<Backend, BondState, History, T> bonds_;
  detail::WallColumns<Backend, WallSlot, T> walls_;
  T band_mass0_ = 0;  // the viscous band's mass at initialize(), kg (set_viscous_band)

  /// Mass and momentum of the viscous band (the elements flagged viscous_boundary).
  detail::Momentum<T> band_momentum() const {
    return detail::deterministic_reduce<Backend>(
        detail::BandMomentum<T>{detail::raw(elements_.v), detail::raw(elements_.mass), detail::raw(elements_.flags)},
        n_, detail::Momentum<T>{}, detail::AddMomenta<T>{}, momentum_scratch_);
  }

  // reduction scratch
  mutable vec<T> scalar_scratch_;
  mutable vec<detail::Momentum<T>> momentum_scratch_;
  mutable vec<PairIndex> break_ids_;  // breaks_since: ids of the bonds found
  mutable vec<detail::Box<T>> box_scratch_;
  mutable vec<Energies<T>> energy_scratch_;
  mutable vec<WallLoad<T>> wall_scratch_;
  mutable vec<Health<T>> health_scratch_;
};

}  // namespace icedem
