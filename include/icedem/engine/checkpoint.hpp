// SPDX-License-Identifier: MIT
// Checkpoints of a simulation: its state written and read back through io/archive.hpp (the
// one user of the archive), refused when another model, another run or a damaged file is offered.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "icedem/bonds/concepts.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/state.hpp"
#include "icedem/io/archive.hpp"

namespace icedem::detail {

/// Save, restore and fingerprint of a Simulation (a friend of it: it reads the state as is).
struct Checkpoint {
  /// The largest coordinate a restored position may have, m (geometry::stl_max_coordinate's
  /// bound: more than the Earth's radius).
  static constexpr double max_coordinate = 1e7;

  /// Writes everything a step reads before it writes it (element state, pair and wall-contact
  /// lists with their histories and outputs, bond states and break log, clocks, the current),
  /// so that a simulation built the same way and restored from the file continues bit for bit
  /// on the backend that wrote it (host and CUDA share the layout: another backend continues
  /// within its round-off). The file is written beside `path` and renamed over it: a run killed
  /// while writing keeps its previous checkpoint.
  /// `run` is stored beside the state for the program that continues it (what lives outside
  /// the simulation: a scenario's parameters, see probes/checkpoints.hpp); restore() hands it
  /// to its check_run. The archive's checksum covers it with the rest.
  template <class Sim>
  static void save(const Sim& s, const std::filesystem::path& path, std::string_view run = {}) {
    using T = typename Sim::T;
    s.require_initialized();
    io::ArchiveWriter a(path);
    a.value("scalar_bytes", static_cast<std::uint32_t>(sizeof(T)));
    a.value("fingerprint", fingerprint(s));
    a.array("run", std::vector<char>(run.begin(), run.end()));
    a.value("step", s.step_);
    a.value("rebuilds", s.rebuilds_);
    a.value("time", s.time_);
    a.value("t_build", s.t_build_);
    a.value("current", s.settings_.water.current);
    a.value("boundary_velocity", s.settings_.boundary.velocity);
    a.value("boundary_scale", s.settings_.boundary.scale);
    a.array("x", to_host(s.elements_.x));
    a.array("v", to_host(s.elements_.v));
    a.array("w", to_host(s.elements_.w));
    if constexpr (Sim::Shape::oriented) a.array("q", to_host(s.elements_.q));
    a.array("f", to_host(s.elements_.f));
    a.array("t", to_host(s.elements_.t));
    a.array("f_ext", to_host(s.elements_.f_ext));
    a.array("x_ref", to_host(s.elements_.x_ref));
    a.array("moved", to_host(s.moved_));
    a.array("flags", to_host(s.elements_.flags));
    a.array("pair_i", to_host(s.contacts_.rows.i));
    a.array("pair_j", to_host(s.contacts_.rows.j));
    a.array("pair_offset", to_host(s.contacts_.rows.offset));
    a.array("pair_by_j", to_host(s.contacts_.rows.by_j));
    a.array("pair_offset_j", to_host(s.contacts_.rows.offset_j));
    a.array("pair_history", to_host(s.contacts_.history));
    a.array("pair_force", to_host(s.contacts_.out.force));
    a.array("pair_torque_i", to_host(s.contacts_.out.torque_i));
    a.array("pair_energy", to_host(s.contacts_.out.energy));
    // The contact pass's record of each pair (several points per pair): what the run guard's
    // first check after a restore reads, as the uncut run's check at that step did.
    if constexpr (Sim::contacts_per_pair > 1) a.array("pair_status", to_host(s.contacts_.status));
    a.array("bond_state", to_host(s.bonds_.state));
    a.array("bond_force", to_host(s.bonds_.out.force));
    a.array("bond_torque_i", to_host(s.bonds_.out.torque_i));
    a.array("bond_energy", to_host(s.bonds_.out.energy));
    a.array("bond_history", to_host(s.bonds_.history));
    a.array("break_step", to_host(s.bonds_.break_step));
    a.array("break_point", to_host(s.bonds_.break_point));
    a.array("wall_offset", to_host(s.walls_.offset));
    a.array("wall_triangle", to_host(s.walls_.triangle));
    a.array("wall_history", to_host(s.walls_.history));
    a.array("wall_force", to_host(s.walls_.force));
    a.array("wall_moment", to_host(s.walls_.moment));
    a.array("wall_torque", to_host(s.walls_.torque));
    if constexpr (shapes::wall_features_of<typename Sim::Shape>()) a.array("wall_status", to_host(s.walls_.status));
    a.commit();
  }

