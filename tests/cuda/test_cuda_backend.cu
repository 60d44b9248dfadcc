// SPDX-License-Identifier: MIT
// CUDA backend against the Serial oracle: a multi-step bonded run on both, same functors.
#include "support/doctest_config.hpp"

#include "icedem/backends/cuda.hpp"
#include "icedem/contact/linear_spring_dashpot.hpp"
#include "icedem/icedem.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/scenarios/broken_ice.hpp"
#include "icedem/scenarios/floating_sheet.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"
#include "support/floe_case.hpp"
#include "support/rounded_box.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

namespace {

using namespace icedem;

template <class B>
using Config = Policies<shapes::Sphere<double>, contact::HertzMindlin<double>, bonds::ParallelBond<double>,
                        integrators::VelocityVerlet, B>;

/// A bonded 6 x 6 x 3 cubic block of ice spheres dropped onto a floor in water: contacts,
/// bonds, walls, buoyancy and drag all take part.
template <class B>
Simulation<Config<B>> make_block(double tensile) {
  Settings<double> s;
  s.water.enabled = true;
  s.dt = 2e-6;
  Simulation<Config<B>> sim(s);
  const unsigned ice = sim.add_material(contact::sea_ice());
  const double r = 0.01;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) sim.add_element({2 * r * i, 2 * r * j, 0.011 + 2 * r * k}, r, ice, {0, 0, -2.0});
  sim.set_bond_params({.modulus = 1e9,
                       .stiffness_ratio = 2.5,
                       .radius_multiplier = 1.0,
                       .tensile_strength = tensile,
                       .shear_strength = tensile});
  sim.bond_neighbours(1e-6);
  geometry::TriangleMesh floor{"floor", {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}};
  sim.add_wall(floor, ice);
  sim.initialize();
  return sim;
}

/// A floating sheet of the issue-10 water law: cells with added mass and skin friction in a
/// current, an absorbing band along one side, bond dashpots, the rear third a dormant
/// reservoir; strong bonds so that the run stays elastic.
template <class B>
Simulation<Config<B>> make_sheet() {
  scenarios::PackingParams pk;
  pk.packing = "random";
  pk.bond_tolerance = 0.7;
  pk.max_sweeps = 50;
  const auto sheet = scenarios::floating_sheet(-0.2, -0.1, 0.4, 0.2, 0.06, 0.01, pk, 910, 1025, 0);
  Settings<double> s;
  s.dt_safety = 0.4;
  s.water.enabled = true;
  s.water.current = {0.1, 0, 0};
  s.water.skin_friction = 0.2;
  s.water.added_mass_length = 0.1;
  s.water.sponge = {.width = 0.05, .rate = 20, .x_lo = -0.2, .x_hi = 0.2, .y_lo = -0.1, .y_hi = 0.1, .edges = 8u};
  Simulation<Config<B>> sim(s);
  auto ice = contact::sea_ice();
  ice.density = sheet.element_density;
  ice.youngs_modulus = 1e7;
  const Index first = scenarios::add_floating_sheet(sim, sheet, sim.add_material(ice), {0.1, 0, 0});
  for (std::size_t k = 0; k < sheet.packing.size(); ++k)
    if (sheet.packing.x[k].x < -0.08) sim.make_dormant(first + Index(k));
  sim.set_bond_params({.modulus = 1e7,
                       .tensile_strength = 1e9,
                       .shear_strength = 1e9,
                       .damping_normal = 0.1,
                       .damping_shear = 0.1,
                       .damping_twist = 0.1,
                       .damping_bending = 0.1});
  sim.bond_neighbours(0.7);
  sim.initialize();
  return sim;
}

/// The sheet run: an edge lifted for a while, the front of the reservoir released, ice beyond
/// x = 0.25 m retired.
template <class S>
void run_sheet(S& sim) {
  const auto x0 = sim.state().x;
  for (Index i = 0; i < sim.size(); ++i)
    if (x0[i].x > 0.15) sim.set_external_force(i, {0, 0, 0.05});
  sim.run(500);
  for (Index i = 0; i < sim.size(); ++i) sim.set_external_force(i, {});
  sim.release({-0.12, -1, -1}, {1, 1, 1});
  sim.run(500);
  sim.retire_outside({-1, -1, -1}, {0.25, 1, 1});
  sim.run(500);
}

double max_relative_difference(const std::vector<math::Vec3<double>>& a, const std::vector<math::Vec3<double>>& b,
                               double scale) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, math::norm(a[k] - b[k]) / scale);
  return d;
}

}  // namespace

TEST_CASE("cuda: the memory check reads the GPU's free memory and refuses a model above it") {
  // engine/memory.hpp: in a .cu build available_device_bytes() is cudaMemGetInfo's free bytes;
  // a host build has none (tests/unit/test_limits.cpp). Free memory is at most the card's total.
  std::size_t free = 0, total = 0;
  REQUIRE(cudaMemGetInfo(&free, &total) == cudaSuccess);
  const auto available = available_device_bytes();
  REQUIRE(available.has_value());
  CHECK(*available > 0);
  CHECK(*available <= double(total));
  // A model estimated at twice the free bytes is refused as device memory, one at half of them passes.
  const MemoryEstimate big{.host_bytes = 0, .device_bytes = 2 * *available};
  CHECK_THROWS_WITH_AS(require_memory(big, "a test model", "none", std::nullopt),
                       doctest::Contains("of device memory (a test model), the GPU has"), std::invalid_argument);
  const MemoryEstimate small{.host_bytes = 0, .device_bytes = 0.5 * *available};
  CHECK_NOTHROW(require_memory(small, "a test model", "none", std::nullopt));
}

