// SPDX-License-Identifier: MIT
// The simulation: building on the host, uploading at initialize() and the step loop of
// DESIGN.md sec. 2; the state on the backend and its queries are its base (engine/queries.hpp).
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
#include <utility>
#include <vector>

#include <thrust/copy.h>
#include <thrust/count.h>
#include <thrust/fill.h>
#include <thrust/host_vector.h>
#include <thrust/scan.h>
#include <thrust/sort.h>
#include <thrust/unique.h>

#include "icedem/contact/material.hpp"
#include "icedem/engine/checkpoint.hpp"
#include "icedem/engine/element_pass.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/model.hpp"
#include "icedem/engine/pass_clock.hpp"
#include "icedem/engine/passes.hpp"
#include "icedem/engine/policies.hpp"
#include "icedem/engine/queries.hpp"
#include "icedem/engine/reduce.hpp"
#include "icedem/engine/reductions.hpp"
#include "icedem/engine/results.hpp"
#include "icedem/engine/settings.hpp"
#include "icedem/engine/state.hpp"
#include "icedem/engine/time_step.hpp"
#include "icedem/engine/wall_pass.hpp"
#include "icedem/geometry/mesh.hpp"
#include "icedem/neighbor/history.hpp"
#include "icedem/neighbor/pair_list.hpp"

namespace icedem {

/// A DEM system of one policy bundle. Build it on the host (materials, elements, bonds,
/// walls: engine/model.hpp), call initialize(), then step. Everything a step touches lives on
/// the backend (engine/state.hpp), held and read by the base (engine/queries.hpp).
template <class P>
class Simulation : public SimulationQueries<P> {
  using Base = SimulationQueries<P>;

 public:
  // The bundle's types and the shape's constants, declared in the base, named here for the declarations below.
  using Base::geometry_row, Base::contacts_per_pair, Base::wall_slots, Base::tabled;
  using typename Base::Shape, typename Base::Law, typename Base::BondLaw, typename Base::Integrator,
      typename Base::Backend, typename Base::T, typename Base::V3, typename Base::History, typename Base::Geometry,
      typename Base::PairSlot, typename Base::BondState, typename Base::BondParams, typename Base::TableView;
  using typename Base::WallSlot;

  explicit Simulation(Settings<T> settings = {}) : Base(settings) {}

  // ---- building (host) -------------------------------------------------------------------

  /// Hands the simulation its shape's table (shapes::TabledShape: a DilatedPolyhedron's cores),
  /// before any element is added: an element's bounding radius, at add_element, and its mass
  /// properties, at initialize(), come from the entry its row names. The simulation owns it,
  /// uploads it at initialize() and fingerprints it by content in its checkpoints.
  template <class S = Shape>
  requires shapes::TabledShape<S>
  void set_shape_table(typename S::Table table) {
    Base::require_building("set_shape_table");
    if (!h_x_.empty())
      throw std::logic_error("set_shape_table: call it before add_element (the elements' radii come from the table)");
    h_table_ = std::move(table);
  }

  using Base::add_element;
  /// Adds an element of a shape with its own geometry row (a box, a polyhedron): centroid x (m),
  /// orientation q (body to world; the body frame is the shape's principal frame), velocity v
  /// (m/s) and spin w (rad/s, world frame). Its bounding radius (m) is what the broad phase
  /// and the rebuild reach use.
  Index add_element(const V3& x, const Geometry& g, unsigned material, const V3& v = {}, const V3& w = {},
                    const math::Quat<T>& q = {}) requires geometry_row {
    if constexpr (tabled)
      if (!Shape::valid_row(host_table_view(), g))
        throw std::invalid_argument(
            "add_element: the geometry row names no entry of the shape table (set_shape_table first)");
    const Index k = Base::add_element(x, shapes::bounding_radius_of<Shape>(host_table_view(), g), material, v, w);
    h_geometry_.resize(k);  // elements added by radius alone are refused at initialize()
    h_geometry_.push_back(g);
    ++geometry_rows_;
    h_q_.resize(k);
    h_q_.push_back(math::normalized(q));
    return k;
  }

