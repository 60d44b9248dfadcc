// SPDX-License-Identifier: MIT
// Benchmark body: a floating bonded HCP ice slab, timed per step on one backend.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "floor_probe.hpp"
#include "icedem/icedem.hpp"
#include "icedem/scenarios/ice_sheet.hpp"
#include "pass_split.hpp"

namespace icedem::bench {

struct SlabResult {
  std::string backend;
  std::size_t elements, bonds, pairs;
  int steps;
  double seconds;
  double particle_steps_per_s;
  double device_bytes_per_element;
  double modelled_bytes_per_step;  // least traffic of one step from the layout, B
  ProbeResult probe;               // the floor probe on the same bonds (floor_probe.hpp)
  PassSplit split;                 // a second, shorter run timed pass by pass
};

/// Least bytes one step must move: each array a pass touches read (and written) once; the
/// gathered neighbour reads are assumed cached (DESIGN.md sec. 6).
template <class Sim>
double modelled_bytes(const Sim& sim) {
  using T = typename Sim::T;
  const double v3 = 3 * sizeof(T), s = sizeof(T);
  const double n = sim.size(), nb = sim.bond_count(), np = sim.pair_count();
  // drift: read x v w f t inv_m inv_i flags, write x v w; rebuild check: read x x_ref
  const double drift = n * (5 * v3 + 2 * s + 1 + 3 * v3) + n * 2 * v3;
  // bond pass: ends, state read + write, force and torque on i written
  const double bond = nb * (2 * 4 + 2 * sizeof(typename Sim::BondState) + 2 * v3);
  // contact pass (pairs without a bond): ends, history read + write, outputs written
  const double contact = np * (2 * 4 + 2 * sizeof(typename Sim::History) + 2 * v3 + s);
  // element pass: row offsets, gathered force + torque per incidence (and the lower end's id at
  // the upper end), element read, f t v w written
  const double element = n * (4 * 2 * 4 + 2 * 4 + (5 * v3 + 4 * s + 4 + 1) + 4 * v3) + (nb + np) * (4 * v3 + 4 + 4);
  return drift + bond + contact + element;
}

/// Floating slab of about n spheres of radius 0.02 m, six HCP layers thick, given a small
/// standing wave of vertical velocity so that bonds and water forces work every step.
template <class Backend>
SlabResult run_slab(std::size_t n_target, int steps) {
  using Config = Policies<shapes::Sphere<double>, contact::HertzMindlin<double>, bonds::ParallelBond<double>,
                          integrators::VelocityVerlet, Backend>;
  const double r = 0.02;
  const int layers = 6;
  const double per_layer = double(n_target) / layers;
  const double side = std::sqrt(per_layer * 2 * std::sqrt(3.0) * r * r);  // hex cell area 2 sqrt(3) r^2
  scenarios::BoxPacking box{side, side, 2 * r + (layers - 1) * 2 * r * std::sqrt(2.0 / 3.0) + 1e-9, r};
  auto x = scenarios::hcp_packing(box);
  Settings<double> s;
  s.water.enabled = true;
  Simulation<Config> sim(s);
  const unsigned ice = sim.add_material(contact::sea_ice());
  const double shift = scenarios::floating_shift(x, r, 910, 1025, 0);
  const double k = 2 * 3.14159265358979 / side;
  for (const auto& p : x)
    sim.add_element({p.x, p.y, p.z + shift}, r, ice, {0, 0, 0.01 * std::sin(k * p.x) * std::cos(k * p.y)});
  sim.set_bond_params({.modulus = 1e9,
                       .stiffness_ratio = 2.5,
                       .radius_multiplier = 1.0,
                       .tensile_strength = 1e7,
                       .shear_strength = 1e7});
  sim.bond_neighbours(1e-6);
  sim.initialize();
  sim.run(10);  // warm-up: first rebuilds, allocations, kernel loads
  Backend::synchronize();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  Backend::synchronize();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ProbeResult probe = run_floor_probe<Backend>(sim.state().x, sim.bond_ends(), sim.bond_states(), steps);
  const PassSplit split = time_split(sim, steps, 20);
  return {Backend::name,
          sim.size(),
          sim.bond_count(),
          sim.pair_count(),
          steps,
          sec,
          double(sim.size()) * steps / sec,
          double(sim.device_bytes()) / sim.size(),
          modelled_bytes(sim),
          probe,
          split};
}

inline void print_header() {
  std::printf("%-7s %10s %10s %10s %6s %9s %12s %10s %10s %9s %12s %10s %9s %9s\n", "backend", "elements", "bonds",
              "pairs", "steps", "wall_s", "p-steps/s", "dev_B/el", "model_B/el", "GB/s", "probe_p-s/s", "probe_B/el",
              "probe_GB/s", "of_probe");
}
inline void print_row(const SlabResult& r) {
  const double gbs = r.modelled_bytes_per_step * r.steps / r.seconds / 1e9;
  const double probe_gbs = r.probe.modelled_bytes_per_step * r.probe.steps / r.probe.seconds / 1e9;
  std::printf("%-7s %10zu %10zu %10zu %6d %9.3f %12.4g %10.0f %10.0f %9.2f %12.4g %10.0f %9.2f %9.3f\n",
              r.backend.c_str(), r.elements, r.bonds, r.pairs, r.steps, r.seconds, r.particle_steps_per_s,
              r.device_bytes_per_element, r.modelled_bytes_per_step / r.elements, gbs, r.probe.particle_steps_per_s,
              r.probe.modelled_bytes_per_step / r.elements, probe_gbs,
              r.particle_steps_per_s / r.probe.particle_steps_per_s);
  print_pass_split(r.split);
}

}  // namespace icedem::bench