TEST_CASE("cuda: bonded block equals the serial oracle within round-off") {
  // Strong bonds: an elastic impact, so trajectories stay close and differences measure the
  // arithmetic (FMA contraction, sqrt/sin/cos last bits), not chaos.
  auto host = make_block<backends::Serial>(1e9);
  auto dev = make_block<backends::Cuda>(1e9);
  host.run(2000);
  dev.run(2000);
  const auto hs = host.state(), ds = dev.state();
  // Tolerance: 1e-9 of a radius after 2000 steps; double round-off (1e-16 relative) grows by
  // the contact stiffness over the run but stays orders of magnitude below this.
  CHECK(max_relative_difference(hs.x, ds.x, 0.01) < 1e-9);
  const auto eh = host.energies(), ed = dev.energies();
  CHECK(std::abs(eh.bond - ed.bond) <= 1e-6 * std::abs(eh.bond) + 1e-12);
  CHECK(std::abs(host.wall_load(0).force.z - dev.wall_load(0).force.z) <= 1e-6 * std::abs(host.wall_load(0).force.z));
}

TEST_CASE("cuda: two runs are bit-identical and break the same bonds") {
  auto a = make_block<backends::Cuda>(2e4);
  auto b = make_block<backends::Cuda>(2e4);
  a.run(3000);
  b.run(3000);
  const auto sa = a.state(), sb = b.state();
  bool same = true;
  for (std::size_t k = 0; k < sa.x.size(); ++k) same = same && sa.x[k] == sb.x[k] && sa.v[k] == sb.v[k];
  CHECK(same);
  CHECK(a.broken_bond_count() == b.broken_bond_count());
  CHECK(a.broken_bond_count() > 0);
  auto h = make_block<backends::Serial>(2e4);
  h.run(3000);
  // Breaking is a threshold: last-bit differences can flip a bond near its strength, so the
  // serial count is matched within 5 %.
  const double nh = double(h.broken_bond_count()), nd = double(a.broken_bond_count());
  MESSAGE("broken bonds: serial " << nh << ", cuda " << nd);
  CHECK(std::abs(nh - nd) <= 0.05 * nh + 1);
}

TEST_CASE("cuda: a run continued from its checkpoint is bit-identical; the serial backend reads it too") {
  const auto file = std::filesystem::temp_directory_path() / "icedem_cuda_checkpoint.bin";
  auto whole = make_block<backends::Cuda>(2e4);
  whole.run(1500);
  whole.save_checkpoint(file);
  whole.run(1500);
  auto resumed = make_block<backends::Cuda>(2e4);
  resumed.restore_checkpoint(file);
  resumed.run(1500);
  const auto sa = whole.state(), sb = resumed.state();
  CHECK((sa.x == sb.x && sa.v == sb.v && sa.w == sb.w));
  CHECK(whole.broken_bond_count() == resumed.broken_bond_count());
  CHECK(whole.broken_bond_count() > 0);
  // Same layout on host and device: the serial oracle continues the CUDA run, within the
  // round-off of the two backends (FMA contraction), i.e. the tolerance of the test above.
  auto host = make_block<backends::Serial>(2e4);
  host.restore_checkpoint(file);
  CHECK(host.step_count() == 1500);
  host.run(1500);
  const double nh = double(host.broken_bond_count()), nd = double(whole.broken_bond_count());
  CHECK(std::abs(nh - nd) <= 0.05 * nd + 1);
}

TEST_CASE(
    "cuda: a floating sheet with cells, added mass, bands, dashpots and a fed reservoir equals the serial oracle") {
  auto host = make_sheet<backends::Serial>();
  auto dev = make_sheet<backends::Cuda>();
  CHECK(host.dt() == dev.dt());
  run_sheet(host);
  run_sheet(dev);
  const auto hs = host.state(), ds = dev.state();
  CHECK(max_relative_difference(hs.x, ds.x, 0.01) < 1e-9);
  CHECK(max_relative_difference(hs.v, ds.v, 0.1) < 1e-9);
  CHECK(host.live_count() == dev.live_count());
  auto again = make_sheet<backends::Cuda>();
  run_sheet(again);
  const auto as = again.state();
  bool same = true;
  for (std::size_t k = 0; k < as.x.size(); ++k) same = same && as.x[k] == ds.x[k] && as.v[k] == ds.v[k];
  CHECK(same);
}