  /// Frees the dormant elements whose centres lie in the box [lo, hi] (m): they go on at the
  /// velocity the reservoir drove them with, under their forces from the next step on.
  /// With Settings::bonds_form_at_release, the bonds from the freed elements to live ice are
  /// formed then, at the current geometry, and a freed element bonded to live ice takes that
  /// ice's motion (detail::MatchReleasedMotion): no jump in position or velocity at the junction.
  void release(const V3& lo, const V3& hi) {
    require_initialized();
    if constexpr (BondLaw::enabled)
      if (settings_.bonds_form_at_release) {
        launch(bonds_.size(), detail::FormAtRelease<BondLaw, History, T>{.x = detail::raw(elements_.x),
                                                                         .radius = detail::raw(elements_.radius),
                                                                         .flags = detail::raw(elements_.flags),
                                                                         .bi = detail::raw(bonds_.i),
                                                                         .bj = detail::raw(bonds_.j),
                                                                         .state = detail::raw(bonds_.state),
                                                                         .history = detail::raw(bonds_.history),
                                                                         .params = bond_params_,
                                                                         .lo = lo,
                                                                         .hi = hi});
        launch(n_, detail::MatchReleasedMotion<T>{.bonds = live_bonds(),
                                                  .x = detail::raw(elements_.x),
                                                  .v = detail::raw(elements_.v),
                                                  .w = detail::raw(elements_.w),
                                                  .lo = lo,
                                                  .hi = hi});
      }
    launch(n_, detail::ReleaseInBox<T>{
                   .x = detail::raw(elements_.x), .flags = detail::raw(elements_.flags), .lo = lo, .hi = hi});
    moved_[0] = 1u;  // new lists at the next step: the freed elements get their wall rows
  }
  /// Retires the live elements whose centres lie outside the box [lo, hi] (m): they stop, leave
  /// the neighbour lists, and their bonds act no more (ice that has left the domain).
  void retire_outside(const V3& lo, const V3& hi) {
    require_initialized();
    launch(n_,
           detail::RetireOutside<T>{.e = elements_.view(), .flags = detail::raw(elements_.flags), .lo = lo, .hi = hi});
    moved_[0] = 1u;
  }
  /// Makes the viscous boundary's band (Settings::boundary) the free elements whose centres lie
  /// in the box [lo, hi] (m), and only those: a band fixed in space that the ice drifts through,
  /// at a fed sheet's feed line. Prescribed, dormant and retired elements are left alone.
  /// The band's dashpots are scaled by its mass at initialize() over its mass now, so that the
  /// face's total impedance (rate x band mass) stays what the settings gave. Throws
  /// std::logic_error when the band was empty at initialize(), std::runtime_error when the box
  /// holds no free element or the scaled rate breaks the time step's limit (rate x dt <= 0.5).
  void set_viscous_band(const V3& lo, const V3& hi) {
    require_initialized();
    if (!(band_mass0_ > T(0)))
      throw std::logic_error("set_viscous_band: no element was in the viscous boundary at initialize()");
    launch(n_, detail::ViscousBandInBox<T>{
                   .x = detail::raw(elements_.x), .flags = detail::raw(elements_.flags), .lo = lo, .hi = hi});
    const T m = band_momentum().mass;
    if (!(m > T(0)))
      throw std::runtime_error("set_viscous_band: no free element lies in the band's box; the ice has left it");
    ViscousBoundary<T> moved = settings_.boundary;
    moved.scale = band_mass0_ / m;
    if (moved.peak_rate() * dt_ > T(0.5))
      throw std::runtime_error("set_viscous_band: the band holds " + std::to_string(double(m)) + " kg against " +
                               std::to_string(double(band_mass0_)) +
                               " kg at the start, and its dashpots would break the time step's limit (rate x dt <= "
                               "0.5): make the band deeper");
    settings_.boundary.scale = moved.scale;
  }
  /// The mass-weighted mean velocity of the viscous band, m/s (zero for an empty band):
  /// deterministic, the same on every backend.
  V3 viscous_band_velocity() const {
    const auto m = band_momentum();
    return m.mass > T(0) ? m.momentum / m.mass : V3{};
  }
  /// Elements that are neither dormant nor retired.
  Index live_count() const {
    return static_cast<Index>(
        thrust::count_if(Backend::policy(), elements_.flags.begin(), elements_.flags.end(), detail::Live{}));
  }

