// SPDX-License-Identifier: MIT
// The simulation: element state on the backend and the step loop of DESIGN.md sec. 2.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <thrust/copy.h>
#include <thrust/count.h>
#include <thrust/fill.h>
#include <thrust/gather.h>
#include <thrust/host_vector.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/scan.h>

#include "icedem/contact/material.hpp"
#include "icedem/core/kernels.hpp"
#include "icedem/core/policies.hpp"
#include "icedem/core/reduce.hpp"
#include "icedem/core/stability.hpp"
#include "icedem/geometry/mesh.hpp"
#include "icedem/io/archive.hpp"
#include "icedem/neighbor/pair_list.hpp"

namespace icedem {

/// Run-wide settings, SI units.
template <class T>
struct Settings {
  T dt = T(0);                       ///< time step, s; 0 = dt_safety x critical step
  T dt_safety = T(0.25);             ///< fraction of the critical step used when dt = 0, (0, 1]
  T skin = T(0);                     ///< Verlet skin, m; 0 = 0.2 x largest radius
  math::Vec3<T> gravity{T(0), T(0), -T(9.81)};  ///< m/s^2
  T local_damping = T(0);            ///< Cundall local damping alpha, [0, 1)
  Water<T> water{};
};

/// A bond break: when, where, how, between which elements.
template <class T>
struct BreakEvent {
  std::uint64_t step;
  T time;
  math::Vec3<T> point;
  bonds::BreakMode mode;
  Index i, j;
};

/// Host copy of the element state (output, tests).
template <class T>
struct HostState {
  std::vector<math::Vec3<T>> x, v, w, f, t;
  std::vector<T> radius;
};

/// Load of the elements on one wall: force and moment about the wall's pivot.
template <class T>
struct WallLoad {
  math::Vec3<T> force, moment;
};

template <class T>
struct Energies {
  T kinetic_translation = T(0);  ///< J
  T kinetic_rotation = T(0);     ///< J
  T bond = T(0);                 ///< elastic energy in intact bonds, J
  T contact = T(0);              ///< elastic energy in element-element contacts, J
  T gravity = T(0);              ///< m g . x summed (potential relative to the origin), J
};

namespace detail {
template <class T>
struct Box {
  math::Vec3<T> lo, hi;
};
template <class T>
struct MinMax {
  ICEDEM_HD Box<T> operator()(const Box<T>& a, const Box<T>& b) const {
    return {{a.lo.x < b.lo.x ? a.lo.x : b.lo.x, a.lo.y < b.lo.y ? a.lo.y : b.lo.y, a.lo.z < b.lo.z ? a.lo.z : b.lo.z},
            {a.hi.x > b.hi.x ? a.hi.x : b.hi.x, a.hi.y > b.hi.y ? a.hi.y : b.hi.y, a.hi.z > b.hi.z ? a.hi.z : b.hi.z}};
  }
};
/// The box of one element's centre; empty (lo > hi) for a retired element, which the grid
/// need not cover.
template <class T>
struct PointBox {
  const math::Vec3<T>* x;
  const unsigned char* flags;
  ICEDEM_HD Box<T> operator()(Index k) const {
    if (flags[k] & retired) {
      const T big = std::numeric_limits<T>::max();
      return {{big, big, big}, {-big, -big, -big}};
    }
    return {x[k], x[k]};
  }
};
/// Kinetic and gravitational energy of one live element (a dormant reservoir's rigid drift and
/// a retired element count for nothing).
template <class T>
struct KineticEnergy {
  const math::Vec3<T>* v;
  const math::Vec3<T>* w;
  const math::Vec3<T>* x;
  const T* mass;
  const T* inv_inertia;
  const unsigned char* flags;
  math::Vec3<T> g;
  ICEDEM_HD Energies<T> operator()(Index k) const {
    Energies<T> e;
    if (flags[k] & (dormant | retired)) return e;
    e.kinetic_translation = T(0.5) * mass[k] * math::norm2(v[k]);
    e.kinetic_rotation = inv_inertia[k] > T(0) ? T(0.5) * math::norm2(w[k]) / inv_inertia[k] : T(0);
    e.gravity = -mass[k] * math::dot(g, x[k]);
    return e;
  }
};
template <class T>
struct AddEnergies {
  ICEDEM_HD Energies<T> operator()(const Energies<T>& a, const Energies<T>& b) const {
    return {a.kinetic_translation + b.kinetic_translation, a.kinetic_rotation + b.kinetic_rotation, a.bond + b.bond,
            a.contact + b.contact, a.gravity + b.gravity};
  }
};
template <class T>
struct ReadScalar {
  const T* v;
  ICEDEM_HD T operator()(PairIndex k) const { return v[k]; }
};
template <class BondLaw, class T>
struct BondEnergy {
  const math::Vec3<T>* x;
  const Index* bi;
  const Index* bj;
  const typename BondLaw::State* s;
  typename BondLaw::Params p;
  ICEDEM_HD T operator()(PairIndex b) const { return BondLaw::energy(p, s[b], math::norm(x[bj[b]] - x[bi[b]])); }
};
template <class T>
struct WallLoadOf {
  const math::Vec3<T>* force;
  const math::Vec3<T>* moment;
  const unsigned* triangle;
  const unsigned* wall_of;
  unsigned wall;
  ICEDEM_HD WallLoad<T> operator()(PairIndex q) const {
    if (wall_of[triangle[q]] != wall) return {};
    return {force[q], moment[q]};
  }
};
template <class T>
struct AddWallLoads {
  ICEDEM_HD WallLoad<T> operator()(const WallLoad<T>& a, const WallLoad<T>& b) const {
    return {a.force + b.force, a.moment + b.moment};
  }
};
struct Live {
  ICEDEM_HD bool operator()(unsigned char f) const { return !(f & (dormant | retired)); }
};
struct NotIntact {
  ICEDEM_HD bool operator()(std::uint32_t s) const { return s != 0xffffffffu; }
};
struct BrokenSince {
  const std::uint32_t* step;
  std::uint32_t since;
  ICEDEM_HD bool operator()(PairIndex b) const { return step[b] != 0xffffffffu && step[b] >= since; }
};
}  // namespace detail

/// A DEM system of one policy bundle. Build it on the host (materials, elements, bonds,
/// walls), call initialize(), then step. Everything a step touches lives on the backend.
template <class P>
class Simulation {
 public:
  using Shape = typename P::shape;
  using Law = typename P::contact;
  using BondLaw = typename P::bond;
  using Integrator = typename P::integrator;
  using Backend = typename P::backend;
  using T = typename P::scalar;
  using V3 = math::Vec3<T>;
  using History = typename Law::History;
  using BondState = typename BondLaw::State;
  using BondParams = typename BondLaw::Params;
  template <class U>
  using vec = typename Backend::template vector<U>;

  explicit Simulation(Settings<T> settings = {}) : settings_(settings) {}

  // ---- building (host) -------------------------------------------------------------------

  /// Adds a material; returns its id.
  unsigned add_material(const contact::Material& m) {
    require_building("add_material");
    contact::validate(m);
    materials_.push_back(m);
    return static_cast<unsigned>(materials_.size() - 1);
  }
  /// Overrides the friction and restitution of a material pair (both orders).
  void set_pair(unsigned a, unsigned b, double friction, double restitution) {
    require_building("set_pair");
    overrides_.push_back({static_cast<int>(a), static_cast<int>(b), friction, restitution});
  }