namespace {

template <class B>
using BoxConfig = Policies<testing::RoundedBox<double>, contact::LinearSpringDashpot<double>, bonds::NoBond<double>,
                           integrators::RigidBodyVerlet, B>;

/// Nine rounded boxes, turned at random, dropped onto a fixed slab (the shape seam's oriented
/// path: keyed multi-point contacts, quaternions, the rigid-body integrator).
template <class B>
Simulation<BoxConfig<B>> make_boxes() {
  Simulation<BoxConfig<B>> sim;
  contact::Material m;
  m.density = 900;
  m.restitution = 0.3;
  m.friction = 0.4;
  m.linear_stiffness = 4e5;
  const unsigned mat = sim.add_material(m);
  sim.add_element({0, 0, 0}, testing::RoundedBox<double>::Geometry{{0.6, 0.6, 0.05}, 0.01}, mat);
  sim.prescribe(0, true, true);
  for (int k = 0; k < 9; ++k) {
    const math::Vec3<double> axis{0.3 * std::sin(1.0 + k), 0.3 * std::cos(2.0 * k), 0.2 * k};
    sim.add_element({0.3 * (k % 3) - 0.3, 0.3 * (k / 3) - 0.3, 0.2 + 0.02 * k},
                    testing::RoundedBox<double>::Geometry{{0.1, 0.07, 0.04}, 0.01}, mat, {0, 0, -0.5}, {},
                    math::from_rotation_vector(axis));
  }
  sim.initialize();
  return sim;
}

}  // namespace

TEST_CASE("cuda: oriented rounded boxes (the shape seam) equal the serial oracle and repeat bit for bit") {
  auto host = make_boxes<backends::Serial>();
  auto dev = make_boxes<backends::Cuda>();
  auto again = make_boxes<backends::Cuda>();
  const auto steps = static_cast<std::uint64_t>(0.4 / host.dt());  // through the first impacts
  host.run(steps);
  dev.run(steps);
  again.run(steps);
  CHECK(host.energies().contact > 0);
  const auto hs = host.state(), ds = dev.state(), as = again.state();
  // 1e-9 of a box size, as for the spheres: round-off (FMA contraction) grown by a few impacts.
  CHECK(max_relative_difference(hs.x, ds.x, 0.1) < 1e-9);
  bool same = true;
  for (std::size_t k = 0; k < as.x.size(); ++k) {
    const auto qa = again.orientation(static_cast<Index>(k)), qd = dev.orientation(static_cast<Index>(k));
    same = same && as.x[k] == ds.x[k] && as.w[k] == ds.w[k] && qa.w == qd.w && qa.x == qd.x && qa.y == qd.y &&
           qa.z == qd.z;
  }
  CHECK(same);
}

namespace {

template <class B>
using FloeConfig = Policies<shapes::DilatedPolyhedron<double>, contact::LinearSpringDashpot<double>,
                            bonds::NoBond<double>, integrators::RigidBodyVerlet, B>;

}  // namespace

TEST_CASE("cuda: polyhedron floes against a cone equal the serial oracle and repeat bit for bit") {
  // Issue 13's acceptance: CUDA bit-identical run to run, within 1e-9 body sizes of Serial after
  // 1000 steps. The floes' narrow phase (K = 16 keyed points), the cone's features, the rigid-body
  // step and the panel water all run as device functors here.
  const auto p = test::small_floe_field();
  auto host = scenarios::BrokenIceCone::build<FloeConfig<backends::Serial>>(p);
  auto dev = scenarios::BrokenIceCone::build<FloeConfig<backends::Cuda>>(p);
  auto again = scenarios::BrokenIceCone::build<FloeConfig<backends::Cuda>>(p);
  REQUIRE(host.size() == dev.size());
  host.run(1000);
  dev.run(1000);
  again.run(1000);
  const auto hs = host.state(), ds = dev.state(), as = again.state();
  // Body size: the floe size, 0.15 m.
  CHECK(max_relative_difference(hs.x, ds.x, p.floe_size) < 1e-9);
  bool same = true;
  for (std::size_t k = 0; k < as.x.size(); ++k) {
    const auto qa = again.orientation(static_cast<Index>(k)), qd = dev.orientation(static_cast<Index>(k));
    same = same && as.x[k] == ds.x[k] && as.v[k] == ds.v[k] && as.w[k] == ds.w[k] && qa.w == qd.w && qa.x == qd.x &&
           qa.y == qd.y && qa.z == qd.z;
  }
  CHECK(same);
  // Then on past first contact (about 0.15 s): the two device runs give the same load on the
  // cone bit for bit, and it is a load (the serial run is not compared here: contacts amplify
  // the round-off apart, as two different machines would).
  const auto chunk = static_cast<std::uint64_t>(0.005 / dev.dt());
  double max_fx = 0;
  bool same_load = true;
  for (int k = 0; k < 50; ++k) {
    dev.run(chunk);
    again.run(chunk);
    const auto fd = dev.wall_load(0).force, fa = again.wall_load(0).force;
    max_fx = std::max(max_fx, fd.x);
    same_load = same_load && fd.x == fa.x && fd.y == fa.y && fd.z == fa.z;
  }
  INFO("largest Fx ", max_fx, " N up to t = ", dev.time(), " s");
  CHECK(max_fx > 0);
  CHECK(same_load);
}
