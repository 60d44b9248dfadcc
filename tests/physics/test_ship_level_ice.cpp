// SPDX-License-Identifier: MIT
// Ship in level ice: bad input refused before work; the hull's layout against the ice exact; a
// CI-sized transit meets no ice before the gap is closed, breaks the ice at the bow, is resisted
// in the steady window and freed after the exit; the records repeat bit for bit, on OpenMP as on
// Serial, and a resumed run writes those of the uncut one.
#include "support/ci_ship.hpp"
#include "support/doctest_config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "icedem/icedem.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/scenarios/ship_level_ice.hpp"

namespace {

using namespace icedem;
template <class Backend>
using ConfigOn = Policies<shapes::Sphere<double>, contact::HertzMindlin<double>, bonds::ParallelBond<double>,
                          integrators::VelocityVerlet, Backend>;
using Config = ConfigOn<ICEDEM_TEST_BACKEND>;
using Ship = scenarios::ShipLevelIce;

/// A CI-sized transit: three layers of model ice 0.11 m thick in a 0.4 m x 0.45 m field, a
/// hull 1 m long with a 0.2 m bow at 0.5 m/s; the default t_end takes the stem 0.3 bow lengths
/// past the far edge (0.98 s).
Ship::Params small(const std::string& dir) {
  Ship::Params p;
  p.thickness = 0.11;
  p.field_length = 0.4;
  p.field_width = 0.45;
  test::ci_hull(p.hull);
  p.gap = 0.02;
  p.ramp_time = 0.05;
  p.output_dir = (std::filesystem::temp_directory_path() / dir).string();
  return p;
}

using test::slurp;

template <class C>
Ship::Summary run_case(const Ship::Params& p) {
  std::filesystem::remove_all(p.output_dir);
  auto sim = Ship::build<C>(p);
  std::ostringstream log;
  return Ship::run(sim, p, log);
}

template <class F>
void refuses(const Ship::Params& p, F&& edit, const std::string& names) {
  Ship::Params q = p;
  edit(q);
  std::string what;
  try {
    (void)Ship::build<Config>(q);
  } catch (const std::exception& e) {
    what = e.what();
  }
  INFO("message: " << what);
  CHECK(what.find(names) != std::string::npos);
}

}  // namespace

TEST_CASE("ship in level ice: bad input is refused with the parameter's name and range") {
  const Ship::Params p = small("icedem_ship_refused");
  refuses(
      p, [](auto& q) { q.hull.form.draft = 0.25; }, "hull.draft");
  refuses(
      p, [](auto& q) { q.hull.form.stem_angle = 95; }, "hull.stem_angle");
  refuses(
      p, [](auto& q) { q.hull.form.stem_angle = 90; }, "hull.stem_angle");  // Lindqvist divides by tan
  refuses(
      p, [](auto& q) { q.structure_friction = 2; }, "structure_friction");  // above Lindqvist's cos(psi) / sin(phi)
  refuses(
      p, [](auto& q) { q.hull.form.entrance_angle = 10; }, "hull.entrance_angle");
  refuses(
      p, [](auto& q) { q.field_width = 0.3; }, "field_width");
  // Room for the beam and both held bands (0.36 m) but not for a free strip one sphere across
  // beside the hull (0.44 m): the vice that squeezed spheres to 0.5 r in the study's smoke case.
  refuses(
      p, [](auto& q) { q.field_width = 0.43; }, "field_width");
  refuses(
      p, [](auto& q) { q.field_length = 0.15; }, "field_length");
  refuses(
      p, [](auto& q) { q.t_end = 0.05; }, "t_end");  // 12.5 mm of travel, the gap is 20 mm
  refuses(
      p, [](auto& q) { q.thickness = 0.09; }, "thickness");
  refuses(
      p, [](auto& q) { q.sample_every = 5; },
      "sample_every = 5 s gives no record before t_end = ");  // t_end = 0: its end
  refuses(
      p, [](auto& q) { q.dt = 1e-13; }, "dt = 1e-13 s needs");
  refuses(
      p, [](auto& q) { q.edge_hold = 4; }, "edge_hold");
  refuses(
      p, [](auto& q) { q.speed = -1; }, "speed");
  refuses(
      p, [](auto& q) { q.sponge_width = 0.2; }, "sponge_width");
  refuses(
      p, [](auto& q) { q.resume = 1; }, "checkpoint.bin");
  // An open mesh (one triangle of a tetrahedron missing) as hull.stl.
  const auto stl = std::filesystem::temp_directory_path() / "icedem_ship_open.stl";
  {
    std::ofstream os(stl);
    os << "solid open\n";
    const double v[4][3] = {{0, 0, -1}, {1, 0, -1}, {0, 1, -1}, {0, 0, 1}};
    const int f[3][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}};
    for (const auto& t : f) {
      os << "facet normal 0 0 0\nouter loop\n";
      for (int c = 0; c < 3; ++c) os << "vertex " << v[t[c]][0] << ' ' << v[t[c]][1] << ' ' << v[t[c]][2] << '\n';
      os << "endloop\nendfacet\n";
    }
    os << "endsolid open\n";
  }
  refuses(
      p, [&](auto& q) { q.hull.stl = stl.string(); }, "hull.stl");
  std::filesystem::remove(stl);
}