  /// Sets the velocity of every element with prescribed translation, m/s: a driven boundary
  /// that speeds up or stops. Before initialize() it sets their initial velocity.
  void set_prescribed_velocity(const V3& velocity) {
    if (!built_) {
      for (std::size_t k = 0; k < h_v_.size(); ++k)
        if (h_flags_[k] & detail::fixed_translation)
          h_v_[k] = h_flags_[k] & detail::free_heave ? V3{velocity.x, velocity.y, h_v_[k].z} : velocity;
      return;
    }
    launch(n_, detail::SetPrescribedVelocity<T>{
                   .v = detail::raw(elements_.v), .flags = detail::raw(elements_.flags), .value = velocity});
  }
  /// Sets the velocity of the dormant reservoir alone, m/s (other prescribed elements keep theirs).
  void set_reservoir_velocity(const V3& velocity) {
    require_initialized();
    launch(n_, detail::SetPrescribedVelocity<T>{.v = detail::raw(elements_.v),
                                                .flags = detail::raw(elements_.flags),
                                                .value = velocity,
                                                .only = detail::dormant});
  }
  /// Changes the water current, m/s, from the next step on (a current that builds up).
  void set_water_current(const V3& current) { settings_.water.current = current; }
  /// Changes the far field's velocity of the viscous boundary (Settings::boundary), m/s, from
  /// the next step on (a drift that builds up); only its horizontal part acts.
  void set_boundary_velocity(const V3& velocity) { settings_.boundary.velocity = velocity; }

  /// Constant external force on an element, N (tip loads, pressure).
  void set_external_force(Index i, const V3& f) {
    if (built_) {
      elements_.f_ext[i] = f;
      return;
    }
    h_fext_.at(i) = f;
  }

  /// Validates the set-up, uploads it to the backend, chooses or checks the time step and
  /// builds the first neighbour lists. Throws std::invalid_argument on bad input.
  void initialize() {
    require_building("initialize");
    if (h_x_.empty()) throw std::invalid_argument("no elements were added");
    validate_settings(settings_);
    const auto pair_table = build_pair_table();
    n_ = static_cast<Index>(h_x_.size());
    r_max_ = *std::max_element(h_r_.begin(), h_r_.end());
    if (settings_.skin == T(0)) settings_.skin = T(0.2) * r_max_;

    check_shape_rows();
    std::vector<T> mass(n_), inv_mass(n_), inv_inertia(n_);
    std::vector<V3> inv_principal;
    if constexpr (Shape::oriented) inv_principal.resize(n_);
    for (Index k = 0; k < n_; ++k) {
      const T rho = T(materials_[h_mat_[k]].density);
      if constexpr (Shape::oriented) {
        const auto mp = shapes::mass_properties_of<Shape>(host_table_view(), h_geometry_[k], rho);
        mass[k] = mp.mass;
        inv_principal[k] = {T(1) / mp.inertia.x, T(1) / mp.inertia.y, T(1) / mp.inertia.z};
        inv_inertia[k] = std::max({inv_principal[k].x, inv_principal[k].y, inv_principal[k].z});
      } else {
        const auto mp = shapes::mass_properties_of<Shape>(host_table_view(), shape_row(k), rho);
        mass[k] = mp.mass;
        inv_inertia[k] = T(1) / mp.inertia;
      }
      inv_mass[k] = T(1) / mass[k];
    }
    choose_time_step(mass, inv_inertia, pair_table);

    elements_.x = h_x_;
    elements_.v = h_v_;
    elements_.w = h_w_;
    elements_.f.assign(n_, V3{});
    elements_.t.assign(n_, V3{});
    elements_.f_ext = h_fext_;
    elements_.radius = h_r_;
    elements_.mass = mass;
    elements_.inv_mass = inv_mass;
    elements_.inv_inertia = inv_inertia;
    elements_.material = h_mat_;
    elements_.flags = h_flags_;
    if constexpr (Shape::oriented) {
      elements_.q = h_q_;
      elements_.inv_principal = inv_principal;
    }
    if constexpr (geometry_row) geometry_ = h_geometry_;
    if constexpr (tabled)
      h_table_.zip(table_, [](const auto& host, auto& backend) { detail::from_host(backend, host); });
    if (!h_cell_.empty()) {
      h_cell_.resize(n_);
      elements_.water_cell = h_cell_;
    }
    elements_.x_ref = elements_.x;

    upload_bonds();
    upload_walls();
    band_mass0_ = band_momentum().mass;
    built_ = true;
    rebuild();
    // Forces at t = 0 for the first half-kick; dt = 0 leaves velocities and histories alone.
    force_pass(T(0));
  }

