// SPDX-License-Identifier: MIT
// Bit-identical results (DESIGN.md sec. 5): a bonded block breaking on a floor in water, run twice,
// and on OpenMP against Serial at several thread counts.
#include "support/doctest_config.hpp"

#include "icedem/icedem.hpp"
#include "icedem/scenarios/floating_sheet.hpp"

#include <cstdint>
#include <cstring>
#include <vector>

#if defined(ICEDEM_HAVE_OMP)
#include <omp.h>

#include "icedem/backends/omp.hpp"
#endif

namespace {

using T = double;
using V3 = icedem::math::Vec3<T>;
template <class Backend>
using Bonded = icedem::Policies<icedem::shapes::Sphere<T>, icedem::contact::HertzMindlin<T>,
                                icedem::bonds::ParallelBond<T>, icedem::integrators::VelocityVerlet, Backend>;

/// What a run leaves behind: the element state and the bond breaks in bond order.
struct Outcome {
  icedem::HostState<T> state;
  std::vector<icedem::BreakEvent<T>> breaks;
  std::size_t bonds = 0;
  std::uint64_t rebuilds = 0;
  std::vector<icedem::PassTime> passes;  // with the pass clock on
};

/// An 8 x 8 x 4 block of 5 cm ice spheres on a cubic lattice (256 elements, 640 bonds) falls at
/// 3 m/s, tilted and spinning, onto a floor of 2 x 12 x 12 triangles under water 0.15 m deep;
/// the impact breaks part of the bonds.
template <class Backend>
Outcome drop_block(int steps, bool timed = false) {
  const T r = 0.05;
  icedem::Settings<T> s;
  s.water.enabled = true;
  s.water.level = 0.15;
  s.water.current = {0.2, 0.1, 0};
  icedem::Simulation<Bonded<Backend>> sim(s);
  const auto ice = sim.add_material(icedem::contact::sea_ice());
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const V3 p{(i - 3.5) * 2 * r, (j - 3.5) * 2 * r, r + 0.002 + k * 2 * r + 0.004 * i};  // tilted: one edge first
        const V3 spin{0.0, 0.0, 2.0};
        sim.add_element(p, r, ice, V3{0.3, 0.1, -3.0} + icedem::math::cross(spin, p), spin);
      }
  sim.set_bond_params({.modulus = 1e9,
                       .stiffness_ratio = 2.5,
                       .radius_multiplier = 1.0,
                       .tensile_strength = 1e6,
                       .shear_strength = 1e6});
  sim.bond_neighbours(0.01);
  icedem::geometry::TriangleMesh floor{"floor", {}, {}};
  const int n = 12;
  const T cell = 0.1;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) floor.vertices.push_back({(i - n / 2) * cell, (j - n / 2) * cell, 0.0});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<icedem::Index>(j * (n + 1) + i);
      floor.triangles.push_back({a, a + 1, a + n + 2});
      floor.triangles.push_back({a, a + n + 2, a + n + 1});
    }
  sim.add_wall(floor, ice);
  sim.initialize();
  sim.time_passes(timed);
  const std::uint64_t rebuilds_before = sim.rebuild_count();
  sim.run(steps);
  Outcome o{sim.state(), sim.breaks_since(0), sim.bond_count(), sim.rebuild_count(), sim.pass_times()};
  o.rebuilds -= rebuilds_before;
  return o;
}

/// A floating random-packed sheet (0.4 x 0.2 x 0.06 m, 580-odd elements) pushed by a dormant
/// reservoir at 0.3 m/s in a current into a vertical wall (touching its front at the start): water cells with added
/// mass, skin friction, form drag on elements whose bonds broke, an absorbing band, bond dashpots, the reservoir's
/// front released after 400 steps and ice beyond the wall retired after 800.
template <class Backend>
Outcome push_floe(int steps) {
  icedem::scenarios::PackingParams pk;
  pk.packing = "random";
  pk.bond_tolerance = 0.7;
  pk.max_sweeps = 50;
  const auto sheet = icedem::scenarios::floating_sheet(-0.2, -0.1, 0.4, 0.2, 0.06, 0.01, pk, 910, 1025, 0);
  icedem::Settings<T> s;
  s.dt_safety = 0.4;
  s.water.enabled = true;
  s.water.current = {0.3, 0, 0};
  s.water.skin_friction = 0.05;
  s.water.added_mass_length = 0.2;
  s.water.sponge = {.width = 0.04, .rate = 30, .x_lo = -1, .x_hi = 1, .y_lo = -0.1, .y_hi = 0.1, .edges = 4u | 8u};
  icedem::Simulation<Bonded<Backend>> sim(s);
  auto ice = icedem::contact::sea_ice();
  ice.density = sheet.element_density;
  ice.youngs_modulus = 5e7;
  const unsigned m = sim.add_material(ice);
  const auto first = icedem::scenarios::add_floating_sheet(sim, sheet, m, {0.3, 0, 0});
  for (std::size_t k = 0; k < sheet.packing.size(); ++k)
    if (sheet.packing.x[k].x < -0.1) sim.make_dormant(first + icedem::Index(k));
  sim.set_bond_params({.modulus = 5e7,
                       .tensile_strength = 2e4,
                       .shear_strength = 6e4,
                       .damping_normal = 0.05,
                       .damping_shear = 0.05,
                       .damping_twist = 0.05,
                       .damping_bending = 0.05});
  sim.bond_neighbours(0.7);
  sim.add_wall({"wall", {{0.196, -1, -1}, {0.196, 1, -1}, {0.196, 1, 1}, {0.196, -1, 1}}, {{0, 1, 2}, {0, 2, 3}}}, m);
  sim.initialize();
  sim.run(steps / 3);
  sim.release({-0.12, -1, -1}, {1, 1, 1});
  sim.run(steps / 3);
  sim.retire_outside({-1, -1, -1}, {0.2, 1, 1});
  sim.run(steps - 2 * (steps / 3));
  return {sim.state(), sim.breaks_since(0), sim.bond_count(), sim.rebuild_count(), {}};
}