TEST_CASE("ship in level ice: the hull starts gap before the ice edge and the steady window spans the field") {
  Ship::Params p = small("icedem_ship_layout");
  const auto hull = Ship::hull_mesh(p);
  const double draft = p.ice_density / p.water_density * p.thickness, top = p.thickness - draft;
  // The stem line rises at stem_angle from z = 0 at x = L/2 (geometry::ship_hull): within the
  // ice the foremost point is the stem at the ice's top face.
  const double cot = 1 / std::tan(p.hull.form.stem_angle * math::pi<double> / 180);
  CHECK(Ship::foremost_x(hull, -draft, top) == doctest::Approx(0.5 * p.hull.form.length + top * cot).epsilon(1e-12));
  CHECK(Ship::foremost_x(hull, 0, 0) == doctest::Approx(0.5 * p.hull.form.length).epsilon(1e-12));
  const auto l = Ship::layout(p, hull);
  CHECK(l.midship + Ship::foremost_x(hull, -draft, top) == doctest::Approx(-p.gap).epsilon(1e-12));
  CHECK(l.steady_from == doctest::Approx(p.gap + p.hull.form.bow_length + top * cot).epsilon(1e-12));
  CHECK(l.steady_to == doctest::Approx(p.gap + p.field_length).epsilon(1e-12));
  // The travel of the ramped motion and its inverse: d = v t^2 / (2 t_r) on the ramp, v (t - t_r / 2) after.
  for (double t : {0.01, 0.03, 0.05, 0.2, 0.98}) {
    const double d = Ship::travel(p, t);
    CHECK(d == doctest::Approx(t < p.ramp_time ? p.speed * t * t / (2 * p.ramp_time) : p.speed * (t - p.ramp_time / 2))
                   .epsilon(1e-12));
    CHECK(Ship::time_of_travel(p, d) == doctest::Approx(t).epsilon(1e-12));
  }
}

