// SPDX-License-Identifier: MIT
// Ship in broken ice (scenarios/ship_broken_ice.hpp): bad input refused before work, naming the
// parameter; a CI-sized transit feels exactly no load before its hull reaches the first floe
// (the time predicted from the geometry), is resisted on average once in the ice, and repeats
// bit for bit (on OpenMP as on Serial), also when cut by checkpoints and resumed.
#include "support/ci_ship.hpp"
#include "support/doctest_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "icedem/icedem.hpp"
#include "icedem/integrators/rigid_body_verlet.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/scenarios/ship_broken_ice.hpp"
#include "icedem/shapes/dilated_polyhedron.hpp"
#include "support/core_distance.hpp"

namespace {

using namespace icedem;
using V3 = math::Vec3<double>;
using Poly = shapes::DilatedPolyhedron<double>;
// The bundle of tests/physics/test_broken_ice.cpp and examples/broken_ice_cone.
template <class Backend>
using ConfigOn =
    Policies<Poly, contact::LinearSpringDashpot<double>, bonds::NoBond<double>, integrators::RigidBodyVerlet, Backend>;
using Config = ConfigOn<ICEDEM_TEST_BACKEND>;
using Ship = scenarios::ShipBrokenIce;

/// The CI case of the smoke test: 5 floes of 0.2 m in a 0.5 m x 0.4 m field, a hull 1 m long
/// with a 0.2 m beam and bow at 0.5 m/s; the default t_end takes the stem 0.3 bow lengths past
/// the far edge (1.185 s).
Ship::Params small(const std::string& dir) {
  Ship::Params p;
  p.field_length = 0.5;
  p.field_width = 0.4;
  test::ci_hull(p.hull);
  p.gap = 0.02;
  p.ramp_time = 0.05;
  p.output_dir = (std::filesystem::temp_directory_path() / dir).string();
  return p;
}

using test::slurp;

/// loads.csv of a run of p on Backend, as bytes (its folder removed after).
template <class Backend>
std::string loads_of(const Ship::Params& p) {
  std::filesystem::remove_all(p.output_dir);
  auto sim = Ship::build<ConfigOn<Backend>>(p);
  std::ostringstream log;
  Ship::run(sim, p, log);
  const auto out = slurp(std::filesystem::path(p.output_dir) / "loads.csv");
  std::filesystem::remove_all(p.output_dir);
  return out;
}

void refuses(const Ship::Params& p, const std::function<void(Ship::Params&)>& edit, const std::string& names) {
  Ship::Params q = p;
  edit(q);
  std::string what;
  try {
    (void)Ship::build<Config>(q);
  } catch (const io::ParameterError& e) {
    what = e.what();
  }
  INFO("message: " << what);
  CHECK(what.find(names) != std::string::npos);
}

}  // namespace

TEST_CASE("ship in broken ice: bad input is refused before any work, naming the parameter") {
  const Ship::Params p = small("icedem_ship_broken_refused");
  refuses(
      p, [](auto& q) { q.field_width = 0.15; }, "field_width");  // the 0.2 m beam does not fit
  refuses(
      p, [](auto& q) { q.field_length = 0.15; }, "field_length");  // shorter than the 0.21 m bow in the ice
  refuses(
      p, [](auto& q) { q.field_length = 0.22; }, "field_length");  // a window of 0.02 s: under 16 samples
  refuses(
      p, [](auto& q) { q.t_end = 0.3; }, "t_end");  // the window opens at 0.48 s
  refuses(
      p, [](auto& q) { q.speed = -1; }, "speed");
  refuses(
      p, [](auto& q) { q.concentration = 1.5; }, "concentration");
  refuses(
      p, [](auto& q) { q.floe_size = 1.0; }, "floe_size");  // round(0.5 x 0.4 / 1) = 0 floes
  // A 1.1 kg floe met at 0.5 m/s would sink 0.016 m into the hull, beyond r / 2 = 2.5 mm.
  refuses(
      p, [](auto& q) { q.contact_stiffness = 1e3; }, "contact_stiffness");
  refuses(
      p, [](auto& q) { q.ice_density = 1100; }, "ice_density");  // above the water's: it sinks
  refuses(
      p, [](auto& q) { q.hull.form.draft = 0.25; }, "hull.draft");  // below the 0.2 m deck
  refuses(
      p, [](auto& q) { q.sample_every = 5; }, "sample_every");
  refuses(
      p, [](auto& q) { q.hull.stl = "/nonexistent/hull.stl"; }, "hull.stl");
  refuses(
      p, [](auto& q) { q.checkpoint_every = -1; }, "checkpoint_every");
  refuses(
      p, [](auto& q) { q.wall_limit = -1; }, "wall_limit");
  refuses(
      p, [](auto& q) { q.resume = 2; }, "resume");
  refuses(
      p, [](auto& q) { q.resume = 1; }, "checkpoint.bin");  // none in the folder
  refuses(
      p, [](auto& q) { q.frame_every = -0.1; }, "frame_every");
  refuses(
      p, [](auto& q) { q.frame_every = 5; }, "frame_every");  // after t_end = 1.185 s
}