  /// Adds a sphere of radius r (m) at x (m) with velocity v (m/s) and spin w (rad/s).
  Index add_element(const V3& x, T r, unsigned material, const V3& v = {}, const V3& w = {}) {
    require_building("add_element");
    if (!(r > T(0))) throw std::invalid_argument("element radius must be in (0, inf) m, got " + std::to_string(r));
    if (material >= materials_.size()) throw std::invalid_argument("element material id " + std::to_string(material) + " is not defined");
    h_x_.push_back(x);
    h_v_.push_back(v);
    h_w_.push_back(w);
    h_r_.push_back(r);
    h_mat_.push_back(material);
    h_flags_.push_back(0);
    h_fext_.push_back({});
    return static_cast<Index>(h_x_.size() - 1);
  }
  /// Prescribes the element's velocity (translation) and/or spin for the whole run; with
  /// `free_heave` a prescribed translation holds only the horizontal velocity and the element
  /// moves vertically under its forces (a drive that pushes floating ice without holding it).
  void prescribe(Index i, bool translation, bool rotation, bool free_heave = false) {
    require_building("prescribe");
    h_flags_.at(i) = static_cast<unsigned char>((translation ? detail::fixed_translation : 0) |
                                                (rotation ? detail::fixed_rotation : 0) |
                                                (translation && free_heave ? detail::free_heave : 0));
  }
  /// Makes element i part of a rigidly driven reservoir (a sheet's ice not yet fed into the
  /// domain): it moves at the prescribed velocity and costs no force evaluation, nor do the
  /// bonds between two such elements, until release() frees it.
  void make_dormant(Index i) {
    require_building("make_dormant");
    h_flags_.at(i) = detail::fixed_translation | detail::fixed_rotation | detail::dormant;
  }

  /// Frees the dormant elements whose centres lie in the box [lo, hi] (m): they go on at the
  /// velocity the reservoir drove them with, under their forces from the next step on.
  void release(const V3& lo, const V3& hi) {
    require_initialized();
    launch(n_, detail::ReleaseInBox<T>{thrust::raw_pointer_cast(x_.data()), thrust::raw_pointer_cast(flags_.data()), lo, hi});
    moved_[0] = 1u;  // new lists at the next step: the freed elements get their wall rows
  }
  /// Retires the live elements whose centres lie outside the box [lo, hi] (m): they stop, leave
  /// the neighbour lists, and their bonds act no more (ice that has left the domain).
  void retire_outside(const V3& lo, const V3& hi) {
    require_initialized();
    launch(n_, detail::RetireOutside<T>{element_view(), thrust::raw_pointer_cast(flags_.data()), lo, hi});
    moved_[0] = 1u;
  }
  /// Elements that are neither dormant nor retired.
  Index live_count() const {
    return static_cast<Index>(thrust::count_if(Backend::policy(), flags_.begin(), flags_.end(), detail::Live{}));
  }

  /// Sets the velocity of every element with prescribed translation, m/s: a driven boundary
  /// that speeds up or stops. Before initialize() it sets their initial velocity.
  void set_prescribed_velocity(const V3& velocity) {
    if (!initialized_) {
      for (std::size_t k = 0; k < h_v_.size(); ++k)
        if (h_flags_[k] & detail::fixed_translation)
          h_v_[k] = h_flags_[k] & detail::free_heave ? V3{velocity.x, velocity.y, h_v_[k].z} : velocity;
      return;
    }
    launch(n_, detail::SetPrescribedVelocity<T>{thrust::raw_pointer_cast(v_.data()), thrust::raw_pointer_cast(flags_.data()),
                                                velocity});
  }
  /// Changes the water current, m/s, from the next step on (a current that builds up).
  void set_water_current(const V3& current) { settings_.water.current = current; }

  /// Makes element i a cell of a floating sheet for the water law (core/water.hpp: buoyancy by
  /// plan area over its column, skin friction, form drag where exposed, heave added mass);
  /// without one an element floats as a free sphere.
  void set_water_cell(Index i, const WaterCell<T>& cell) {
    require_building("set_water_cell");
    if (!(cell.area > T(0)) || !(cell.height > T(0)) || !(cell.below >= T(0) && cell.below <= cell.height))
      throw std::invalid_argument("water cell of element " + std::to_string(i) + ": area = " + std::to_string(cell.area) +
                                  " m^2 must be in (0, inf), height = " + std::to_string(cell.height) +
                                  " m in (0, inf) and below = " + std::to_string(cell.below) + " m in [0, height]");
    if (h_cell_.size() < h_x_.size()) h_cell_.resize(h_x_.size());
    h_cell_.at(i) = cell;
  }

  /// Constant external force on an element, N (tip loads, pressure).
  void set_external_force(Index i, const V3& f) {
    if (initialized_) {
      f_ext_[i] = f;
      return;
    }
    h_fext_.at(i) = f;
  }

  /// Sets the bond law parameters (before bonds are created).
  void set_bond_params(const BondParams& p) {
    require_building("set_bond_params");
    if constexpr (requires { p.damping_normal; }) {
      const std::pair<const char*, T> ratios[] = {{"damping_normal", p.damping_normal},
                                                  {"damping_shear", p.damping_shear},
                                                  {"damping_twist", p.damping_twist},
                                                  {"damping_bending", p.damping_bending}};
      for (const auto& [key, v] : ratios)
        if (!(v >= T(0) && v < T(1)))
          throw std::invalid_argument("bond " + std::string(key) + " = " + std::to_string(v) +
                                      " is outside the allowed range [0, 1) (a critical damping ratio)");
    }
    bond_params_ = p;
  }
  /// Bonds i and j at their current distance.
  void add_bond(Index i, Index j) {
    require_building("add_bond");
    static_assert(BondLaw::enabled, "the bond law of this policy bundle is NoBond");
    if (i == j || i >= h_x_.size() || j >= h_x_.size()) throw std::invalid_argument("add_bond: invalid element ids");
    if (i > j) std::swap(i, j);
    h_bonds_.push_back({i, j});
  }
  /// Bonds every pair whose gap ri + rj - d is above -tolerance * min(ri, rj); returns the
  /// number of new bonds.
  std::size_t bond_neighbours(double tolerance) {
    require_building("bond_neighbours");
    if (!(tolerance >= 0 && tolerance < 1))
      throw std::invalid_argument("bond tolerance must be in [0, 1) of the smaller radius, got " + std::to_string(tolerance));
    const std::size_t before = h_bonds_.size();
    if (h_x_.empty()) return 0;
    // Host cell grid (one-off); the same grid code as the step's broad phase.
    T rmax = *std::max_element(h_r_.begin(), h_r_.end());
    detail::Box<T> box{h_x_[0], h_x_[0]};
    for (const auto& p : h_x_) box = detail::MinMax<T>{}(box, {p, p});
    const T cell = T(2) * rmax * T(1 + tolerance);
    const auto grid = neighbor::CellGrid<T>::make(box.lo, box.hi, cell, std::max<std::size_t>(8 * h_x_.size(), 64));
    std::vector<std::pair<CellId, Index>> keyed(h_x_.size());
    for (Index k = 0; k < h_x_.size(); ++k) keyed[k] = {grid.id(h_x_[k]), k};
    std::sort(keyed.begin(), keyed.end());
    std::vector<Index> begin(grid.cells() + 1, 0);
    for (const auto& kv : keyed) ++begin[kv.first + 1];
    for (std::size_t c = 0; c < grid.cells(); ++c) begin[c + 1] += begin[c];
    for (Index i = 0; i < h_x_.size(); ++i) {
      int cx, cy, cz;
      grid.coords(h_x_[i], cx, cy, cz);
      for (int iz = std::max(cz - 1, 0); iz <= std::min(cz + 1, grid.nz - 1); ++iz)
        for (int iy = std::max(cy - 1, 0); iy <= std::min(cy + 1, grid.ny - 1); ++iy)
          for (int ix = std::max(cx - 1, 0); ix <= std::min(cx + 1, grid.nx - 1); ++ix) {
            const CellId c = grid.id(ix, iy, iz);
            for (Index s = begin[c]; s < begin[c + 1]; ++s) {
              const Index j = keyed[s].second;
              if (j <= i) continue;
              const T gap = math::norm(h_x_[j] - h_x_[i]) - h_r_[i] - h_r_[j];
              if (gap < T(tolerance) * std::min(h_r_[i], h_r_[j])) add_bond(i, j);
            }
          }
    }
    return h_bonds_.size() - before;
  }