  /// Continues from a checkpoint of save(): call after initialize() on a simulation
  /// built exactly as the one that wrote it (same elements, bonds, walls, materials, settings).
  /// Refused before any state changes, with a message naming the file and what is wrong:
  /// a file whose checksum, format version or structure is wrong (io::ArchiveReader); a
  /// checkpoint of another model (its fingerprint: element count, radii, masses, flags,
  /// material ids and every pair's law constants, bond ends and bond parameters, wall triangles,
  /// motions and materials, gravity, damping, water and skin, the time step); one whose `run`
  /// check_run throws on (when given); and contents no run can produce: a time that is not
  /// step x dt (the one invariant step() keeps), negative or not finite, a rebuild count or a
  /// build time beyond the step, positions, velocities, forces or loads that are not finite,
  /// a position beyond max_coordinate,
  /// bond states and contact histories that are not finite (where their types say: finite()),
  /// lists that do not fit together, flags, bond breaks or pair statuses that no run could give.
  template <class Sim>
  static void restore(Sim& s, const std::filesystem::path& path,
                      const std::function<void(std::string_view run)>& check_run = {}) {
    using T = typename Sim::T;
    using V3 = typename Sim::V3;
    using History = typename Sim::History;
    using PairSlot = typename Sim::PairSlot;
    using BondState = typename Sim::BondState;
    s.require_initialized();
    io::ArchiveReader a(path);
    const auto bytes = a.value<std::uint32_t>("scalar_bytes");
    if (bytes != sizeof(T))
      throw std::runtime_error(path.string() + " holds " + std::to_string(bytes * 8) +
                               "-bit scalars, this simulation uses " + std::to_string(sizeof(T) * 8));
    const auto fp = a.value<std::uint64_t>("fingerprint");
    {
      // The caller's check first: it names the parameters that differ, where the fingerprint
      // can only say that something does.
      const auto run = a.array<char>("run");
      if (check_run) check_run(std::string_view(run.data(), run.size()));
    }
    if (fp != fingerprint(s))
      throw std::runtime_error(path.string() +
                               " was written by another model (its fingerprint of elements, bonds, walls and "
                               "time step differs): build the simulation with the parameters of the run that wrote it");
    const std::int64_t n = s.n_, nb = static_cast<std::int64_t>(s.bonds_.i.size());
    const auto step = a.value<std::uint64_t>("step");
    const auto rebuilds = a.value<std::uint64_t>("rebuilds");
    const auto time = a.value<T>("time");
    const auto t_build = a.value<T>("t_build");
    const auto current = a.value<V3>("current");
    const auto boundary_velocity = a.value<V3>("boundary_velocity");
    const auto boundary_scale = a.value<T>("boundary_scale");
    // Read everything before touching the state: a bad file leaves the simulation as it was.
    auto x = a.array<V3>("x", n), v = a.array<V3>("v", n), w = a.array<V3>("w", n);
    std::vector<math::Quat<T>> q;
    if constexpr (Sim::Shape::oriented) q = a.array<math::Quat<T>>("q", n);
    auto f = a.array<V3>("f", n), t = a.array<V3>("t", n), f_ext = a.array<V3>("f_ext", n),
         x_ref = a.array<V3>("x_ref", n);
    auto moved = a.array<unsigned>("moved", 1);
    auto flags = a.array<unsigned char>("flags", n);
    auto pi = a.array<Index>("pair_i");
    const std::int64_t np = static_cast<std::int64_t>(pi.size());
    auto pj = a.array<Index>("pair_j", np);
    auto poff = a.array<PairIndex>("pair_offset", n + 1), pbyj = a.array<PairIndex>("pair_by_j", np),
         poffj = a.array<PairIndex>("pair_offset_j", n + 1);
    auto phist = a.array<PairSlot>("pair_history", np * Sim::contacts_per_pair);
    auto pf = a.array<V3>("pair_force", np), pti = a.array<V3>("pair_torque_i", np);
    auto pe = a.array<T>("pair_energy", np);
    std::vector<shapes::PairStatus<T>> pstatus;
    if constexpr (Sim::contacts_per_pair > 1) pstatus = a.array<shapes::PairStatus<T>>("pair_status", np);
    auto bstate = a.array<BondState>("bond_state", nb);
    auto bf = a.array<V3>("bond_force", nb), bti = a.array<V3>("bond_torque_i", nb);
    auto be = a.array<T>("bond_energy", nb);
    auto bhist = a.array<History>("bond_history", nb);
    auto bstep = a.array<std::uint32_t>("break_step", nb);
    auto bpoint = a.array<V3>("break_point", nb);
    auto woff = a.array<PairIndex>("wall_offset", n + 1);
    auto wtri = a.array<unsigned>("wall_triangle");
    const std::int64_t nq = static_cast<std::int64_t>(wtri.size());
    auto whist = a.array<typename Sim::WallSlot>("wall_history", nq * Sim::wall_slots);
    auto wf = a.array<V3>("wall_force", nq), wm = a.array<V3>("wall_moment", nq), wt = a.array<V3>("wall_torque", nq);
    std::vector<shapes::PairStatus<T>> wstatus;
    if constexpr (shapes::wall_features_of<typename Sim::Shape>())
      wstatus = a.array<shapes::PairStatus<T>>("wall_status", nq);
    a.finish();

    auto bad = [&](const std::string& what) { throw std::runtime_error(path.string() + " is damaged: " + what); };
    // The clocks: step() sets time = step x dt (in T, exactly), a rebuild at most once a step
    // besides the one of initialize(), and the last rebuild's time is a time of the run.
    auto num = [](auto x) {
      char b[32];
      std::snprintf(b, sizeof b, "%.17g", double(x));
      return std::string(b);
    };
    if (!std::isfinite(time) || time < T(0)) bad("its time t = " + num(time) + " s is negative or not finite");
    if (step >= 0xffffffffull)
      bad("its step " + std::to_string(step) + " is beyond the 32-bit step numbers of bond breaks");
    if (time != T(step) * s.dt_)
      bad("its time t = " + num(time) + " s is not its step " + std::to_string(step) + " x dt " + num(s.dt_) +
          " s = " + num(T(step) * s.dt_) + " s (the step count or the time was changed)");
    if (rebuilds > step + 1)
      bad(std::to_string(rebuilds) + " neighbour-list rebuilds in " + std::to_string(step) +
          " steps (at most one a step)");
    if (!std::isfinite(t_build) || t_build < T(0) || t_build > time)
      bad("its last rebuild at t = " + num(t_build) + " s is not a time of the run (0 to " + num(time) + " s)");
    if (!std::isfinite(current.x) || !std::isfinite(current.y) || !std::isfinite(current.z))
      bad("its water current is not finite");
    if (!std::isfinite(boundary_velocity.x) || !std::isfinite(boundary_velocity.y) ||
        !std::isfinite(boundary_velocity.z))
      bad("its viscous boundary's far-field velocity is not finite");
    if (!(boundary_scale > T(0) && std::isfinite(boundary_scale)))
      bad("its viscous band's mass scale " + num(boundary_scale) + " is not in (0, inf)");
    // Every vector and scalar of the state must be a number: a NaN or inf would spread through
    // the neighbour search and the forces.
    auto finite = [](const auto& q) {
      if constexpr (requires { q.x; })
        return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
      else
        return std::isfinite(q);
    };
    auto all_finite = [&](const auto& values, const char* what, const char* of) {
      for (std::size_t k = 0; k < values.size(); ++k)
        if (!finite(values[k]))
          bad(std::string(what) + " of " + of + " " + std::to_string(k) + " is not finite (NaN or inf)");
    };
    all_finite(x, "the position", "element");
    // A finite position no model reaches (the STL reader's bound: beyond the Earth's radius):
    // an edit, not a state; the run would go on with the element's bonds torn and no word.
    for (std::size_t k = 0; k < x.size(); ++k)
      if (!(std::abs(x[k].x) <= max_coordinate && std::abs(x[k].y) <= max_coordinate &&
            std::abs(x[k].z) <= max_coordinate))
        bad("the position of element " + std::to_string(k) + " (" + num(x[k].x) + ", " + num(x[k].y) + ", " +
            num(x[k].z) + ") m lies beyond the " + num(max_coordinate) + " m a model can reach");
    all_finite(v, "the velocity", "element");
    all_finite(w, "the angular velocity", "element");
    all_finite(f, "the force", "element");
    all_finite(t, "the torque", "element");
    all_finite(f_ext, "the external force", "element");
    all_finite(x_ref, "the reference position", "element");
    for (std::size_t k = 0; k < q.size(); ++k) {
      const double n2 =
          double(q[k].w) * q[k].w + double(q[k].x) * q[k].x + double(q[k].y) * q[k].y + double(q[k].z) * q[k].z;
      if (!(std::abs(n2 - 1.0) < 1e-6))  // a step keeps it normalised to round-off
        bad("the orientation of element " + std::to_string(k) + " is not a unit quaternion");
    }
    all_finite(pf, "the force", "pair");
    all_finite(pti, "the torque", "pair");
    all_finite(pe, "the energy", "pair");
    auto statuses_written = [&](const std::vector<shapes::PairStatus<T>>& st, const char* what) {
      for (std::size_t k = 0; k < st.size(); ++k)  // a depth is an overlap ratio, a flag 0 or 1
        if (!(st[k].depth >= T(0) && std::isfinite(st[k].depth)) || st[k].intersecting > 1u)
          bad(std::string("the contact status of ") + what + " " + std::to_string(k) + " is not one a step writes");
    };
    statuses_written(pstatus, "pair");
    statuses_written(wstatus, "wall contact");
    all_finite(bf, "the force", "bond");
    all_finite(bti, "the torque", "bond");
    all_finite(be, "the energy", "bond");
    all_finite(wf, "the force", "wall contact");
    all_finite(wm, "the moment", "wall contact");
    all_finite(wt, "the torque", "wall contact");
    // What the laws keep between steps (a bond's geometry and loads, a contact's spring), where
    // their types can say (finite()): a NaN there reaches the forces in the first step, and the
    // run guard would blame the time step.
    auto states_finite = [&](const auto& states, const char* what, const char* of) {
      using S = typename std::decay_t<decltype(states)>::value_type;
      if constexpr (requires(const S& st) { st.finite(); })
        for (std::size_t k = 0; k < states.size(); ++k)
          if (!states[k].finite())
            bad(std::string(what) + " of " + of + " " + std::to_string(k) + " is not finite (NaN or inf)");
    };
    states_finite(bstate, "the state", "bond");
    states_finite(bhist, "the contact history", "bond");
    states_finite(phist, "the contact history", "pair slot");
    states_finite(whist, "the contact history", "wall contact slot");
    // A bond is broken exactly when it has a break step, one of the steps taken; its break
    // point is then a place.
    for (std::int64_t b = 0; b < nb; ++b) {
      const bool broken = bstep[b] != 0xffffffffu;
      if (broken && (bstep[b] == 0 || bstep[b] > step))
        bad("bond " + std::to_string(b) + " broke at step " + std::to_string(bstep[b]) + ", not one of steps 1 to " +
            std::to_string(step));
      if constexpr (requires { bstate[b].mode; })
        if (broken != (bstate[b].mode != bonds::BreakMode::intact))
          bad("bond " + std::to_string(b) +
              (broken ? " has a break step but is intact" : " is broken without a break step"));
      if (broken && !finite(bpoint[b])) bad("the break point of bond " + std::to_string(b) + " is not finite");
    }

    // Lists that index the device arrays must be consistent before they reach a kernel.
    if (poff.back() != PairIndex(np) || poffj.back() != PairIndex(np)) bad("pair rows do not end at the pair count");
    if (woff.back() != PairIndex(nq)) bad("wall-contact rows do not end at their count");
    for (std::int64_t q = 0; q < np; ++q)
      if (pi[q] >= Index(n) || pj[q] >= Index(n) || pbyj[q] >= PairIndex(np))
        bad("pair " + std::to_string(q) + " names an element or pair that does not exist");
    for (std::int64_t q = 0; q < nq; ++q)
      if (wtri[q] >= s.h_tri_.size())
        bad("wall contact " + std::to_string(q) + " names a triangle that does not exist");
    for (std::int64_t k = 0; k < n; ++k)
      if (poff[k] > poff[k + 1] || poffj[k] > poffj[k + 1] || woff[k] > woff[k + 1])
        bad("rows out of order at element " + std::to_string(k));
    // A flag may change only as release and retire change it: a dormant element may be freed,
    // a free one retired; and a live one may join or leave the viscous band (set_viscous_band).
    for (std::int64_t k = 0; k < n; ++k) {
      const unsigned char band = viscous_boundary;
      const unsigned char built = s.h_flags_[k] & ~band, now = flags[k] & ~band;
      const bool same = now == built, freed = (built & dormant) && now == 0,
                 gone = !(built & dormant) && now == retired_flags;
      const bool freed_then_gone = (built & dormant) && now == retired_flags;
      if (!(same || freed || gone || freed_then_gone))
        bad("element " + std::to_string(k) + " has flags no run could give it");
    }

    s.step_ = step;
    s.rebuilds_ = rebuilds;
    s.time_ = time;
    s.t_build_ = t_build;
    s.settings_.water.current = current;
    s.settings_.boundary.velocity = boundary_velocity;
    s.settings_.boundary.scale = boundary_scale;
    from_host(s.elements_.x, x);
    from_host(s.elements_.v, v);
    from_host(s.elements_.w, w);
    if constexpr (Sim::Shape::oriented) from_host(s.elements_.q, q);
    from_host(s.elements_.f, f);
    from_host(s.elements_.t, t);
    from_host(s.elements_.f_ext, f_ext);
    from_host(s.elements_.x_ref, x_ref);
    from_host(s.moved_, moved);
    from_host(s.elements_.flags, flags);
    from_host(s.contacts_.rows.i, pi);
    from_host(s.contacts_.rows.j, pj);
    from_host(s.contacts_.rows.offset, poff);
    from_host(s.contacts_.rows.by_j, pbyj);
    from_host(s.contacts_.rows.offset_j, poffj);
    from_host(s.contacts_.history, phist);
    from_host(s.contacts_.out.force, pf);
    from_host(s.contacts_.out.torque_i, pti);
    from_host(s.contacts_.out.energy, pe);
    if constexpr (Sim::contacts_per_pair > 1) from_host(s.contacts_.status, pstatus);
    from_host(s.bonds_.state, bstate);
    from_host(s.bonds_.out.force, bf);
    from_host(s.bonds_.out.torque_i, bti);
    from_host(s.bonds_.out.energy, be);
    from_host(s.bonds_.history, bhist);
    from_host(s.bonds_.break_step, bstep);
    from_host(s.bonds_.break_point, bpoint);
    from_host(s.walls_.offset, woff);
    from_host(s.walls_.triangle, wtri);
    from_host(s.walls_.history, whist);
    from_host(s.walls_.force, wf);
    from_host(s.walls_.moment, wm);
    from_host(s.walls_.torque, wt);
    if constexpr (shapes::wall_features_of<typename Sim::Shape>()) from_host(s.walls_.status, wstatus);
    s.list_wall_triangles();  // the rows' triangles, which a step places (Simulation::step)
    s.place_walls();
    Sim::Backend::synchronize();
  }