  // ---- stepping ----------------------------------------------------------------------------

  /// Advances one time step.
  void step() {
    require_initialized();
    const T t_new = T(step_ + 1) * dt_;
    launch(n_, detail::DriftPass<Integrator, T>{.e = elements_.view(),
                                                .dt = dt_,
                                                .x_ref = detail::raw(elements_.x_ref),
                                                .reach2 = rebuild_reach2(t_new),
                                                .moved = detail::raw(moved_)});
    time_ = t_new;
    // A rebuild scans every triangle; a step between rebuilds reads only those its rows name.
    bool again = false;
    clock_.template phase<Backend>("rebuild check", [&] { again = needs_rebuild(); });
    if (again) {
      clock_.template phase<Backend>("rebuild", [&] {
        place_walls();
        rebuild();
      });
    } else {
      place_listed_walls();
    }
    force_pass(dt_);
    ++step_;
    // No wait here: the next step's DriftPass queues behind this force pass, and its rebuild
    // check is the step's one synchronisation (a wait at the end of each step too left the GPU
    // idle for a kernel launch twice a step).
  }
  void run(std::uint64_t steps) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
  }

  // ---- where the time goes (engine/pass_clock.hpp) --------------------------------------------

  /// Times every pass of the steps that follow (on), or stops (off); either way forgets the
  /// last split. While on, each pass waits for the backend before and after it: read the
  /// split, not the speed.
  void time_passes(bool on) { clock_.enable(on); }
  /// Wall time per pass since time_passes(true), in first-run order: each functor launched by
  /// name (DriftPass, BondPass, ElementPass, ...), the neighbour rebuild ("rebuild") and its
  /// check ("rebuild check", the step's one read-back) as phases.
  const std::vector<PassTime>& pass_times() const { return clock_.entries(); }

  // ---- the shape's geometry (host copies: writers, tests) ------------------------------------

  /// The shape table as built, on the host (a DilatedPolyhedron's cores: TableView::core(c) in
  /// the body frame, m; radius[c], the dilation r, m); shapes::NoTable for a shape without one.
  TableView shape_table() const { return host_table_view(); }
  /// Element k's geometry row as the shape reads it (a polyhedron's: its core's entry; a sphere's: its radius, m).
  Geometry element_geometry(Index k) const { return shape_row(k); }

  // ---- checkpoints (engine/checkpoint.hpp) --------------------------------------------------

  /// Writes everything a step reads before it writes it, so that a simulation built the same
  /// way and restored from the file continues bit for bit (detail::Checkpoint::save).
  void save_checkpoint(const std::filesystem::path& path) const { detail::Checkpoint::save(*this, path); }
  /// Continues from a checkpoint of save_checkpoint(): call after initialize() on a simulation
  /// built exactly as the one that wrote it; another model's file, or a damaged one, is refused
  /// before any state changes (detail::Checkpoint::restore).
  void restore_checkpoint(const std::filesystem::path& path) { detail::Checkpoint::restore(*this, path); }

 private:
  friend struct detail::Checkpoint;
  using Base::built_, Base::materials_, Base::overrides_, Base::bond_params_, Base::h_x_, Base::h_v_, Base::h_w_,
      Base::h_fext_, Base::h_r_, Base::h_mat_, Base::h_flags_, Base::h_cell_, Base::h_bonds_, Base::h_tri_,
      Base::h_tri_wall_, Base::wall_info_, Base::require_building;
  using typename Base::WallHost;
  // the state (engine/queries.hpp), written here
  using Base::settings_, Base::n_, Base::r_max_, Base::dt_, Base::dt_critical_, Base::dt_limit_, Base::time_,
      Base::t_build_, Base::step_, Base::rebuilds_, Base::elements_, Base::h_geometry_, Base::h_q_,
      Base::geometry_rows_, Base::moved_, Base::pair_table_, Base::n_materials_, Base::cells_, Base::contacts_,
      Base::geometry_, Base::h_table_, Base::table_, Base::bonds_, Base::walls_, Base::box_scratch_, Base::band_mass0_,
      Base::band_momentum, Base::require_initialized;