  /// Adds a rigid wall from a triangle mesh with prescribed motion; returns its id.
  unsigned add_wall(const geometry::TriangleMesh& mesh, unsigned material, const WallMotion<T>& motion = {}) {
    require_building("add_wall");
    if (mesh.triangles.empty()) throw std::invalid_argument("wall '" + mesh.name + "' has no triangles");
    if (material >= materials_.size()) throw std::invalid_argument("wall material id is not defined");
    WallHost w;
    w.name = mesh.name;
    w.material = material;
    w.motion = motion;
    w.first = static_cast<unsigned>(h_tri_.size());
    T reach = 0;
    for (const auto& tri : mesh.triangles) {
      Triangle<T> t;
      for (int c = 0; c < 3; ++c) {
        const auto& p = mesh.vertices.at(tri[c]);
        (c == 0 ? t.a : c == 1 ? t.b : t.c) = V3{T(p.x), T(p.y), T(p.z)};
        reach = std::max(reach, math::norm(V3{T(p.x), T(p.y), T(p.z)} - motion.pivot));
      }
      h_tri_.push_back(t);
      h_tri_wall_.push_back(static_cast<unsigned>(walls_.size()));
    }
    w.reach = reach;
    walls_.push_back(w);
    return static_cast<unsigned>(walls_.size() - 1);
  }

  /// Validates the set-up, uploads it to the backend, chooses or checks the time step and
  /// builds the first neighbour lists. Throws std::invalid_argument on bad input.
  void initialize() {
    require_building("initialize");
    if (h_x_.empty()) throw std::invalid_argument("no elements were added");
    validate_settings();
    build_pair_table();
    n_ = static_cast<Index>(h_x_.size());
    r_max_ = *std::max_element(h_r_.begin(), h_r_.end());
    if (settings_.skin == T(0)) settings_.skin = T(0.2) * r_max_;

    std::vector<T> mass(n_), inv_mass(n_), inv_inertia(n_);
    for (Index k = 0; k < n_; ++k) {
      const T rho = T(materials_[h_mat_[k]].density);
      mass[k] = Shape::mass(h_r_[k], rho);
      inv_mass[k] = T(1) / mass[k];
      inv_inertia[k] = T(1) / Shape::moment_of_inertia(h_r_[k], rho);
    }
    choose_time_step(mass, inv_inertia);

    x_ = h_x_; v_ = h_v_; w_ = h_w_;
    f_.assign(n_, V3{});
    t_.assign(n_, V3{});
    f_ext_ = h_fext_;
    radius_ = h_r_;
    mass_ = mass;
    inv_mass_ = inv_mass;
    inv_inertia_ = inv_inertia;
    material_ = h_mat_;
    flags_ = h_flags_;
    if (!h_cell_.empty()) {
      h_cell_.resize(n_);
      water_cell_ = h_cell_;
    }
    x_ref_ = x_;

    upload_bonds();
    upload_walls();
    initialized_ = true;
    rebuild();
    // Forces at t = 0 for the first half-kick; dt = 0 leaves velocities and histories alone.
    force_pass(T(0));
  }

  // ---- stepping ----------------------------------------------------------------------------

  /// Advances one time step.
  void step() {
    require_initialized();
    const T t_new = T(step_ + 1) * dt_;
    launch(n_, detail::DriftPass<Integrator, T>{element_view(), dt_, thrust::raw_pointer_cast(x_ref_.data()),
                                                rebuild_reach2(t_new), thrust::raw_pointer_cast(moved_.data())});
    time_ = t_new;
    place_walls();
    if (needs_rebuild()) rebuild();
    force_pass(dt_);
    ++step_;
    // No wait here: the next step's DriftPass queues behind this force pass, and its rebuild
    // check is the step's one synchronisation (a wait at the end of each step too left the GPU
    // idle for a kernel launch twice a step).
  }
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

  // ---- results -----------------------------------------------------------------------------

  T time() const { return time_; }
  T dt() const { return dt_; }
  T critical_time_step() const { return dt_critical_; }
  const std::string& time_step_limit() const { return dt_limit_; }
  std::uint64_t step_count() const { return step_; }
  Index size() const { return n_; }
  std::size_t bond_count() const { return bi_.size(); }
  std::size_t pair_count() const { return pairs_.size(); }
  std::uint64_t rebuild_count() const { return rebuilds_; }
  unsigned wall_count() const { return static_cast<unsigned>(walls_.size()); }
  const Settings<T>& settings() const { return settings_; }
  const std::vector<contact::Material>& materials() const { return materials_; }
  const BondParams& bond_params() const { return bond_params_; }

  HostState<T> state() const {
    HostState<T> s;
    s.x = to_host(x_);
    s.v = to_host(v_);
    s.w = to_host(w_);
    s.f = to_host(f_);
    s.t = to_host(t_);
    s.radius = to_host(radius_);
    return s;
  }
  V3 position(Index i) const { return x_[i]; }
  V3 velocity(Index i) const { return v_[i]; }
  V3 spin(Index i) const { return w_[i]; }
  V3 force(Index i) const { return f_[i]; }
  V3 torque(Index i) const { return t_[i]; }
  T mass(Index i) const { return mass_[i]; }