  /// FNV-1a over what defines the model; equal for two simulations built the same way.
  template <class Sim>
  static std::uint64_t fingerprint(const Sim& s) {
    using V3 = typename Sim::V3;
    using BondLaw = typename Sim::BondLaw;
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
    auto mix_v3 = [&](const V3& v) {
      mix_value(v.x);
      mix_value(v.y);
      mix_value(v.z);
    };
    mix(&s.n_, sizeof s.n_);
    mix(&s.dt_, sizeof s.dt_);
    // Settings field by field (Water holds a bool: its padding bytes are not data); the current
    // is state, changed between steps, and saved as such.
    mix_value(s.settings_.skin);
    mix_v3(s.settings_.gravity);
    mix_value(s.settings_.local_damping);
    mix_value(s.settings_.water.enabled);
    mix_value(s.settings_.water.level);
    mix_value(s.settings_.water.density);
    mix_value(s.settings_.water.drag_coefficient);
    mix_value(s.settings_.water.moment_coefficient);
    mix_value(s.settings_.water.skin_friction);
    mix_value(s.settings_.water.added_mass_length);
    const auto& sp = s.settings_.water.sponge;  // field by field: the struct has padding
    mix_value(sp.width);
    mix_value(sp.rate);
    mix_value(sp.x_lo);
    mix_value(sp.x_hi);
    mix_value(sp.y_lo);
    mix_value(sp.y_hi);
    mix_value(sp.edges);
    const auto& vb = s.settings_.boundary;  // its velocity is state, saved as such
    mix_value(vb.rate_normal);
    mix_value(vb.rate_shear);
    mix_v3(vb.normal);
    if (s.settings_.bonds_form_at_release) mix_value(s.settings_.bonds_form_at_release);  // older files: false
    mix_all(s.elements_.water_cell);
    mix_all(s.pair_table_);  // every material pair's law constants (Law::Pair: scalars only)
    if constexpr (BondLaw::enabled) mix_value(s.bond_params_);  // ParallelBond::Params: scalars only
    mix_all(s.walls_.motion);
    mix_all(s.walls_.material);
    mix_all(s.elements_.radius);
    mix_all(s.elements_.mass);
    if constexpr (Sim::geometry_row) mix_all(s.geometry_);  // the shape's rows (plain scalars)
    // The shape's table by content, array by array (its values, never the pointers of its
    // view): equal for tables built alike wherever they lie in memory.
    if constexpr (Sim::tabled) {
      s.h_table_.zip(s.h_table_, [&](const auto& column, const auto&) {
        const std::uint64_t count = column.size();
        mix(&count, sizeof count);
        mix(column.data(), column.size() * sizeof(column[0]));
      });
    }
    // The flags as built: release and retire change them during the run (state, checkpointed).
    {
      const std::uint64_t count = s.h_flags_.size();
      mix(&count, sizeof count);
      mix(s.h_flags_.data(), s.h_flags_.size());
    }
    mix_all(s.elements_.material);
    mix_all(s.bonds_.i);
    mix_all(s.bonds_.j);
    mix_all(s.walls_.reference);
    return h;
  }
};

}  // namespace icedem::detail

namespace icedem {

/// Saves sim's checkpoint (as Simulation::save_checkpoint) with `run` stored beside the state:
/// what the program that writes it simulates outside the simulation (probes::Checkpoints stores
/// a scenario's parameters there), covered by the file's checksum.
template <class Sim>
void save_checkpoint(const Sim& sim, const std::filesystem::path& path, std::string_view run) {
  detail::Checkpoint::save(sim, path, run);
}

/// Continues sim from a checkpoint (as Simulation::restore_checkpoint), first handing the `run`
/// stored by save_checkpoint to check_run, which throws to refuse it: before any state changes.
template <class Sim>
void restore_checkpoint(Sim& sim, const std::filesystem::path& path,
                        const std::function<void(std::string_view run)>& check_run) {
  detail::Checkpoint::restore(sim, path, check_run);
}

}  // namespace icedem