  detail::LiveBonds live_bonds() {
    return {.rows = bonds_.gather().rows,
            .bi = detail::raw(bonds_.i),
            .bj = detail::raw(bonds_.j),
            .break_step = detail::raw(bonds_.break_step),
            .flags = detail::raw(elements_.flags)};
  }
  template <class F>
  void launch(std::size_t n, const F& f) {
    clock_.template pass<Backend, F>([&] { Backend::for_each(n, f); });
  }
  detail::PassClock clock_;  // off unless time_passes(true)

  /// The shape table's view on the host (for the radii and mass properties) and on the backend
  /// (for the passes); NoTable for a shape without one.
  TableView host_table_view() const {
    if constexpr (tabled)
      return h_table_.view([](const auto& v) { return v.data(); });
    else
      return {};
  }
  TableView table_view() {
    if constexpr (tabled)
      return table_.view([](auto& v) { return detail::raw(v); });
    else
      return {};
  }

  /// Element k's geometry row as the shape reads it (a sphere's: its radius).
  Geometry shape_row(Index k) const {
    if constexpr (geometry_row)
      return h_geometry_[k];
    else
      return h_r_[k];
  }

  /// What the shape needs of the model before anything is uploaded: every element's geometry
  /// row; and, for oriented shapes, no water settings that are the spheres' alone.
  void check_shape_rows() const {
    if constexpr (geometry_row) {
      if (geometry_rows_ != n_ || h_geometry_.size() != n_)
        throw std::invalid_argument(
            "this shape has a geometry row: add every element with add_element(x, geometry, "
            "material, ...) (" +
            std::to_string(n_ - std::min<std::size_t>(geometry_rows_, n_)) + " of " + std::to_string(n_) +
            " were added by a radius alone)");
    }
    if constexpr (Shape::oriented) {
      // Their water is buoyancy and panel drag (PanelWater); the sheet cells, added mass and
      // absorbing bands are the bonded spheres' (floating sheets).
      if (settings_.water.enabled && !h_cell_.empty())
        throw std::invalid_argument(
            "water cells (floating sheets) are for spheres: an oriented shape floats by its "
            "own wetted faces");
      if (settings_.water.enabled && settings_.water.sponge.width > T(0) && settings_.water.sponge.rate > T(0))
        throw std::invalid_argument(
            "water.sponge (absorbing bands) acts on spheres only: set its width or rate to 0 for oriented shapes");
    }
  }

  /// The law constants of every material pair, uploaded; returns the host table the time step
  /// is chosen from (no copy back from the backend).
  std::vector<typename Law::template Pair<T>> build_pair_table() {
    auto table = contact::pair_table<Law, T>(materials_, overrides_);
    pair_table_ = table;
    n_materials_ = static_cast<unsigned>(materials_.size());
    return table;
  }