TEST_CASE(
    "ship in broken ice: no load before the hull reaches the first floe, resisted once in the ice, the same each "
    "run") {
  // Reference for the first load: the geometry. The floes start at rest at their level draft in
  // still water (their equilibrium: test_broken_ice.cpp) and the hull is a rigid mesh translated
  // by ship::travel(t). A floe meets a wall by its core's features (faces, edges, vertices against
  // the mesh's: DilatedPolyhedron::wall_contacts), so no force can arise before the distance
  // between some core and the translated mesh (test::core_mesh_distance, brute force over the
  // feature pairs) falls to r: the travel d at which that first happens is found by sphere
  // tracing (the distance to a mesh moved by d changes by at most d, so a step of distance - r
  // never passes the touch), and t_touch = ship::time_of_travel(d). Every sample before it must
  // be exactly 0 (no pair, no force). (With the vertex spheres of before, the touch came when a
  // core vertex reached the hull: d = 0.0650 m; the stem meets a floe's side face first now.)
  auto p = small("icedem_ship_broken_a");
  auto sim = Ship::build<Config>(p);
  auto hull = Ship::hull_mesh(p);
  const auto l = Ship::layout(p, hull);
  geometry::translate(hull, {l.midship, 0, 0});
  const auto set =
      scenarios::broken_ice::floes<Poly>(p, scenarios::broken_ice::field(p, p.field_length, p.field_width), 0.0);
  const double r = scenarios::broken_ice::dilation(p);
  double d_touch = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < sim.size(); ++i) {
    const auto core = set.table.view().core(set.floes[i].row.core);
    double d = 0;
    for (int it = 0; it < 10000 && d < d_touch; ++it) {
      const double gap = test::core_mesh_distance(core, sim.position(i), sim.orientation(i), hull, V3{d, 0, 0}) - r;
      if (gap < 1e-9) break;
      d += gap;
    }
    d_touch = std::min(d_touch, d);
  }
  const double t_touch = Ship::time_of_travel(p, d_touch);
  CAPTURE(d_touch);
  CAPTURE(t_touch);
  // The floes' front lies within a floe's clearance of the field's near edge, which the hull's
  // foremost point in the floes' slab reaches after the gap: the touch comes a little after.
  CHECK(d_touch >= p.gap);
  CHECK(d_touch < p.gap + p.floe_size);
  std::ostringstream log;
  const auto s = Ship::run(sim, p, log);
  const auto rows = io::read_csv_rows_until(std::filesystem::path(p.output_dir) / "loads.csv", 1e9);
  REQUIRE(rows.size() > 100);
  double first = -1;
  for (const auto& row : rows) {
    if (row[0] < t_touch) {
      // t, distance, Fx, Fy, Fz, Mx, My, Mz, resistance, kinetic_energy (scenarios::ship::load_columns)
      for (int c = 2; c <= 8; ++c) CHECK(row[c] == 0.0);
    } else if (first < 0 && (row[2] != 0 || row[3] != 0 || row[4] != 0)) {
      first = row[0];
    }
  }
  CAPTURE(first);
  CHECK(s.first_contact == first);
  CHECK(first >= t_touch);
  // Measured: d_touch = 0.0378 m, t_touch = 0.10059 s, the first load at the next sample,
  // 0.10193 s (sample_every = 2 ms).
  CHECK(first <= t_touch + 2 * p.sample_every);
  // Resisted once in the ice. Reference: momentum. The floes start at rest and take momentum in
  // +x only from the hull (still water only drags them back toward rest), so over the steady
  // window the hull pushes them forward and the ice pushes the hull back: mean -Fx > 0. The
  // bow's faces above the forefoot face forward and down (30 deg stem), so the floes they meet
  // are pushed down and push the hull up: mean Fz > 0.
  CAPTURE(s.resistance.mean);
  CAPTURE(s.mean_fz);
  CHECK(s.steady_samples >= Ship::min_window_samples);
  CHECK(s.resistance.mean > 0);
  CHECK(s.mean_fz > 0);
  CHECK(s.floes == 5);
  // The floes' mass over the field: rho_i h C less the rounded edges of the dilated floes
  // (Steiner: r of 5 cm ice, a few per mille).
  CHECK(s.mass_per_area == doctest::Approx(p.ice_density * p.thickness * p.concentration).epsilon(0.02));
  // Bit for bit: a run cut 20 samples into the steady window twice, and the full run's first rows.
  const auto full = slurp(std::filesystem::path(p.output_dir) / "loads.csv");
  std::filesystem::remove_all(p.output_dir);
  auto q = small("icedem_ship_broken_b");
  q.t_end = Ship::window_times(q, l).first + 20 * q.sample_every;
  const auto a = loads_of<ICEDEM_TEST_BACKEND>(q);
  CHECK(a.size() > 10000);
  CHECK(a == loads_of<ICEDEM_TEST_BACKEND>(q));
  CHECK(full.compare(0, a.size(), a) == 0);