  /// Current contact candidate pairs (i < j, within ri + rj + skin at the last rebuild, no bond
  /// between them: the pair of a bond, broken or not, is the bond's, see BondPass).
  std::vector<std::pair<Index, Index>> contact_pairs() const {
    const auto a = to_host(pairs_.i), b = to_host(pairs_.j);
    std::vector<std::pair<Index, Index>> out(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = {a[k], b[k]};
    return out;
  }
  /// Contact force on the lower element of each candidate pair, N (zero when apart); the
  /// contacts of broken bonds' pairs are in bond_forces().
  std::vector<V3> contact_forces() const { return to_host(pair_force_); }
  /// Force on the lower element of each bond, N: the bond's while it holds, then the contact
  /// law's between its two elements (zero when apart).
  std::vector<V3> bond_forces() const { return to_host(bond_force_); }

  /// Bond ends (host copy).
  std::vector<std::pair<Index, Index>> bond_ends() const {
    const auto a = to_host(bi_), b = to_host(bj_);
    std::vector<std::pair<Index, Index>> out(a.size());
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = {a[k], b[k]};
    return out;
  }
  /// Bond states (host copy).
  std::vector<BondState> bond_states() const { return to_host(bond_state_); }
  std::size_t broken_bond_count() const {
    if constexpr (!BondLaw::enabled) return 0;
    return static_cast<std::size_t>(thrust::count_if(Backend::policy(), break_step_.begin(), break_step_.end(),
                                                     detail::NotIntact{}));
  }
  /// Bonds broken at or after step `since`, in bond order. Found and gathered on the backend,
  /// then copied back in one piece per field (a burst of breaks costs no copy per break).
  std::vector<BreakEvent<T>> breaks_since(std::uint64_t since) const {
    std::vector<BreakEvent<T>> out;
    if constexpr (BondLaw::enabled) {
      const PairIndex nb = static_cast<PairIndex>(bi_.size());
      break_ids_.resize(nb);
      auto end = thrust::copy_if(Backend::policy(), thrust::counting_iterator<PairIndex>(0),
                                 thrust::counting_iterator<PairIndex>(nb), break_ids_.begin(),
                                 detail::BrokenSince{thrust::raw_pointer_cast(break_step_.data()),
                                                     static_cast<std::uint32_t>(since)});
      const auto count = static_cast<std::size_t>(end - break_ids_.begin());
      if (count == 0) return out;
      auto gathered = [&](const auto& field) {
        vec<typename std::decay_t<decltype(field)>::value_type> g(count);
        thrust::gather(Backend::policy(), break_ids_.begin(), end, field.begin(), g.begin());
        return to_host(g);
      };
      const auto step = gathered(break_step_);
      const auto state = gathered(bond_state_);
      const auto point = gathered(break_point_);
      const auto i = gathered(bi_), j = gathered(bj_);
      out.reserve(count);
      for (std::size_t k = 0; k < count; ++k) out.push_back({step[k], T(step[k]) * dt_, point[k], state[k].mode, i[k], j[k]});
    }
    return out;
  }

  /// Load on wall `wall` at the current step: the sum over its contacts in row order.
  WallLoad<T> wall_load(unsigned wall) const {
    const PairIndex nq = static_cast<PairIndex>(wc_triangle_.size());
    detail::WallLoadOf<T> src{thrust::raw_pointer_cast(wc_force_.data()), thrust::raw_pointer_cast(wc_moment_.data()),
                              thrust::raw_pointer_cast(wc_triangle_.data()), thrust::raw_pointer_cast(tri_wall_.data()),
                              wall};
    return detail::deterministic_reduce<Backend>(src, nq, WallLoad<T>{}, detail::AddWallLoads<T>{}, wall_scratch_);
  }
  const std::string& wall_name(unsigned wall) const { return walls_.at(wall).name; }
  /// Current placement of a wall's triangles (output).
  std::vector<Triangle<T>> wall_triangles(unsigned wall) const {
    const auto all = to_host(tri_cur_);
    const auto& w = walls_.at(wall);
    const unsigned last = wall + 1 < walls_.size() ? walls_[wall + 1].first : static_cast<unsigned>(all.size());
    return std::vector<Triangle<T>>(all.begin() + w.first, all.begin() + last);
  }

  Energies<T> energies() const {
    detail::KineticEnergy<T> ke{thrust::raw_pointer_cast(v_.data()),           thrust::raw_pointer_cast(w_.data()),
                                thrust::raw_pointer_cast(x_.data()),           thrust::raw_pointer_cast(mass_.data()),
                                thrust::raw_pointer_cast(inv_inertia_.data()), thrust::raw_pointer_cast(flags_.data()),
                                settings_.gravity};
    Energies<T> e = detail::deterministic_reduce<Backend>(ke, n_, Energies<T>{}, detail::AddEnergies<T>{}, energy_scratch_);
    e.contact = detail::deterministic_reduce<Backend>(detail::ReadScalar<T>{thrust::raw_pointer_cast(pair_energy_.data())},
                                                      pairs_.size(), T(0), detail::Plus{}, scalar_scratch_);
    if constexpr (BondLaw::enabled) {
      // The pairs of broken bonds touch through the contact law too (BondPass).
      e.contact += detail::deterministic_reduce<Backend>(detail::ReadScalar<T>{thrust::raw_pointer_cast(bond_energy_.data())},
                                                         static_cast<PairIndex>(bi_.size()), T(0), detail::Plus{},
                                                         scalar_scratch_);
      detail::BondEnergy<BondLaw, T> be{thrust::raw_pointer_cast(x_.data()), thrust::raw_pointer_cast(bi_.data()),
                                        thrust::raw_pointer_cast(bj_.data()), thrust::raw_pointer_cast(bond_state_.data()),
                                        bond_params_};
      e.bond = detail::deterministic_reduce<Backend>(be, static_cast<Index>(bi_.size()), T(0), detail::Plus{}, scalar_scratch_);
    }
    return e;
  }

  /// Bytes held on the backend by the step's arrays (benchmarks report it per element).
  std::size_t device_bytes() const {
    std::size_t b = 0;
    auto add = [&](const auto& v) { b += v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
    add(x_); add(v_); add(w_); add(f_); add(t_); add(f_ext_); add(x_ref_); add(radius_); add(mass_);
    add(inv_mass_); add(inv_inertia_); add(material_); add(flags_);
    add(pairs_.i); add(pairs_.j); add(pairs_.offset); add(pairs_.by_j); add(pairs_.offset_j);
    add(pair_history_); add(pair_force_); add(pair_torque_i_); add(pair_energy_);
    add(bi_); add(bj_); add(bond_offset_); add(bond_by_j_); add(bond_offset_j_); add(bond_state_);
    add(bond_force_); add(bond_torque_i_); add(bond_energy_); add(bond_history_);
    add(break_step_); add(break_point_);
    add(cells_.keys); add(cells_.sorted); add(cells_.begin); add(cells_.end);
    add(wc_offset_); add(wc_triangle_); add(wc_history_); add(wc_force_); add(wc_moment_); add(wc_torque_);
    return b;
  }

  // ---- checkpoints -------------------------------------------------------------------------

  /// Writes everything a step reads before it writes it (element state, pair and wall-contact
  /// lists with their histories and outputs, bond states and break log, clocks, the current),
  /// so that a simulation built the same way and restored from the file continues bit for bit
  /// on the backend that wrote it (host and CUDA share the layout: another backend continues
  /// within its round-off). The file is written beside `path` and renamed over it: a run killed
  /// while writing keeps its previous checkpoint.
  void save_checkpoint(const std::filesystem::path& path) const {
    require_initialized();
    io::ArchiveWriter a(path);
    a.value("scalar_bytes", static_cast<std::uint32_t>(sizeof(T)));
    a.value("fingerprint", fingerprint());
    a.value("step", step_);
    a.value("rebuilds", rebuilds_);
    a.value("time", time_);
    a.value("t_build", t_build_);
    a.value("current", settings_.water.current);
    a.array("x", to_host(x_));
    a.array("v", to_host(v_));
    a.array("w", to_host(w_));
    a.array("f", to_host(f_));
    a.array("t", to_host(t_));
    a.array("f_ext", to_host(f_ext_));
    a.array("x_ref", to_host(x_ref_));
    a.array("moved", to_host(moved_));
    a.array("flags", to_host(flags_));
    a.array("pair_i", to_host(pairs_.i));
    a.array("pair_j", to_host(pairs_.j));
    a.array("pair_offset", to_host(pairs_.offset));
    a.array("pair_by_j", to_host(pairs_.by_j));
    a.array("pair_offset_j", to_host(pairs_.offset_j));
    a.array("pair_history", to_host(pair_history_));
    a.array("pair_force", to_host(pair_force_));
    a.array("pair_torque_i", to_host(pair_torque_i_));
    a.array("pair_energy", to_host(pair_energy_));
    a.array("bond_state", to_host(bond_state_));
    a.array("bond_force", to_host(bond_force_));
    a.array("bond_torque_i", to_host(bond_torque_i_));
    a.array("bond_energy", to_host(bond_energy_));
    a.array("bond_history", to_host(bond_history_));
    a.array("break_step", to_host(break_step_));
    a.array("break_point", to_host(break_point_));
    a.array("wall_offset", to_host(wc_offset_));
    a.array("wall_triangle", to_host(wc_triangle_));
    a.array("wall_history", to_host(wc_history_));
    a.array("wall_force", to_host(wc_force_));
    a.array("wall_moment", to_host(wc_moment_));
    a.array("wall_torque", to_host(wc_torque_));
    a.commit();
  }

  /// Continues from a checkpoint of save_checkpoint(): call after initialize() on a simulation
  /// built exactly as the one that wrote it (same elements, bonds, walls, materials, settings).
  /// A checkpoint of another model (its fingerprint: element count, radii, masses, flags,
  /// material ids and every pair's law constants, bond ends and bond parameters, wall triangles,
  /// motions and materials, gravity, damping, water and skin, the time step) is refused before
  /// any state changes, and so is a file whose lists do not fit together.
  void restore_checkpoint(const std::filesystem::path& path) {
    require_initialized();
    io::ArchiveReader a(path);
    const auto bytes = a.value<std::uint32_t>("scalar_bytes");
    if (bytes != sizeof(T))
      throw std::runtime_error(path.string() + " holds " + std::to_string(bytes * 8) + "-bit scalars, this simulation uses " +
                               std::to_string(sizeof(T) * 8));
    const auto fp = a.value<std::uint64_t>("fingerprint");
    if (fp != fingerprint())
      throw std::runtime_error(path.string() + " was written by another model (its fingerprint of elements, bonds, walls and "
                               "time step differs): build the simulation with the parameters of the run that wrote it");
    const std::int64_t n = n_, nb = static_cast<std::int64_t>(bi_.size());
    const auto step = a.value<std::uint64_t>("step");
    const auto rebuilds = a.value<std::uint64_t>("rebuilds");
    const auto time = a.value<T>("time");
    const auto t_build = a.value<T>("t_build");
    const auto current = a.value<V3>("current");
    // Read everything before touching the state: a bad file leaves the simulation as it was.
    auto x = a.array<V3>("x", n), v = a.array<V3>("v", n), w = a.array<V3>("w", n), f = a.array<V3>("f", n),
         t = a.array<V3>("t", n), f_ext = a.array<V3>("f_ext", n), x_ref = a.array<V3>("x_ref", n);
    auto moved = a.array<unsigned>("moved", 1);
    auto flags = a.array<unsigned char>("flags", n);
    auto pi = a.array<Index>("pair_i");
    const std::int64_t np = static_cast<std::int64_t>(pi.size());
    auto pj = a.array<Index>("pair_j", np);
    auto poff = a.array<PairIndex>("pair_offset", n + 1), pbyj = a.array<PairIndex>("pair_by_j", np),
         poffj = a.array<PairIndex>("pair_offset_j", n + 1);
    auto phist = a.array<History>("pair_history", np);
    auto pf = a.array<V3>("pair_force", np), pti = a.array<V3>("pair_torque_i", np);
    auto pe = a.array<T>("pair_energy", np);
    auto bstate = a.array<BondState>("bond_state", nb);
    auto bf = a.array<V3>("bond_force", nb), bti = a.array<V3>("bond_torque_i", nb);
    auto be = a.array<T>("bond_energy", nb);
    auto bhist = a.array<History>("bond_history", nb);
    auto bstep = a.array<std::uint32_t>("break_step", nb);
    auto bpoint = a.array<V3>("break_point", nb);
    auto woff = a.array<PairIndex>("wall_offset", n + 1);
    auto wtri = a.array<unsigned>("wall_triangle");
    const std::int64_t nq = static_cast<std::int64_t>(wtri.size());
    auto whist = a.array<History>("wall_history", nq);
    auto wf = a.array<V3>("wall_force", nq), wm = a.array<V3>("wall_moment", nq), wt = a.array<V3>("wall_torque", nq);

    // Lists that index the device arrays must be consistent before they reach a kernel.
    auto bad = [&](const std::string& what) { throw std::runtime_error(path.string() + " is damaged: " + what); };
    if (poff.back() != PairIndex(np) || poffj.back() != PairIndex(np)) bad("pair rows do not end at the pair count");
    if (woff.back() != PairIndex(nq)) bad("wall-contact rows do not end at their count");
    for (std::int64_t q = 0; q < np; ++q)
      if (pi[q] >= Index(n) || pj[q] >= Index(n) || pbyj[q] >= PairIndex(np))
        bad("pair " + std::to_string(q) + " names an element or pair that does not exist");
    for (std::int64_t q = 0; q < nq; ++q)
      if (wtri[q] >= h_tri_.size()) bad("wall contact " + std::to_string(q) + " names a triangle that does not exist");
    for (std::int64_t k = 0; k < n; ++k)
      if (poff[k] > poff[k + 1] || poffj[k] > poffj[k + 1] || woff[k] > woff[k + 1]) bad("rows out of order at element " + std::to_string(k));
    // A flag may change only as release and retire change it: a dormant element may be freed,
    // a free one retired.
    for (std::int64_t k = 0; k < n; ++k) {
      const unsigned char built = h_flags_[k], now = flags[k];
      const bool same = now == built, freed = (built & detail::dormant) && now == 0,
                 gone = !(built & detail::dormant) && now == (detail::fixed_translation | detail::fixed_rotation | detail::retired);
      const bool freed_then_gone = (built & detail::dormant) && now == (detail::fixed_translation | detail::fixed_rotation | detail::retired);
      if (!(same || freed || gone || freed_then_gone)) bad("element " + std::to_string(k) + " has flags no run could give it");
    }

    step_ = step;
    rebuilds_ = rebuilds;
    time_ = time;
    t_build_ = t_build;
    settings_.water.current = current;
    from_host(x_, x); from_host(v_, v); from_host(w_, w); from_host(f_, f); from_host(t_, t);
    from_host(f_ext_, f_ext); from_host(x_ref_, x_ref); from_host(moved_, moved); from_host(flags_, flags);
    from_host(pairs_.i, pi); from_host(pairs_.j, pj); from_host(pairs_.offset, poff); from_host(pairs_.by_j, pbyj);
    from_host(pairs_.offset_j, poffj); from_host(pair_history_, phist);
    from_host(pair_force_, pf); from_host(pair_torque_i_, pti); from_host(pair_energy_, pe);
    from_host(bond_state_, bstate); from_host(bond_force_, bf); from_host(bond_torque_i_, bti);
    from_host(bond_energy_, be); from_host(bond_history_, bhist);
    from_host(break_step_, bstep); from_host(break_point_, bpoint);
    from_host(wc_offset_, woff); from_host(wc_triangle_, wtri); from_host(wc_history_, whist);
    from_host(wc_force_, wf); from_host(wc_moment_, wm); from_host(wc_torque_, wt);
    place_walls();
    Backend::synchronize();
  }

 private:
  /// FNV-1a over what defines the model; equal for two simulations built the same way.
  std::uint64_t fingerprint() const {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const void* p, std::size_t n) {
      const auto* b = static_cast<const unsigned char*>(p);
      for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ull;
    };
    auto mix_all = [&](const auto& d) {
      const auto host = to_host(d);
      const std::uint64_t count = host.size();
      mix(&count, sizeof count);
      mix(host.data(), host.size() * sizeof(host[0]));
    };
    auto mix_value = [&](const auto& v) { mix(&v, sizeof v); };
    auto mix_v3 = [&](const V3& v) { mix_value(v.x); mix_value(v.y); mix_value(v.z); };
    mix(&n_, sizeof n_);
    mix(&dt_, sizeof dt_);
    // Settings field by field (Water holds a bool: its padding bytes are not data); the current
    // is state, changed between steps, and saved as such.
    mix_value(settings_.skin);
    mix_v3(settings_.gravity);
    mix_value(settings_.local_damping);
    mix_value(settings_.water.enabled);
    mix_value(settings_.water.level);
    mix_value(settings_.water.density);
    mix_value(settings_.water.drag_coefficient);
    mix_value(settings_.water.moment_coefficient);
    mix_value(settings_.water.skin_friction);
    mix_value(settings_.water.added_mass_length);
    const auto& sp = settings_.water.sponge;  // field by field: the struct has padding
    mix_value(sp.width);
    mix_value(sp.rate);
    mix_value(sp.x_lo);
    mix_value(sp.x_hi);
    mix_value(sp.y_lo);
    mix_value(sp.y_hi);
    mix_value(sp.edges);
    mix_all(water_cell_);
    mix_all(pair_table_);  // every material pair's law constants (PairMaterial: scalars only)
    if constexpr (BondLaw::enabled) mix_value(bond_params_);  // ParallelBond::Params: scalars only
    mix_all(wall_motion_);
    mix_all(wall_material_);
    mix_all(radius_);
    mix_all(mass_);
    // The flags as built: release and retire change them during the run (state, checkpointed).
    {
      const std::uint64_t count = h_flags_.size();
      mix(&count, sizeof count);
      mix(h_flags_.data(), h_flags_.size());
    }
    mix_all(material_);
    mix_all(bi_);
    mix_all(bj_);
    mix_all(tri_ref_);
    return h;
  }

  template <class U>
  static void from_host(vec<U>& d, const std::vector<U>& h) {
    d.resize(h.size());
    thrust::copy(h.begin(), h.end(), d.begin());
  }

  struct WallHost {
    std::string name;
    unsigned material = 0;
    WallMotion<T> motion;
    unsigned first = 0;
    T reach = 0;  // largest distance of a vertex from the pivot, m
  };

  template <class U>
  static std::vector<U> to_host(const vec<U>& d) {
    thrust::host_vector<U> h(d);
    return std::vector<U>(h.begin(), h.end());
  }

  template <class F>
  static void launch(std::size_t n, const F& f) {
    Backend::for_each(n, f);
  }

  void require_building(const char* what) const {
    if (initialized_) throw std::logic_error(std::string(what) + " is only allowed before initialize()");
  }
  void require_initialized() const {
    if (!initialized_) throw std::logic_error("call initialize() before stepping");
  }

  void validate_settings() const {
    auto need = [](bool ok, const std::string& key, const std::string& range, double v) {
      if (!ok) throw std::invalid_argument("setting " + key + " = " + std::to_string(v) + " is outside the allowed range " + range);
    };
    need(settings_.dt >= 0, "dt", "[0, critical time step] s (0 = automatic)", settings_.dt);
    need(settings_.dt_safety > 0 && settings_.dt_safety <= 1, "dt_safety", "(0, 1]", settings_.dt_safety);
    need(settings_.skin >= 0, "skin", "[0, inf) m (0 = automatic)", settings_.skin);
    need(settings_.local_damping >= 0 && settings_.local_damping < 1, "local_damping", "[0, 1)", settings_.local_damping);
    if (settings_.water.enabled) {
      need(settings_.water.density > 0, "water.density", "(0, inf) kg/m^3", settings_.water.density);
      need(settings_.water.drag_coefficient >= 0, "water.drag_coefficient", "[0, inf)", settings_.water.drag_coefficient);
      need(settings_.water.moment_coefficient >= 0, "water.moment_coefficient", "[0, inf)", settings_.water.moment_coefficient);
      need(settings_.water.skin_friction >= 0 && settings_.water.skin_friction < 1, "water.skin_friction", "[0, 1)",
           settings_.water.skin_friction);
      need(settings_.water.added_mass_length >= 0, "water.added_mass_length", "[0, inf) m", settings_.water.added_mass_length);
      const auto& sp = settings_.water.sponge;
      need(sp.width >= 0, "water.sponge.width", "[0, inf) m", sp.width);
      need(sp.rate >= 0, "water.sponge.rate", "[0, inf) 1/s", sp.rate);
      if (sp.width > 0 && sp.edges != 0u) {
        need(sp.x_hi > sp.x_lo, "water.sponge.x_hi", "(x_lo, inf) m", sp.x_hi);
        need(sp.y_hi > sp.y_lo, "water.sponge.y_hi", "(y_lo, inf) m", sp.y_hi);
      }
    }
  }

  void build_pair_table() {
    const unsigned nm = static_cast<unsigned>(materials_.size());
    std::vector<contact::PairMaterial<T>> table(nm * nm);
    for (unsigned a = 0; a < nm; ++a)
      for (unsigned b = 0; b < nm; ++b) {
        const auto& ma = materials_[a];
        const auto& mb = materials_[b];
        double mu = std::sqrt(ma.friction * mb.friction), e = std::sqrt(ma.restitution * mb.restitution);
        for (const auto& o : overrides_)
          if ((o.a == int(a) && o.b == int(b)) || (o.a == int(b) && o.b == int(a))) {
            mu = o.friction;
            e = o.restitution;
          }
        double kn = 0;
        if (ma.linear_stiffness > 0 && mb.linear_stiffness > 0)
          kn = ma.linear_stiffness * mb.linear_stiffness / (ma.linear_stiffness + mb.linear_stiffness);
        table[a * nm + b] = {T(contact::effective_modulus(ma, mb)), T(contact::effective_shear_modulus(ma, mb)), T(mu),
                             T(0.5 * (ma.rolling_friction + mb.rolling_friction)), T(Law::damping_for_restitution(e)), T(e),
                             T(kn), T(0.5 * (ma.linear_shear_ratio + mb.linear_shear_ratio))};
      }
    pair_table_ = table;
    n_materials_ = nm;
  }

  /// Critical step: the contact law's (Rayleigh for Hertz) over all elements, and for bonds
  /// 2 / omega_max of the bonded network, omega_max^2 the largest eigenvalue of M^-1 K by power
  /// iteration through the bond law (core/stability.hpp).
  void choose_time_step(const std::vector<T>& mass, const std::vector<T>& inv_inertia) {
    double crit = std::numeric_limits<double>::infinity();
    std::string limit;
    // Partners that can occur: every element material, and every wall material as a wall.
    std::vector<bool> elem_mat(materials_.size(), false), wall_mat(materials_.size(), false);
    for (unsigned m : h_mat_) elem_mat[m] = true;
    for (const auto& w : walls_) wall_mat[w.material] = true;
    const thrust::host_vector<contact::PairMaterial<T>> table = pair_table_;
    for (Index k = 0; k < n_; ++k)
      for (unsigned m = 0; m < materials_.size(); ++m)
        for (bool wall : {false, true}) {
          if (!(wall ? wall_mat[m] : elem_mat[m])) continue;
          const auto& pt = table[h_mat_[k] * n_materials_ + m];
          const contact::PairMaterial<double> pm{pt.e_star, pt.g_star, pt.friction, pt.rolling,
                                                 pt.damping, pt.restitution, pt.kn_linear, pt.kt_ratio};
          const double c = Law::critical_time_step(materials_[h_mat_[k]], pm, h_r_[k], mass[k], wall);
          if (c < crit) {
            crit = c;
            limit = "contact law of element " + std::to_string(k) + " (material '" + materials_[h_mat_[k]].name +
                    "') against " + (wall ? "a wall of '" : "an element of '") + materials_[m].name + "'";
          }
        }
    if constexpr (BondLaw::enabled) {
      const double lambda = detail::bonded_max_eigenvalue<BondLaw>(bond_params_, h_x_, h_r_, h_bonds_, mass,
                                                                   inv_inertia, h_flags_);
      // Bond dashpots damp the network's modes about in proportion to their frequency
      // (C = beta K): the top mode, at omega_max, has zeta = beta omega_max / 2.
      double beta = 0;
      if constexpr (requires { BondLaw::damping_beta(bond_params_, BondState{}, T(1), T(1), T(1), T(1)); }) {
        if (BondLaw::damped(bond_params_))
          for (const auto& [i, j] : h_bonds_) {
            const BondState st = BondLaw::create(bond_params_, h_x_[i], h_x_[j], h_r_[i], h_r_[j]);
            beta = std::max(beta, double(BondLaw::damping_beta(bond_params_, st, mass[i], mass[j], T(1) / inv_inertia[i],
                                                              T(1) / inv_inertia[j])));
          }
      }
      const double omega = std::sqrt(lambda), zeta = 0.5 * beta * omega;
      if (lambda > 0 && detail::damped_critical_step(omega, zeta) < crit) {
        crit = detail::damped_critical_step(omega, zeta);
        std::ostringstream msg;
        msg << "bonded network (highest natural frequency " << omega / (2 * math::pi<double>) << " Hz";
        if (zeta > 0) msg << ", damping ratio " << zeta << " from the bond dashpots";
        msg << ")";
        limit = msg.str();
      }
    }
    dt_critical_ = T(crit);
    dt_limit_ = limit;
    if (settings_.dt > T(0)) {
      if (settings_.dt > dt_critical_) {
        std::ostringstream msg;
        msg << "time step dt = " << settings_.dt << " s is above the critical time step " << dt_critical_
            << " s set by the " << limit << "; allowed range (0, " << dt_critical_
            << "] s. Use a smaller dt, or dt = 0 for dt_safety x critical.";
        throw std::invalid_argument(msg.str());
      }
      dt_ = settings_.dt;
    } else {
      dt_ = settings_.dt_safety * dt_critical_;
    }
    // An absorbing band damps at a rate gamma explicitly: a velocity kept by e^(-gamma dt) per
    // step needs gamma dt well below 1 (at 2 the damped update overshoots and grows).
    const auto& sp = settings_.water.sponge;
    if (settings_.water.enabled && sp.width > T(0) && sp.edges != 0u && sp.rate * dt_ > T(0.5)) {
      std::ostringstream msg;
      msg << "setting water.sponge.rate = " << sp.rate << " 1/s is too high for the time step " << dt_
          << " s: allowed range [0, " << T(0.5) / dt_ << "] 1/s (rate x dt <= 0.5)";
      throw std::invalid_argument(msg.str());
    }
  }

  void upload_bonds() {
    if constexpr (BondLaw::enabled) {
      std::sort(h_bonds_.begin(), h_bonds_.end());
      h_bonds_.erase(std::unique(h_bonds_.begin(), h_bonds_.end()), h_bonds_.end());
      const std::size_t nb = h_bonds_.size();
      std::vector<Index> a(nb), b(nb);
      std::vector<BondState> st(nb);
      std::vector<PairIndex> off(n_ + 1, 0);
      for (std::size_t k = 0; k < nb; ++k) {
        a[k] = h_bonds_[k].first;
        b[k] = h_bonds_[k].second;
        st[k] = BondLaw::create(bond_params_, h_x_[a[k]], h_x_[b[k]], h_r_[a[k]], h_r_[b[k]]);
        ++off[a[k] + 1];
      }
      for (Index k = 0; k < n_; ++k) off[k + 1] += off[k];
      bi_ = a;
      bj_ = b;
      bond_state_ = st;
      bond_offset_ = off;
      neighbor::PairRows<Backend> rows;
      rows.i = bi_;
      rows.j = bj_;
      rows.index_by_j(n_);
      bond_by_j_ = rows.by_j;
      bond_offset_j_ = rows.offset_j;
      bond_force_.assign(nb, V3{});
      bond_torque_i_.assign(nb, V3{});
      bond_energy_.assign(nb, T(0));
      bond_history_.assign(nb, History{});
      break_step_.assign(nb, 0xffffffffu);
      break_point_.assign(nb, V3{});
    } else {
      bond_offset_.assign(n_ + 1, 0);
      bond_offset_j_.assign(n_ + 1, 0);
    }
  }

  void upload_walls() {
    tri_ref_ = h_tri_;
    tri_cur_ = h_tri_;
    tri_wall_ = h_tri_wall_;
    std::vector<WallMotion<T>> motion;
    std::vector<unsigned> wmat, begin;
    for (const auto& w : walls_) {
      motion.push_back(w.motion);
      wmat.push_back(w.material);
      begin.push_back(w.first);
    }
    begin.push_back(static_cast<unsigned>(h_tri_.size()));
    wall_motion_ = motion;
    wall_material_ = wmat;
    wall_begin_ = begin;
    wc_offset_.assign(n_ + 1, 0);
    place_walls();
  }

  void place_walls() {
    if (h_tri_.empty()) return;
    launch(h_tri_.size(), detail::PlaceTriangles<T>{thrust::raw_pointer_cast(tri_ref_.data()),
                                                    thrust::raw_pointer_cast(tri_wall_.data()),
                                                    thrust::raw_pointer_cast(wall_motion_.data()),
                                                    thrust::raw_pointer_cast(tri_cur_.data()), time_});
  }

  detail::ElementView<T> element_view() {
    return {thrust::raw_pointer_cast(x_.data()),        thrust::raw_pointer_cast(v_.data()),
            thrust::raw_pointer_cast(w_.data()),        thrust::raw_pointer_cast(f_.data()),
            thrust::raw_pointer_cast(t_.data()),        thrust::raw_pointer_cast(f_ext_.data()),
            thrust::raw_pointer_cast(radius_.data()),   thrust::raw_pointer_cast(mass_.data()),
            thrust::raw_pointer_cast(inv_mass_.data()), thrust::raw_pointer_cast(inv_inertia_.data()),
            thrust::raw_pointer_cast(material_.data()), thrust::raw_pointer_cast(flags_.data())};
  }

  /// Squared displacement from the last rebuild above which an element needs new lists: half
  /// the skin for element pairs and, as walls travel too, the skin less the walls' travel for
  /// element-wall candidates; negative (always) once the walls alone used the skin up.
  T rebuild_reach2(T t) const {
    T wall_travel = 0;
    const T elapsed = t - t_build_;
    for (const auto& w : walls_)
      wall_travel = std::max(wall_travel, (math::norm(w.motion.velocity) + math::norm(w.motion.angular_velocity) * w.reach) * elapsed);
    const T reach = std::min(settings_.skin / T(2), settings_.skin - wall_travel);
    return reach > T(0) ? reach * reach : T(-1);
  }

  /// Whether DriftPass found an element beyond its reach: one value read back per step, the
  /// step's one synchronisation.
  bool needs_rebuild() { return moved_[0] != 0u; }

  void rebuild() {
    ++rebuilds_;
    const T big = std::numeric_limits<T>::max();
    detail::Box<T> box = detail::deterministic_reduce<Backend>(
        detail::PointBox<T>{thrust::raw_pointer_cast(x_.data()), thrust::raw_pointer_cast(flags_.data())}, n_,
        detail::Box<T>{{big, big, big}, {-big, -big, -big}}, detail::MinMax<T>{}, box_scratch_);
    if (box.lo.x > box.hi.x) box = {x_[0], x_[0]};  // every element retired: any grid will do
    const auto grid = neighbor::CellGrid<T>::make(box.lo, box.hi, T(2) * r_max_ + settings_.skin,
                                                  std::max<std::size_t>(4 * std::size_t(n_), 64));
    cells_.build(x_, grid, thrust::raw_pointer_cast(flags_.data()));

    // Element pairs, with their history carried over by (i, j).
    std::swap(old_pairs_, pairs_);
    old_pair_history_.swap(pair_history_);
    neighbor::BondRows bonded;
    if constexpr (BondLaw::enabled)
      bonded = {thrust::raw_pointer_cast(bond_offset_.data()), thrust::raw_pointer_cast(bj_.data())};
    neighbor::build_pairs(cells_, x_, radius_, settings_.skin, pairs_, bonded);
    const PairIndex np = pairs_.size();
    pair_history_.resize(np);
    if (old_pairs_.offset.size() == pairs_.offset.size()) {
      launch(n_, detail::CarryHistory<History>{
                     thrust::raw_pointer_cast(pairs_.offset.data()), thrust::raw_pointer_cast(pairs_.j.data()),
                     thrust::raw_pointer_cast(pair_history_.data()), thrust::raw_pointer_cast(old_pairs_.offset.data()),
                     thrust::raw_pointer_cast(old_pairs_.j.data()), thrust::raw_pointer_cast(old_pair_history_.data())});
    } else {
      thrust::fill(Backend::policy(), pair_history_.begin(), pair_history_.end(), History{});
    }
    // ContactPass writes every pair's outputs at every step.
    pair_force_.resize(np);
    pair_torque_i_.resize(np);
    pair_energy_.resize(np);

    rebuild_walls();
    thrust::copy(Backend::policy(), x_.begin(), x_.end(), x_ref_.begin());
    moved_[0] = 0u;
    t_build_ = time_;
  }

  void rebuild_walls() {
    const unsigned nw = static_cast<unsigned>(walls_.size());
    std::vector<V3> lo(nw), hi(nw);
    for (unsigned k = 0; k < nw; ++k) {
      const auto& w = walls_[k];
      const unsigned last = h_tri_wall_.size() > 0 ? (k + 1 < nw ? walls_[k + 1].first : static_cast<unsigned>(h_tri_.size())) : 0;
      T big = std::numeric_limits<T>::max();
      lo[k] = {big, big, big};
      hi[k] = {-big, -big, -big};
      for (unsigned t = w.first; t < last; ++t)
        for (int c = 0; c < 3; ++c) {
          const V3 p = w.motion.place(c == 0 ? h_tri_[t].a : (c == 1 ? h_tri_[t].b : h_tri_[t].c), time_);
          lo[k] = detail::MinMax<T>{}({lo[k], lo[k]}, {p, p}).lo;
          hi[k] = detail::MinMax<T>{}({hi[k], hi[k]}, {p, p}).hi;
        }
    }
    box_lo_ = lo;
    box_hi_ = hi;
    std::swap(old_wc_offset_, wc_offset_);
    std::swap(old_wc_triangle_, wc_triangle_);
    old_wc_history_.swap(wc_history_);
    wc_offset_.resize(n_ + 1);
    detail::WallScan<T> scan{thrust::raw_pointer_cast(x_.data()),       thrust::raw_pointer_cast(radius_.data()),
                             thrust::raw_pointer_cast(flags_.data()),   thrust::raw_pointer_cast(tri_cur_.data()),
                             thrust::raw_pointer_cast(wall_begin_.data()), thrust::raw_pointer_cast(box_lo_.data()),
                             thrust::raw_pointer_cast(box_hi_.data()),  nw,
                             settings_.skin};
    launch(n_, detail::CountWallCandidates<T>{scan, thrust::raw_pointer_cast(wc_offset_.data())});
    wc_offset_[n_] = 0;
    thrust::exclusive_scan(Backend::policy(), wc_offset_.begin(), wc_offset_.end(), wc_offset_.begin());
    const PairIndex nq = wc_offset_[n_];
    wc_triangle_.resize(nq);
    launch(n_, detail::FillWallCandidates<T>{scan, thrust::raw_pointer_cast(wc_offset_.data()),
                                             thrust::raw_pointer_cast(wc_triangle_.data())});
    wc_history_.resize(nq);
    if (old_wc_offset_.size() == wc_offset_.size()) {
      launch(n_, detail::CarryHistory<History>{
                     thrust::raw_pointer_cast(wc_offset_.data()), thrust::raw_pointer_cast(wc_triangle_.data()),
                     thrust::raw_pointer_cast(wc_history_.data()), thrust::raw_pointer_cast(old_wc_offset_.data()),
                     thrust::raw_pointer_cast(old_wc_triangle_.data()), thrust::raw_pointer_cast(old_wc_history_.data())});
    }
    wc_force_.resize(nq);
    wc_moment_.resize(nq);
    wc_torque_.resize(nq);
  }

  void force_pass(T dt) {
    const auto ev = element_view();
    const detail::PairOut<T> cout{thrust::raw_pointer_cast(pair_force_.data()), thrust::raw_pointer_cast(pair_torque_i_.data()),
                                  thrust::raw_pointer_cast(pair_energy_.data())};
    launch(pairs_.size(), detail::ContactPass<Shape, Law, T>{ev, thrust::raw_pointer_cast(pairs_.i.data()),
                                                           thrust::raw_pointer_cast(pairs_.j.data()),
                                                           thrust::raw_pointer_cast(pair_history_.data()),
                                                           thrust::raw_pointer_cast(pair_table_.data()), n_materials_, cout,
                                                           dt, Law{}});
    const detail::PairOut<T> bout{thrust::raw_pointer_cast(bond_force_.data()), thrust::raw_pointer_cast(bond_torque_i_.data()),
                                  thrust::raw_pointer_cast(bond_energy_.data())};
    if constexpr (BondLaw::enabled) {
      launch(bi_.size(), detail::BondPass<BondLaw, Shape, Law, T>{
                             ev, thrust::raw_pointer_cast(bi_.data()), thrust::raw_pointer_cast(bj_.data()),
                             thrust::raw_pointer_cast(bond_state_.data()), bond_params_,
                             thrust::raw_pointer_cast(break_step_.data()), thrust::raw_pointer_cast(break_point_.data()),
                             thrust::raw_pointer_cast(bond_history_.data()), thrust::raw_pointer_cast(pair_table_.data()),
                             n_materials_, bout, static_cast<std::uint32_t>(step_ + 1), dt, BondLaw{}, Law{}});
    }
    const detail::Rows crows{thrust::raw_pointer_cast(pairs_.offset.data()), thrust::raw_pointer_cast(pairs_.by_j.data()),
                             thrust::raw_pointer_cast(pairs_.offset_j.data()), thrust::raw_pointer_cast(pairs_.i.data())};
    const detail::Rows brows{thrust::raw_pointer_cast(bond_offset_.data()), thrust::raw_pointer_cast(bond_by_j_.data()),
                             thrust::raw_pointer_cast(bond_offset_j_.data()), thrust::raw_pointer_cast(bi_.data())};
    const detail::WallView<T, History> wv{
        thrust::raw_pointer_cast(wc_offset_.data()),   thrust::raw_pointer_cast(wc_triangle_.data()),
        thrust::raw_pointer_cast(wc_history_.data()),  thrust::raw_pointer_cast(wc_force_.data()),
        thrust::raw_pointer_cast(wc_moment_.data()),   thrust::raw_pointer_cast(wc_torque_.data()),
        thrust::raw_pointer_cast(tri_cur_.data()),     thrust::raw_pointer_cast(tri_wall_.data()),
        thrust::raw_pointer_cast(wall_motion_.data()), thrust::raw_pointer_cast(wall_material_.data())};
    if (!walls_.empty()) {
      launch(n_, detail::WallPass<Shape, Law, T>{ev, wv, thrust::raw_pointer_cast(pair_table_.data()), n_materials_, time_,
                                                 dt, Law{}});
    }
    launch(n_, detail::ElementPass<Integrator, T>{ev,
                                                  crows,
                                                  cout,
                                                  brows,
                                                  bout,
                                                  BondLaw::enabled,
                                                  thrust::raw_pointer_cast(break_step_.data()),
                                                  wv.offset,
                                                  wv.wall_force,
                                                  wv.element_torque,
                                                  water_cell_.empty() ? nullptr : thrust::raw_pointer_cast(water_cell_.data()),
                                                  settings_.water,
                                                  settings_.gravity,
                                                  settings_.local_damping,
                                                  dt});
  }

  Settings<T> settings_;
  std::vector<contact::Material> materials_;
  std::vector<contact::PairOverride> overrides_;
  BondParams bond_params_{};

  // host staging
  std::vector<V3> h_x_, h_v_, h_w_, h_fext_;
  std::vector<T> h_r_;
  std::vector<unsigned> h_mat_;
  std::vector<unsigned char> h_flags_;
  std::vector<WaterCell<T>> h_cell_;  // empty: no element is a sheet cell
  std::vector<std::pair<Index, Index>> h_bonds_;
  std::vector<Triangle<T>> h_tri_;
  std::vector<unsigned> h_tri_wall_;
  std::vector<WallHost> walls_;

  bool initialized_ = false;
  Index n_ = 0;
  T r_max_ = 0;
  T dt_ = 0, dt_critical_ = 0;
  std::string dt_limit_;
  T time_ = 0, t_build_ = 0;
  std::uint64_t step_ = 0, rebuilds_ = 0;

  // elements
  vec<V3> x_, v_, w_, f_, t_, f_ext_, x_ref_;
  vec<unsigned> moved_ = vec<unsigned>(1, 0u);  // raised by DriftPass: lists need a rebuild
  vec<T> radius_, mass_, inv_mass_, inv_inertia_;
  vec<unsigned> material_;
  vec<unsigned char> flags_;
  vec<WaterCell<T>> water_cell_;  // empty unless some element is a sheet cell
  vec<contact::PairMaterial<T>> pair_table_;
  unsigned n_materials_ = 0;

  // contacts
  neighbor::CellIndex<Backend, T> cells_;
  neighbor::PairRows<Backend> pairs_, old_pairs_;
  vec<History> pair_history_, old_pair_history_;
  vec<V3> pair_force_, pair_torque_i_;
  vec<T> pair_energy_;

  // bonds
  vec<Index> bi_, bj_;
  vec<PairIndex> bond_offset_, bond_by_j_, bond_offset_j_;
  vec<BondState> bond_state_;
  vec<V3> bond_force_, bond_torque_i_;
  vec<T> bond_energy_;          // contact energy of a broken bond's pair, J (zero while intact)
  vec<History> bond_history_;   // contact history of a broken bond's pair
  vec<std::uint32_t> break_step_;
  vec<V3> break_point_;

  // walls
  vec<Triangle<T>> tri_ref_, tri_cur_;
  vec<unsigned> tri_wall_, wall_material_, wall_begin_;
  vec<WallMotion<T>> wall_motion_;
  vec<V3> box_lo_, box_hi_;
  vec<PairIndex> wc_offset_, old_wc_offset_;
  vec<unsigned> wc_triangle_, old_wc_triangle_;
  vec<History> wc_history_, old_wc_history_;
  vec<V3> wc_force_, wc_moment_, wc_torque_;

  // reduction scratch
  mutable vec<T> scalar_scratch_;
  mutable vec<PairIndex> break_ids_;  // breaks_since: ids of the bonds found
  mutable vec<detail::Box<T>> box_scratch_;
  mutable vec<Energies<T>> energy_scratch_;
  mutable vec<WallLoad<T>> wall_scratch_;
};

}  // namespace icedem