TEST_CASE("ship in level ice: a CI transit breaks the ice at the bow, is resisted while in it and freed after it") {
  const Ship::Params p = small("icedem_ship_transit");
  const auto s = run_case<Config>(p);
  const auto rows = io::read_csv_rows_until(std::filesystem::path(p.output_dir) / "resistance.csv", 1e9);
  REQUIRE(rows.size() > 100);
  // No ice touches the hull before it has closed the gap: the load is exactly zero.
  std::size_t before = 0;
  for (const auto& r : rows)
    if (r[1] < p.gap) {
      ++before;
      CHECK(r[2] == 0.0);
      CHECK(r[3] == 0.0);
      CHECK(r[4] == 0.0);
    }
  CHECK(before > 10);
  // Bonds break, at the bow: every tensile or shear break lies within the bow's reach of the
  // hull's foremost point at its time (behind it by at most the bow in the ice and the ice
  // thickness, ahead of it by at most Lc of the ice), none along the parallel midbody.
  const auto hull = Ship::hull_mesh(p);
  const auto l = Ship::layout(p, hull);
  const auto breaks = io::read_csv_rows_until(std::filesystem::path(p.output_dir) / "breaks.csv", 1e9);
  REQUIRE(s.broken > 20);
  CHECK(breaks.size() == s.broken);
  std::size_t at_bow = 0;
  for (const auto& b : breaks) {
    const double fore = -p.gap + Ship::travel(p, b[0]);
    at_bow += b[1] >= fore - l.bow_in_ice - p.thickness && b[1] <= fore + s.lc;
  }
  CHECK(double(at_bow) >= 0.9 * double(breaks.size()));
  // Resisted in the steady window, and about free once the bow has left the field (the
  // acceptance of the default run: below half the steady mean).
  CHECK(s.steady_samples >= 16);
  CHECK(s.resistance.mean > 0);
  REQUIRE(std::isfinite(s.after_exit_mean));
  CHECK(s.after_exit_mean < 0.5 * s.resistance.mean);
  // The design formulas are evaluated for the run's hull and ice.
  CHECK(s.lindqvist == doctest::Approx(Ship::lindqvist(p).total).epsilon(1e-15));
  CHECK(s.riska > 0);
}

TEST_CASE("ship in level ice: the records repeat bit for bit, and OpenMP writes those of Serial") {
  Ship::Params p = small("icedem_ship_repeat_a");
  p.t_end = 0.35;  // into the bow's breaking
  const auto dir_a = std::filesystem::path(p.output_dir);
  const auto a = run_case<Config>(p);
  REQUIRE(a.broken > 0);
  Ship::Params q = p;
  q.output_dir = (std::filesystem::temp_directory_path() / "icedem_ship_repeat_b").string();
  run_case<Config>(q);
  CHECK(slurp(dir_a / "resistance.csv") == slurp(std::filesystem::path(q.output_dir) / "resistance.csv"));
  CHECK(slurp(dir_a / "breaks.csv") == slurp(std::filesystem::path(q.output_dir) / "breaks.csv"));
  if constexpr (!std::is_same_v<Config, ConfigOn<backends::Serial>>) {
    Ship::Params r = p;
    r.output_dir = (std::filesystem::temp_directory_path() / "icedem_ship_repeat_serial").string();
    run_case<ConfigOn<backends::Serial>>(r);
    CHECK(slurp(dir_a / "resistance.csv") == slurp(std::filesystem::path(r.output_dir) / "resistance.csv"));
    CHECK(slurp(dir_a / "breaks.csv") == slurp(std::filesystem::path(r.output_dir) / "breaks.csv"));
  }
}

TEST_CASE("ship in level ice: a run stopped at a checkpoint and resumed writes the records of the uncut run") {
  Ship::Params p = small("icedem_ship_uncut");
  p.t_end = 0.35;
  run_case<Config>(p);
  Ship::Params cut = p;
  cut.output_dir = (std::filesystem::temp_directory_path() / "icedem_ship_cut").string();
  cut.t_end = 0.25;  // the first part, ending at a checkpoint (after contact: breaks in both parts)
  cut.checkpoint_every = 0.05;
  run_case<Config>(cut);
  const auto dir = std::filesystem::path(cut.output_dir);
  REQUIRE(std::filesystem::exists(dir / "checkpoint.bin"));
  Ship::Params rest = cut;
  rest.t_end = p.t_end;
  rest.resume = 1;
  {
    Ship::Params other = rest;
    other.speed = 0.6;  // what the run simulates may not change on resume
    std::string what;
    try {
      auto sim = Ship::build<Config>(other);
      std::ostringstream log;
      Ship::run(sim, other, log);
    } catch (const io::ParameterError& e) {
      what = e.what();
    }
    CHECK(what.find("speed") != std::string::npos);
  }
  auto sim = Ship::build<Config>(rest);
  std::ostringstream log;
  Ship::run(sim, rest, log);
  const auto uncut = std::filesystem::path(p.output_dir);
  CHECK(slurp(dir / "resistance.csv") == slurp(uncut / "resistance.csv"));
  CHECK(slurp(dir / "breaks.csv") == slurp(uncut / "breaks.csv"));
}
