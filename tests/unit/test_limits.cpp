// SPDX-License-Identifier: MIT
// Limits checked before any work: the run's times (no record, no frame, too many steps) and the
// memory a model needs against the memory the machine has, its estimate against a built model's.
#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>

#include "icedem/backends/serial.hpp"
#include "icedem/contact/linear_spring_dashpot.hpp"
#include "icedem/engine/memory.hpp"
#include "icedem/engine/simulation.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/scenarios/broken_ice.hpp"
#include "icedem/scenarios/level_ice.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"
#include "icedem/scenarios/run_params.hpp"
#include "icedem/scenarios/ship_broken_ice.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"
#include "support/doctest_config.hpp"

using namespace icedem;

namespace {

std::string refusal(const scenarios::RunParams& r, double t_end, double frame_every) {
  try {
    r.check_times(t_end, frame_every);
  } catch (const io::ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("run times: a record interval, frame interval or dt that gives no record, no frame or too many steps") {
  scenarios::RunParams r;
  CHECK(refusal(r, 2.0, 0.1).empty());  // the defaults: a record each 1 ms
  r.sample_every = 3;
  CHECK(refusal(r, 2.0, 0.0) == "sample_every = 3 s gives no record before t_end = 2 s; allowed range (0, 2) s");
  r.sample_every = 2;  // the first record would be at t_end itself: refused too
  CHECK(refusal(r, 2.0, 0.0).find("sample_every = 2 s") == 0);
  r = {};
  CHECK(refusal(r, 2.0, 2.0).empty());  // a frame at the start and one at the end
  CHECK(refusal(r, 2.0, 2.5) ==
        "frame_every = 2.5 s gives no frame after the first before t_end = 2 s; allowed range (0, 2] s, or 0 for no "
        "frames");
  r.checkpoint_every = 10;  // none before the end, as with 0: allowed
  CHECK(refusal(r, 2.0, 0.0).empty());
  r = {};
  r.dt = 1e-12;
  const std::string m = refusal(r, 2.0, 0.0);
  CHECK(m.find("dt = 1e-12 s needs 2e+12 steps to t_end = 2 s, more than a run can count (4.29497e+09)") == 0);
  CHECK(m.find("allowed range [4.65661e-10, critical] s") != std::string::npos);
  r.dt = 1e-9;  // 2e9 steps: countable (below 1e-3 of the critical step it is refused later)
  CHECK(refusal(r, 2.0, 0.0).empty());
}

TEST_CASE("the cone refuses, before any work, what its design codes or its water would refuse later") {
  // Found by tools/hostile-inputs.sh: structure_friction = 0.6 or cone_angle = 85 ran the whole
  // job and then failed in its summary's ISO 19906 check (issue 15); ice_density = 2000 was
  // refused by the floating sheet's builder without the key's name.
  using Cone = scenarios::LevelIceCone;
  const auto refusal_of = [](auto edit) {
    Cone::Params p;
    edit(p);
    try {
      Cone::check(p);
    } catch (const io::ParameterError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refusal_of([](Cone::Params&) {}).empty());
  const std::string friction = refusal_of([](Cone::Params& p) { p.structure_friction = 0.6; });
  INFO(friction);
  CHECK(friction.find("the design codes (ISO 19906, Ralston) refuse this cone and ice: iso19906_cone: "
                      "ice_structure_friction must be in [0, min(tan, cot)(cone_angle)) = [0, 0.577350), got 0.6") ==
        0);
  CHECK(friction.find("check structure_friction = 0.6 and cone_angle = 60 deg") != std::string::npos);
  const std::string steep = refusal_of([](Cone::Params& p) { p.cone_angle = 85; });
  CHECK(steep.find("check structure_friction = 0.12 and cone_angle = 85 deg") != std::string::npos);
  // Water of 1e300 kg/m^3: ISO's Hb exceeds the sheet's strength; the key is among the inputs named.
  const std::string dense = refusal_of([](Cone::Params& p) { p.water_density = 1e300; });
  CHECK(dense.find("Hb / (flexural_strength lc h) < 1") != std::string::npos);
  CHECK(dense.find("water_density") != std::string::npos);
  CHECK(refusal_of([](Cone::Params& p) { p.ice_density = 2000; }) ==
        "ice_density = 2000 kg/m^3 must be below water_density = 1025 kg/m^3 for the ice to float; allowed range (0, "
        "water_density)");
}

TEST_CASE("memory: bytes per element and bond from the columns, and the refusal names the need and the machine") {
  using B = ColumnBytes<double, bonds::ParallelBond<double>::State, contact::HertzMindlin<double>::History>;
  // 7 Vec3 + 4 doubles + material + flags + water cell (3 doubles) + cell key, id, begin, end
  // + 8 row offsets = 168 + 32 + 4 + 1 + 24 + 16 + 32.
  CHECK(B::element == 7 * 24 + 4 * 8 + 4 + 1 + 24 + 4 * 4 + 8 * 4);
  CHECK(B::bond > sizeof(bonds::ParallelBond<double>::State));
  const ModelCounts n{.elements = 1e6, .bonds = 5e6, .pairs = 5e6, .wall_triangles = 1000};
  const auto host =
      estimate_memory<double, bonds::ParallelBond<double>::State, contact::HertzMindlin<double>::History>(n, true);
  const auto cuda =
      estimate_memory<double, bonds::ParallelBond<double>::State, contact::HertzMindlin<double>::History>(n, false);
  CHECK(host.device_bytes == cuda.device_bytes);
  CHECK(host.host_bytes == doctest::Approx(cuda.host_bytes + cuda.device_bytes));
  CHECK(host.host_bytes > 1e9);  // a million bonded spheres take over a gigabyte
  CHECK(host.host_bytes < 5e9);

  CHECK_FALSE(memory_shortfall(1e9, 2e9, "x", "y"));
  CHECK_FALSE(memory_shortfall(1e12, std::nullopt, "x", "y"));  // /proc/meminfo unreadable: not checked
  const auto m = memory_shortfall(812e9, 12.3e9, "a sheet", "make the sheet smaller");
  REQUIRE(m);
  CHECK(*m ==
        "the model needs about 812 GB of host memory (a sheet), this machine has 12.3 GB available (MemAvailable, "
        "/proc/meminfo); make the sheet smaller");
  CHECK_THROWS_AS(require_memory({2e9, 2e9}, "x", "y", 1e9), std::invalid_argument);
  CHECK_NOTHROW(require_memory({2e9, 2e9}, "x", "y", std::nullopt));
  // On Linux the machine's memory is read; a positive number of bytes.
  if (const auto avail = available_host_bytes()) CHECK(*avail > 0);
}

TEST_CASE("memory: a sheet too large for the machine is refused before its packing is generated") {
  scenarios::LevelIceParams ice;  // h = 0.15 m, r = 0.02 m, random packing at solid fraction 0.55
  // The cone's default sheet, 1.2 m x 1 m, holds 2841 spheres (its log line): the estimate
  // from the volume, the solid fraction and the mean sphere volume is that count within 1 %.
  CHECK(scenarios::level_ice::sheet_spheres(ice, 1.2, 1.0) == doctest::Approx(2841).epsilon(0.01));
  CHECK_NOTHROW(scenarios::level_ice::check_sheet_memory(ice, 1.2, 1.0, 16e9));
  // sheet_width = 1e6 m: 5.9e9 spheres, terabytes.
  std::string what;
  try {
    scenarios::level_ice::check_sheet_memory(ice, 2.5, 1e6, 16e9);
  } catch (const io::ParameterError& e) {
    what = e.what();
  }
  INFO(what);
  CHECK(what.find("the model needs about") == 0);
  CHECK(what.find("a sheet of 2.5 m x 1e+06 m x 0.15 m holds about 5.92e+09 spheres of radius 0.02 m") !=
        std::string::npos);
  CHECK(what.find("this machine has 16 GB available") != std::string::npos);
  CHECK(what.find("make the sheet smaller or the spheres larger (radius)") != std::string::npos);
  // Unknown memory: not checked, and no allocation happens here either way.
  CHECK_NOTHROW(scenarios::level_ice::check_sheet_memory(ice, 2.5, 1e6, std::nullopt));
}

TEST_CASE("memory: a specimen too large for the machine, or for the GPU, is refused before a sphere is placed") {
  scenarios::PackingParams hcp;  // the laboratory's default packing
  // A 0.1 m cube of 5 mm spheres: pi / (3 sqrt 2) x 1e-3 m^3 / (pi / 6 x 1.25e-7 m^3) = 11 314
  // spheres (an upper bound for the lattice); a 10 m cube of them 1.13e10.
  CHECK_NOTHROW(scenarios::check_specimen_memory({0.1, 0.1, 0.1}, 0.005, hcp, 16e9, std::nullopt));
  std::string what;
  try {
    scenarios::check_specimen_memory({10, 10, 10}, 0.005, hcp, 16e9, std::nullopt);
  } catch (const io::ParameterError& e) {
    what = e.what();
  }
  INFO(what);
  CHECK(what.find("the model needs about") == 0);
  CHECK(what.find("a hcp specimen of 10 m x 10 m x 10 m holds about 1.13e+10 spheres of diameter 0.005 m") !=
        std::string::npos);
  CHECK(what.find("make the specimen smaller or the spheres larger (diameter)") != std::string::npos);
  // The GPU's free memory is checked against the device columns alone (a CUDA build passes
  // cudaMemGetInfo's figure; here it is given): a 1 m cube of 5 mm random spheres, 8.08e6 of
  // them, needs ColumnBytes x counts.
  scenarios::PackingParams random;
  random.packing = "random";
  const double n = 0.55 * 1.0 / (4.0 / 3.0 * 3.14159265358979 * 0.0025 * 0.0025 * 0.0025 * 1.04);
  const auto e = estimate_memory<double, bonds::ParallelBond<double>::State, contact::HertzMindlin<double>::History>(
      {.elements = n, .bonds = 6 * n, .pairs = 6 * n}, false);
  what.clear();
  try {
    scenarios::check_specimen_memory({1, 1, 1}, 0.005, random, std::nullopt, 0.5 * e.device_bytes);
  } catch (const io::ParameterError& ex) {
    what = ex.what();
  }
  INFO(what);
  CHECK(what.find("of device memory (a random specimen of 1 m x 1 m x 1 m holds about 8.08e+06 spheres") !=
        std::string::npos);
  CHECK(what.find("the GPU has") != std::string::npos);
  CHECK_NOTHROW(scenarios::check_specimen_memory({1, 1, 1}, 0.005, random, std::nullopt, 2 * e.device_bytes));
  // No device (a host build): not checked.
  CHECK(!available_device_bytes());
}

TEST_CASE("memory: the estimate from the counts and ColumnBytes is what a built sheet holds on its backend") {
  using Config = Policies<shapes::Sphere<double>, contact::HertzMindlin<double>, bonds::ParallelBond<double>,
                          integrators::VelocityVerlet, backends::Serial>;
  using Cone = scenarios::LevelIceCone;
  // The cone scenario's CI-sized sheet (tests/physics/test_cone_scenario.cpp), 0.5 m x 0.4 m:
  // water cells, bonds, contact pairs (bonds only below gaps of 0.1 r, so the wider gaps within
  // the skin are pairs), the cone's triangles; drifting from the start, 0.05 m off the cone and
  // without side walls, so that its lists are rebuilt and no element is near a wall.
  Cone::Params p;
  p.sheet_length = 0.5;
  p.sheet_width = 0.4;
  p.diameter = 0.2;
  p.neck_diameter = 0.1;
  p.gap = 0.05;
  p.confined = 0;
  p.t_end = 0.15;
  p.ramp_time = 0;
  p.packing.bond_tolerance = 0.1;
  p.frame_every = 0;
  auto sim = Cone::build<Config>(p);
  // Three rebuilds (about 500 steps, 5 mm of drift): the previous rebuild's lists, which the
  // estimate counts as large as the current ones, are a list of this sheet too.
  for (int k = 0; k < 3000 && sim.rebuild_count() < 3; ++k) sim.step();
  REQUIRE(sim.rebuild_count() >= 3);
  ModelCounts n{.elements = double(sim.size()), .bonds = double(sim.bond_count()), .pairs = double(sim.pair_count())};
  for (unsigned w = 0; w < sim.wall_count(); ++w) n.wall_triangles += double(sim.wall_triangles(w).size());
  REQUIRE(n.bonds > 0);
  REQUIRE(n.pairs > 0);
  REQUIRE(n.wall_triangles > 0);
  const auto e =
      estimate_memory<double, bonds::ParallelBond<double>::State, contact::HertzMindlin<double>::History>(n, true);
  const double held = double(sim.device_bytes());
  INFO("elements ", n.elements, ", bonds ", n.bonds, ", pairs ", n.pairs, ", triangles ", n.wall_triangles,
       ": estimate ", e.device_bytes, " B, held ", held, " B");
  // Within 1 %: measured 0.25 % (473 elements, 1345 bonds, 253 pairs, 480 triangles), the
  // columns sized otherwise than one entry per element, bond, pair or triangle: the triangle
  // grid's 2.6 entries per cone triangle (+0.55 %) and the cell index's 0.46 cells per element
  // (-0.36 %), each wall's motion, grid and box and each row index's one entry more (+0.06 %).
  // Capacity beyond size (a vector regrown by a later rebuild) is none here; a column the
  // estimate missed would show: the water cells alone are 2 % of these bytes.
  CHECK(held == doctest::Approx(e.device_bytes).epsilon(0.01));
}

namespace {
// The bundle of the broken-ice programs (examples/broken_ice_cone), on the host.
using FloeConfig = Policies<shapes::DilatedPolyhedron<double>, contact::LinearSpringDashpot<double>,
                            bonds::NoBond<double>, integrators::RigidBodyVerlet, backends::Serial>;
using FloeSim = Simulation<FloeConfig>;
}  // namespace

TEST_CASE("memory: the floe-field estimate's columns are what a built polyhedron model holds") {
  // broken_ice_cone's default field, 30 floes of 0.2 m, 5 mm off the model cone: pairs and, from
  // the start, wall rows. The lists of the first rebuild (initialize) and of the next one: then
  // every list column was allocated once at its size (a later, longer list regrows a vector to
  // twice its capacity, which thrust does as std::vector). The estimate counts the previous
  // lists as long as the current ones: the mean of the two lengths.
  scenarios::BrokenIceCone::Params p;
  auto sim = scenarios::BrokenIceCone::build<FloeConfig>(p);
  REQUIRE(sim.rebuild_count() == 1);
  const double pairs1 = double(sim.pair_count()), rows1 = double(sim.wall_row_count());
  for (int k = 0; k < 20000 && sim.rebuild_count() < 2; ++k) sim.step();
  REQUIRE(sim.rebuild_count() == 2);
  ModelCounts n{.elements = double(sim.size()),
                .pairs = 0.5 * (pairs1 + double(sim.pair_count())),
                .wall_rows = 0.5 * (rows1 + double(sim.wall_row_count())),
                .table_bytes = double(sim.table_bytes())};
  for (unsigned w = 0; w < sim.wall_count(); ++w) n.wall_triangles += double(sim.wall_triangles(w).size());
  REQUIRE(n.pairs > 0);
  REQUIRE(n.wall_rows > 0);
  const auto e = estimate_memory_of<SimulationColumnBytes<FloeSim>>(n, true);
  const double held = double(sim.device_bytes() + sim.table_bytes());
  INFO("floes ", n.elements, ", pairs ", n.pairs, ", wall rows ", n.wall_rows, ", triangles ", n.wall_triangles,
       ", table ", n.table_bytes, " B: estimate ", e.device_bytes, " B, held ", held, " B");
  // Within 1.5 %: measured 1.15 % (3680 B), of which the wall rows' force, moment, torque and
  // status columns, resized in place from 34 to 37 rows, doubled their capacity to 68 rows
  // (+2860 B), and the cone's 480 triangles have 843 entries in their grid (+1452 B); the K = 16
  // keyed history slots of every pair and wall row (1792 of the 1888 and 1892 B) are exact. A
  // missed history column would show (each is 10-18 % of these bytes); one of a few bytes a row
  // would not (a status column: 0.5 %).
  CHECK(held == doctest::Approx(e.device_bytes).epsilon(0.015));
  // A table row from the hexagonal prism of the mean Voronoi cell: the field's cut cells at the
  // edges have fewer sides, Lloyd's interior ones about 6; within 20 % of the built table.
  CHECK(scenarios::broken_ice::floe_table_bytes<FloeSim::Shape>(p) * n.elements ==
        doctest::Approx(n.table_bytes).epsilon(0.2));
}

TEST_CASE("memory: a floe field too large for the machine, or for the GPU, is refused before its diagram is drawn") {
  scenarios::ShipBrokenIce::Params p;  // 0.2 m floes; the 2.4 m model hull
  const auto hull = scenarios::ShipBrokenIce::hull_mesh(p);
  // 200 m x 200 m of 0.2 m floes: 1e6 floes, the field generator's most (FloeFieldParams::max_seeds),
  // at 7.8 kB each in the columns (337 B of element columns, 3 pairs of 1888 B, a 1.8 kB table
  // row): 7.79 GB, and 10.4 GB on a host backend with the build's copies. Fits 16 GB, not 4 GB.
  CHECK_NOTHROW(scenarios::broken_ice::check_field_memory<FloeSim>(p, 200, 200, hull, 16e9, std::nullopt));
  std::string what;
  try {
    scenarios::broken_ice::check_field_memory<FloeSim>(p, 200, 200, hull, 4e9, std::nullopt);
  } catch (const io::ParameterError& e) {
    what = e.what();
  }
  INFO(what);
  CHECK(what.find("the model needs about") == 0);
  CHECK(what.find("of host memory (a field of 200 m x 200 m holds about 1e+06 floes of floe_size 0.2 m)") !=
        std::string::npos);
  CHECK(what.find("make the field smaller or the floes larger (floe_size)") != std::string::npos);
  // The device columns against the GPU's free memory (a CUDA build passes cudaMemGetInfo's figure).
  what.clear();
  try {
    scenarios::broken_ice::check_field_memory<FloeSim>(p, 200, 200, hull, std::nullopt, 1e9);
  } catch (const io::ParameterError& e) {
    what = e.what();
  }
  CHECK(what.find("of device memory (a field of 200 m x 200 m") != std::string::npos);
  // The programs' own field: no refusal (its build above ran through the same check).
  CHECK_NOTHROW(scenarios::broken_ice::check_field_memory<FloeSim>(p, p.field_length, p.field_width, hull, 16e9, 16e9));
}