#if defined(ICEDEM_HAVE_OMP)
  // And OpenMP equals Serial: each pair's points summed in emission order, no atomics.
  CHECK(loads_of<backends::Omp>(q) == loads_of<backends::Serial>(q));
#endif
}

TEST_CASE("ship in broken ice (polyhedron floes): a run cut by checkpoints and resumed writes the uncut run's loads") {
  // Reference: the uncut run's loads.csv, byte for byte (the broken-ice issue's determinism line
  // "resumed = uncut run"). The CI case to 0.65 s (into the steady window, floes on the bow), in
  // three parts: to 0.52 s (the shortest t_end the check allows: 16 samples of the window, which
  // opens at 0.484 s) with checkpoints every 0.2 s; resumed with a wall limit that stops it at
  // its first sample (a checkpoint, then a clean stop); resumed to the end.
  auto p = small("icedem_ship_broken_uncut");
  p.t_end = 0.65;
  const auto uncut = loads_of<ICEDEM_TEST_BACKEND>(p);
  auto cut = small("icedem_ship_broken_cut");
  std::filesystem::remove_all(cut.output_dir);
  cut.t_end = 0.52;
  cut.checkpoint_every = 0.2;
  const std::filesystem::path dir = cut.output_dir;
  std::ostringstream log;
  {
    auto sim = Ship::build<Config>(cut);
    const auto s = Ship::run(sim, cut, log);
    CHECK(s.stopped_at == 0);
  }
  REQUIRE(std::filesystem::exists(dir / "checkpoint.bin"));
  auto rest = cut;
  rest.resume = 1;
  rest.t_end = p.t_end;
  rest.checkpoint_every = 0;
  // What the run simulates may not change on resume: refused naming the key, the folder as it was.
  const auto before = slurp(dir / "loads.csv");
  for (const auto& [edit, key] : std::vector<std::pair<std::function<void(Ship::Params&)>, std::string>>{
           {[](auto& q) { q.speed = 0.6; }, "speed"},
           {[](auto& q) { q.contact_stiffness = 2e5; }, "contact_stiffness"},
           {[](auto& q) { q.sample_every = 0.001; }, "sample_every"}}) {
    auto other = rest;
    edit(other);
    std::string what;
    try {
      auto sim = Ship::build<Config>(other);
      Ship::run(sim, other, log);
    } catch (const io::ParameterError& e) {
      what = e.what();
    }
    INFO("message: " << what);
    CHECK(what.find(key) != std::string::npos);
    CHECK(what.find("resume = 1") != std::string::npos);
  }
  CHECK(slurp(dir / "loads.csv") == before);
  {
    auto part = rest;
    part.wall_limit = 1e-9;  // s: out of time at the first sample
    auto sim = Ship::build<Config>(part);
    const auto s = Ship::run(sim, part, log);
    CAPTURE(s.stopped_at);
    CHECK(s.stopped_at > cut.t_end);
    CHECK(s.stopped_at < cut.t_end + 2 * p.sample_every);
  }
  {
    auto sim = Ship::build<Config>(rest);
    const auto s = Ship::run(sim, rest, log);
    CHECK(s.stopped_at == 0);
    CHECK(double(sim.time()) == doctest::Approx(p.t_end).epsilon(1e-3));
  }
  const auto resumed = slurp(dir / "loads.csv");
  CHECK(uncut.size() > 10000);
  CHECK(resumed.size() == uncut.size());
  CHECK(resumed == uncut);
  std::filesystem::remove_all(dir);
}