  void choose_time_step(const std::vector<T>& body_mass, const std::vector<T>& inv_inertia,
                        const std::vector<typename Law::template Pair<T>>& pair_table) {
    // Several points of one pair act in parallel on the pair (stiffness up to K k), and a point
    // at arm a off the centroid of a rigid body of mass m and smallest principal moment I_min
    // moves with the effective mass m / (1 + m a^2 / I_min) (1/m_eff = 1/m + (a x n) I^-1 (a x n),
    // a <= the bounding radius): the contact law's step of one point, from the mass
    // m / (K (1 + m a^2 / I_min)), bounds the rigid body's (the effective mass of a point of a
    // rigid body: Mirtich 1996, "Impulse-based dynamic simulation of rigid body systems", PhD
    // thesis, UC Berkeley, ch. 3; conservative: the K points rarely act together on one mode).
    std::vector<T> mass = body_mass;
    if constexpr (Shape::oriented || contacts_per_pair > 1)
      for (Index k = 0; k < n_; ++k)
        mass[k] = body_mass[k] / (T(contacts_per_pair) * (T(1) + body_mass[k] * h_r_[k] * h_r_[k] * inv_inertia[k]));
    std::vector<unsigned> wall_materials;
    for (const auto& w : wall_info_) wall_materials.push_back(w.material);
    const auto crit = detail::critical_step<Law, BondLaw, BondParams, T>({.materials = materials_,
                                                                          .pair_table = pair_table,
                                                                          .element_material = h_mat_,
                                                                          .wall_material = wall_materials,
                                                                          .x = h_x_,
                                                                          .radius = h_r_,
                                                                          .mass = mass,
                                                                          .inv_inertia = inv_inertia,
                                                                          .flags = h_flags_,
                                                                          .bonds = h_bonds_,
                                                                          .bond_params = bond_params_});
    dt_critical_ = T(crit.step);
    dt_limit_ = crit.limit;
    if (settings_.local_damping > T(0)) {
      // Cundall's local damping scales a force that opposes the motion by (1 + alpha): in those
      // phases every oscillator is (1 + alpha) times stiffer, and its step 1 / sqrt(1 + alpha)
      // shorter (0.77 at alpha = 0.7, where a dry bonded beam broke 415 bonds at 0.8 of the
      // undamped step and none at 0.7).
      dt_critical_ /= std::sqrt(T(1) + settings_.local_damping);
      dt_limit_ +=
          ", with local damping " + std::to_string(double(settings_.local_damping)) + " (x 1 / sqrt(1 + alpha))";
    }
    dt_ = detail::chosen_step(settings_, dt_critical_, dt_limit_);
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
      bonds_.i = a;
      bonds_.j = b;
      bonds_.state = st;
      bonds_.offset = off;
      neighbor::PairRows<Backend> rows;
      rows.i = bonds_.i;
      rows.j = bonds_.j;
      rows.index_by_j(n_);
      bonds_.by_j = rows.by_j;
      bonds_.offset_j = rows.offset_j;
      bonds_.out.assign(nb);
      bonds_.history.assign(nb, History{});
      bonds_.break_step.assign(nb, 0xffffffffu);
      bonds_.loose.assign(settings_.bonds_form_at_release ? n_ : 0, 0);
      bonds_.break_point.assign(nb, V3{});
    } else {
      bonds_.offset.assign(n_ + 1, 0);
      bonds_.offset_j.assign(n_ + 1, 0);
    }
  }

  void upload_walls() {
    walls_.reference = h_tri_;
    walls_.current = h_tri_;
    walls_.wall_of = h_tri_wall_;
    std::vector<WallMotion<T>> motion;
    std::vector<unsigned> wmat, begin;
    for (const auto& w : wall_info_) {
      motion.push_back(w.motion);
      wmat.push_back(w.material);
      begin.push_back(w.first);
    }
    begin.push_back(static_cast<unsigned>(h_tri_.size()));
    walls_.motion = motion;
    walls_.material = wmat;
    walls_.begin = begin;
    const auto grids = detail::build_wall_grids(h_tri_, begin, r_max_ + settings_.skin);
    walls_.grid = grids.info;
    walls_.grid_cell_begin = grids.cell_begin;
    walls_.grid_cell_triangles = grids.cell_triangles;
    walls_.offset.assign(n_ + 1, 0);
    place_walls();
  }

  /// Places every wall triangle at the current time.
  void place_walls() {
    if (h_tri_.empty()) return;
    launch(h_tri_.size(), Base::wall_placement(detail::raw(walls_.current)));
  }
  /// Lists the triangles the element-wall rows name, distinct and ascending (walls_.listed):
  /// after a rebuild, and after a checkpoint's rows are restored.
  void list_wall_triangles() {
    walls_.listed.resize(walls_.triangle.size());
    thrust::copy(Backend::policy(), walls_.triangle.begin(), walls_.triangle.end(), walls_.listed.begin());
    thrust::sort(Backend::policy(), walls_.listed.begin(), walls_.listed.end());
    walls_.listed.resize(static_cast<std::size_t>(
        thrust::unique(Backend::policy(), walls_.listed.begin(), walls_.listed.end()) - walls_.listed.begin()));
  }
  /// Places the triangles the element-wall rows name (walls_.listed) at the current time.
  void place_listed_walls() {
    if (walls_.listed.empty()) return;
    launch(walls_.listed.size(),
           detail::PlaceListedTriangles<T>{.place = Base::wall_placement(detail::raw(walls_.current)),
                                           .list = detail::raw(walls_.listed)});
  }

  /// Squared displacement from the last rebuild above which an element needs new lists: half
  /// the skin for element pairs and, as walls travel too, the skin less the walls' travel for
  /// element-wall candidates; negative (always) once the walls alone used the skin up.
  T rebuild_reach2(T t) const {
    T wall_travel = 0;
    const T elapsed = t - t_build_;
    for (const auto& w : wall_info_)
      wall_travel = std::max(
          wall_travel, (math::norm(w.motion.velocity) + math::norm(w.motion.angular_velocity) * w.reach) * elapsed);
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
        detail::PointBox<T>{detail::raw(elements_.x), detail::raw(elements_.flags)}, n_,
        detail::Box<T>{{big, big, big}, {-big, -big, -big}}, detail::MinMax<T>{}, box_scratch_);
    if (box.lo.x > box.hi.x) box = {elements_.x[0], elements_.x[0]};  // every element retired: any grid will do
    const auto grid = neighbor::CellGrid<T>::make(box.lo, box.hi, T(2) * r_max_ + settings_.skin,
                                                  std::max<std::size_t>(4 * std::size_t(n_), 64));
    cells_.build(elements_.x, grid, detail::raw(elements_.flags));

    // Element pairs, with their history carried over by (i, j).
    std::swap(contacts_.old_rows, contacts_.rows);
    contacts_.old_history.swap(contacts_.history);
    neighbor::BondRows bonded;
    if constexpr (BondLaw::enabled) bonded = {detail::raw(bonds_.offset), detail::raw(bonds_.j)};
    neighbor::build_pairs(cells_, elements_.x, elements_.radius, settings_.skin, contacts_.rows, bonded);
    const PairIndex np = contacts_.rows.size();
    contacts_.history.resize(std::size_t(np) * contacts_per_pair);
    if (contacts_.old_rows.offset.size() == contacts_.rows.offset.size()) {
      launch(n_,
             neighbor::CarryHistory<PairSlot, contacts_per_pair>{.new_offset = detail::raw(contacts_.rows.offset),
                                                                 .new_partner = detail::raw(contacts_.rows.j),
                                                                 .new_history = detail::raw(contacts_.history),
                                                                 .old_offset = detail::raw(contacts_.old_rows.offset),
                                                                 .old_partner = detail::raw(contacts_.old_rows.j),
                                                                 .old_history = detail::raw(contacts_.old_history)});
    } else {
      thrust::fill(Backend::policy(), contacts_.history.begin(), contacts_.history.end(), PairSlot{});
    }
    // ContactPass writes every pair's outputs at every step.
    contacts_.out.resize(np);
    if constexpr (contacts_per_pair > 1) contacts_.status.resize(np);

    rebuild_walls();
    thrust::copy(Backend::policy(), elements_.x.begin(), elements_.x.end(), elements_.x_ref.begin());
    moved_[0] = 0u;
    t_build_ = time_;
  }

  void rebuild_walls() {
    const unsigned nw = static_cast<unsigned>(wall_info_.size());
    std::vector<V3> lo(nw), hi(nw);
    for (unsigned k = 0; k < nw; ++k) {
      const auto& w = wall_info_[k];
      const unsigned last =
          h_tri_wall_.size() > 0 ? (k + 1 < nw ? wall_info_[k + 1].first : static_cast<unsigned>(h_tri_.size())) : 0;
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
    walls_.box_lo = lo;
    walls_.box_hi = hi;
    std::swap(walls_.old_offset, walls_.offset);
    std::swap(walls_.old_triangle, walls_.triangle);
    walls_.old_history.swap(walls_.history);
    walls_.offset.resize(n_ + 1);
    const detail::WallScan<T> scan{.x = detail::raw(elements_.x),
                                   .radius = detail::raw(elements_.radius),
                                   .flags = detail::raw(elements_.flags),
                                   .triangles = detail::raw(walls_.current),
                                   .wall_begin = detail::raw(walls_.begin),
                                   .box_lo = detail::raw(walls_.box_lo),
                                   .box_hi = detail::raw(walls_.box_hi),
                                   .motion = detail::raw(walls_.motion),
                                   .grid = detail::raw(walls_.grid),
                                   .cell_begin = detail::raw(walls_.grid_cell_begin),
                                   .cell_triangles = detail::raw(walls_.grid_cell_triangles),
                                   .n_walls = nw,
                                   .skin = settings_.skin,
                                   .time = time_};
    launch(n_, detail::CountWallCandidates<T>{scan, detail::raw(walls_.offset)});
    walls_.offset[n_] = 0;
    thrust::exclusive_scan(Backend::policy(), walls_.offset.begin(), walls_.offset.end(), walls_.offset.begin());
    const PairIndex nq = walls_.offset[n_];
    walls_.triangle.resize(nq);
    launch(n_, detail::FillWallCandidates<T>{scan, detail::raw(walls_.offset), detail::raw(walls_.triangle)});
    walls_.history.resize(std::size_t(nq) * wall_slots);
    if (walls_.old_offset.size() == walls_.offset.size()) {
      launch(n_, neighbor::CarryHistory<WallSlot, wall_slots>{.new_offset = detail::raw(walls_.offset),
                                                              .new_partner = detail::raw(walls_.triangle),
                                                              .new_history = detail::raw(walls_.history),
                                                              .old_offset = detail::raw(walls_.old_offset),
                                                              .old_partner = detail::raw(walls_.old_triangle),
                                                              .old_history = detail::raw(walls_.old_history)});
    }
    list_wall_triangles();
    walls_.force.resize(nq);
    if constexpr (shapes::wall_features_of<Shape>()) walls_.status.resize(nq);
    walls_.moment.resize(nq);
    walls_.torque.resize(nq);
  }

  detail::MaterialTable<Law, T> material_table() { return {.pairs = detail::raw(pair_table_), .n = n_materials_}; }

  /// The force passes of one step: contacts, bonds, walls, then every element gathers its
  /// forces and finishes the step (engine/passes.hpp, wall_pass.hpp, element_pass.hpp).
  void force_pass(T dt) {
    const auto ev = elements_.view();
    const auto materials = material_table();
    launch(contacts_.size(), detail::ContactPass<Shape, Law, T>{.e = ev,
                                                                .pairs = contacts_.view(),
                                                                .materials = materials,
                                                                .out = contacts_.out.view(),
                                                                .dt = dt,
                                                                .law = Law{},
                                                                .geometry = detail::raw(geometry_),
                                                                .table = table_view(),
                                                                .status = detail::raw(contacts_.status)});
    if constexpr (BondLaw::enabled) {
      if (settings_.bonds_form_at_release)
        launch(n_, detail::LoosePass{.bonds = live_bonds(), .loose = detail::raw(bonds_.loose)});
      launch(bonds_.size(), detail::BondPass<BondLaw, Shape, Law, T>{.e = ev,
                                                                     .bonds = bonds_.view(),
                                                                     .params = bond_params_,
                                                                     .materials = materials,
                                                                     .out = bonds_.out.view(),
                                                                     .step = static_cast<std::uint32_t>(step_ + 1),
                                                                     .dt = dt,
                                                                     .law = BondLaw{},
                                                                     .contact_law = Law{},
                                                                     .form_at_release = settings_.bonds_form_at_release,
                                                                     .loose = detail::raw(bonds_.loose)});
    }
    if (!wall_info_.empty()) {
      launch(n_, detail::WallPass<Shape, Law, T>{.e = ev,
                                                 .walls = walls_.view(),
                                                 .materials = materials,
                                                 .time = time_,
                                                 .dt = dt,
                                                 .law = Law{},
                                                 .geometry = detail::raw(geometry_),
                                                 .table = table_view(),
                                                 .status = detail::raw(walls_.status)});
    }
    launch(n_, detail::ElementPass<Shape, Integrator, T>{.e = ev,
                                                         .contacts = contacts_.gather(),
                                                         .bonds = bonds_.gather(),
                                                         .has_bonds = BondLaw::enabled,
                                                         .bond_break_step = detail::raw(bonds_.break_step),
                                                         .walls = walls_.gather(),
                                                         .water_cell = elements_.cells(),
                                                         .water = settings_.water,
                                                         .boundary = settings_.boundary,
                                                         .gravity = settings_.gravity,
                                                         .local_damping = settings_.local_damping,
                                                         .dt = dt,
                                                         .geometry = detail::raw(geometry_),
                                                         .table = table_view()});
  }
};

}  // namespace icedem