template <class U>
bool same_bits(const std::vector<U>& a, const std::vector<U>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(U)) == 0);
}

/// Field by field (the struct has padding), floating-point fields compared exactly.
bool same_breaks(const std::vector<icedem::BreakEvent<T>>& a, const std::vector<icedem::BreakEvent<T>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].step != b[k].step || a[k].time != b[k].time || !(a[k].point == b[k].point) || a[k].mode != b[k].mode ||
        a[k].i != b[k].i || a[k].j != b[k].j)
      return false;
  return true;
}

void check_identical(const Outcome& a, const Outcome& b) {
  CHECK(same_bits(a.state.x, b.state.x));
  CHECK(same_bits(a.state.v, b.state.v));
  CHECK(same_bits(a.state.w, b.state.w));
  CHECK(same_bits(a.state.f, b.state.f));
  CHECK(same_bits(a.state.t, b.state.t));
  CHECK(same_breaks(a.breaks, b.breaks));
  CHECK(a.rebuilds == b.rebuilds);
}

constexpr int steps = 1000;  // 11 ms: impact, breaking, first rebounds

}  // namespace

TEST_CASE("a bonded block breaking on a floor in water gives bit-identical results run to run") {
  const Outcome a = drop_block<ICEDEM_TEST_BACKEND>(steps);
  const Outcome b = drop_block<ICEDEM_TEST_BACKEND>(steps);
  MESSAGE(a.breaks.size() << " of " << a.bonds << " bonds broke; " << a.rebuilds << " neighbour rebuilds");
  // The run exercises failure: some bonds break, not all.
  CHECK(a.bonds == 640);
  CHECK(a.breaks.size() > 0);
  CHECK(a.breaks.size() < a.bonds);
  check_identical(a, b);
}

TEST_CASE("a floating sheet with its water, dashpots and a fed reservoir gives bit-identical results run to run") {
  const Outcome a = push_floe<ICEDEM_TEST_BACKEND>(1200);
  const Outcome b = push_floe<ICEDEM_TEST_BACKEND>(1200);
  MESSAGE(a.breaks.size() << " of " << a.bonds << " bonds broke; " << a.rebuilds << " neighbour rebuilds");
  CHECK(a.breaks.size() > 0);
  check_identical(a, b);
}

TEST_CASE("the pass clock leaves the run bit for bit as it was and counts each pass once a step") {
  const Outcome plain = drop_block<ICEDEM_TEST_BACKEND>(200);
  const Outcome timed = drop_block<ICEDEM_TEST_BACKEND>(200, true);
  check_identical(plain, timed);
  CHECK(plain.passes.empty());
  const auto calls = [&](const char* name) {
    for (const auto& p : timed.passes)
      if (p.name == name) return p.calls;
    return std::uint64_t{0};
  };
  // Every step: one drift, one read-back, one bond pass, one element pass; a rebuild on some.
  CHECK(calls("DriftPass") == 200);
  CHECK(calls("rebuild check") == 200);
  CHECK(calls("BondPass") == 200);
  CHECK(calls("ElementPass") == 200);
  CHECK(calls("rebuild") == timed.rebuilds);
  CHECK(timed.rebuilds > 0);
  // The rebuild's own launches count in its phase, not on their own.
  CHECK(calls("CountWallCandidates") == 0);
  for (const auto& p : timed.passes) CHECK(p.seconds >= 0);
}

#if defined(ICEDEM_HAVE_OMP)
TEST_CASE("the OpenMP backend equals Serial bit for bit on a fed floating sheet") {
  const Outcome serial = push_floe<icedem::backends::Serial>(1200);
  const int before = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    omp_set_num_threads(threads);
    check_identical(serial, push_floe<icedem::backends::Omp>(1200));
  }
  omp_set_num_threads(before);
}

TEST_CASE("the OpenMP backend equals Serial bit for bit at any thread count") {
  const Outcome serial = drop_block<icedem::backends::Serial>(steps);
  const int before = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    omp_set_num_threads(threads);
    check_identical(serial, drop_block<icedem::backends::Omp>(steps));
  }
  omp_set_num_threads(before);
  // And with the thread count the environment gives (OMP_NUM_THREADS).
  CAPTURE(before);
  check_identical(serial, drop_block<icedem::backends::Omp>(steps));
}
#endif
