// SPDX-License-Identifier: MIT
// Benchmark body: a floating field of colliding Voronoi floes (broken ice as dilated polyhedra),
// timed per step on one backend.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "icedem/icedem.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/scenarios/broken_ice.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"
#include "pass_split.hpp"

namespace icedem::bench {

/// The bundle of the broken-ice programs (examples/broken_ice_cone, examples/ship_broken_ice):
/// dilated polyhedra, linear spring-dashpot contacts, no bonds, rigid-body Verlet.
template <class Backend>
using FloeConfig = Policies<shapes::DilatedPolyhedron<double>, contact::LinearSpringDashpot<double>,
                            bonds::NoBond<double>, integrators::RigidBodyVerlet, Backend>;

/// The field: 10 cm ice in floes of 0.3 m (a model basin's broken ice, thicker than
/// broken_ice::IceParams' 5 cm), 93 % cover of near-hexagonal cells (30 Lloyd iterations), so
/// that neighbouring floes start a few mm apart (geometry/floe_field.hpp's shrunk cells) and
/// meet within the warm-up. At 93 % every floe clears its cell (broken_ice::field refuses a
/// field whose floes would overlap at the start): by 0.87, 0.91 and 0.62 mm or more in the
/// fields of 1e4, 1e5 and 1e6 floes; at 95 % the field of 1e4 does not. The rest (densities,
/// drag, contact spring) is IceParams'.
inline scenarios::broken_ice::IceParams floe_ice() {
  scenarios::broken_ice::IceParams p;
  p.thickness = 0.1;
  p.floe_size = 0.3;
  p.concentration = 0.93;
  p.lloyd = 30;
  return p;
}
/// Largest speed of a floe along x and along y at the start, m/s: each component uniform in
/// [-U, U]. Neighbours closing head-on at 2 U sink into each other by 2 U sqrt(m / kn) = 4.4 mm
/// for the mean floe, below r / 2 = 5 mm (broken_ice::check_field).
inline constexpr double floe_speed = 0.25;
/// Simulated time stepped before the clock starts, s: the first rebuilds and allocations, and
/// the gaps closing. A field of 1000 floes (297 warm-up steps) has 0.12 touching pairs per floe
/// then, 0.20 after 297 steps more (`floe_field_host 1000 1|297 1000 serial`): a granular gas
/// whose collisions the restitution of 0.3 and the water damp.
inline constexpr double warm_up_time = 0.05;

struct FloeResult {
  std::string backend;
  std::size_t floes;
  int steps;
  double dt;       // time step, s
  double seconds;  // wall time of the timed steps, s
  double floe_steps_per_s;
  double pairs_per_floe;        // candidate pairs over floes, mean of the timed steps' first and last
  double touching_per_floe;     // candidate pairs with a force over floes, after the last step
  std::uint64_t rebuilds;       // neighbour rebuilds during the timed steps
  double ns_per_pair;           // wall time / (steps x candidate pairs), ns
  double state_bytes_per_floe;  // Simulation::device_bytes() per floe, B (host memory on host backends)
  double table_bytes_per_floe;  // the shape table's (the cores, Simulation::table_bytes()) per floe, B
  double kinetic_energy;        // J after the last step: Omp must give Serial's bit for bit
  double max_depth;             // deepest contact point over r after the last step (Health), -
  bool ok;                      // finite, no intersecting cores, and floes touching
  PassSplit split;              // a further, shorter run timed pass by pass (after the figures above)
};

/// A square field of about n floes floating at their draft in still water (buoyancy, drag),
/// each given a random horizontal velocity from a fixed seed; timed over `steps` steps after
/// warm_up_time. The field, its floes and the water are broken_ice::'s (the builders of the
/// cone and ship scenarios); only the velocities are the benchmark's.
template <class Backend>
FloeResult run_floe_field(std::size_t n_target, int steps) {
  using Config = FloeConfig<Backend>;
  using Sim = Simulation<Config>;
  using V3 = math::Vec3<double>;
  namespace bi = scenarios::broken_ice;
  const auto p = floe_ice();
  const double side = std::sqrt(double(n_target)) * p.floe_size;  // round(side^2 / floe_size^2) = n floes
  bi::check_field(p, side, side, 2 * floe_speed, "2 x floe_speed", "neighbouring floe");
  bi::check_field_memory<Sim>(p, side, side, geometry::TriangleMesh{});
  auto set = bi::floes<typename Config::shape>(p, bi::field(p, side, side), -side / 2);
  Settings<double> s;
  s.dt_safety = 0.3;  // broken_ice_cone's
  bi::set_water(s, p, V3{});
  Sim sim(s);
  const auto m = bi::add_materials(sim, p);
  // bi::add_floes gives every floe one velocity: the same loop with a velocity each. 53 bits
  // of std::mt19937_64 make an exact double in [0, 1), the same draw on every platform.
  std::mt19937_64 rng(p.seed);
  auto unit = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  sim.set_shape_table(std::move(set.table));
  for (const auto& f : set.floes) {
    const double vx = floe_speed * (2 * unit() - 1), vy = floe_speed * (2 * unit() - 1);
    sim.add_element(f.position, f.row, m.ice, V3{vx, vy, 0}, V3{}, f.orientation);
  }
  sim.initialize();
  sim.run(std::uint64_t(std::ceil(warm_up_time / sim.dt())));
  Backend::synchronize();
  const std::size_t pairs0 = sim.pair_count();
  const std::uint64_t rebuilds0 = sim.rebuild_count();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(std::uint64_t(steps));
  Backend::synchronize();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const double n = double(sim.size()), pairs = 0.5 * double(pairs0 + sim.pair_count());
  std::size_t touching = 0;  // a host copy of one force per pair, after the clock
  for (const auto& f : sim.contact_forces()) touching += f.x != 0 || f.y != 0 || f.z != 0;
  const auto h = sim.health();
  const auto kinetic = sim.energies();
  const PassSplit split = time_split(sim, steps, 20);
  return {Backend::name,
          sim.size(),
          steps,
          sim.dt(),
          sec,
          n * steps / sec,
          pairs / n,
          double(touching) / n,
          sim.rebuild_count() - rebuilds0,
          sec * 1e9 / (double(steps) * pairs),
          double(sim.device_bytes()) / n,
          double(sim.table_bytes()) / n,
          kinetic.kinetic_translation + kinetic.kinetic_rotation,
          h.max_overlap,
          h.nonfinite == 0 && h.intersecting == 0 && touching > 0,
          split};
}

inline void print_header() {
  std::printf("%-7s %9s %6s %8s %9s %11s %8s %8s %5s %9s %10s %10s %22s %7s %s\n", "backend", "floes", "steps", "dt_us",
              "wall_s", "p-steps/s", "pairs/fl", "touch/fl", "rebld", "ns/pair", "state_B/fl", "table_B/fl", "ke_J",
              "depth", "health");
}
inline void print_row(const FloeResult& r) {
  std::printf("%-7s %9zu %6d %8.2f %9.3f %11.4g %8.3f %8.3f %5llu %9.1f %10.0f %10.0f %22.17g %7.3f %s\n",
              r.backend.c_str(), r.floes, r.steps, r.dt * 1e6, r.seconds, r.floe_steps_per_s, r.pairs_per_floe,
              r.touching_per_floe, static_cast<unsigned long long>(r.rebuilds), r.ns_per_pair, r.state_bytes_per_floe,
              r.table_bytes_per_floe, r.kinetic_energy, r.max_depth, r.ok ? "ok" : "BAD");
  print_pass_split(r.split);
}

}  // namespace icedem::bench
