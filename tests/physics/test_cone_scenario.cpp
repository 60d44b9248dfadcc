// SPDX-License-Identifier: MIT
// Level ice on a cone: bad input refused before work; a small run breaks ice, loads the cone
// in the drift direction and repeats bit for bit.
#include "support/doctest_config.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "icedem/icedem.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"

namespace {

using namespace icedem;
using Config = Policies<shapes::Sphere<double>, contact::HertzMindlin<double>, bonds::ParallelBond<double>,
                        integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;
using Cone = scenarios::LevelIceCone;

/// A CI-sized case: 0.5 m x 0.4 m model-ice sheet, four HCP layers, 0.2 m cone, 0.15 s.
Cone::Params small(const std::string& dir) {
  Cone::Params p;
  p.sheet_length = 0.5;
  p.sheet_width = 0.4;
  p.diameter = 0.2;
  p.neck_diameter = 0.1;
  p.gap = 0.005;
  p.t_end = 0.15;
  p.ramp_time = 0.05;  // a short start-up ramp: contact at 0.032 s, at speed from 0.05 s
  p.frame_every = 0;
  p.output_dir = (std::filesystem::temp_directory_path() / dir).string();
  return p;
}

std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("cone scenario: bad input is refused with the parameter's name and range") {
  auto p = small("icedem_cone_bad");
  p.thickness = -0.1;
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("thickness"), io::ParameterError);
  p = small("icedem_cone_bad");
  p.cone_angle = 95;
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("(0, 90) deg"), io::ParameterError);
  p = small("icedem_cone_bad");
  p.gap = 1.0;  // drift 0.5 m/s x 0.15 s = 0.075 m never closes a 1 m gap
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("does not reach the structure"), io::ParameterError);
  p = small("icedem_cone_bad");
  p.neck_diameter = 0.3;
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("neck_diameter"), io::ParameterError);
}

TEST_CASE("cone scenario: a feed, bands and a sink that cannot work are refused with the parameter and its range") {
  auto p = small("icedem_cone_bad_feed");
  p.feed_length = 0.05;  // the ice drifts 0.0625 m by t_end = 0.15 s
  p.drive = 0;
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("feed_length"), io::ParameterError);
  p = small("icedem_cone_bad_feed");
  p.feed_length = 0.3;
  p.drive = 1;  // rows free to heave: a reservoir has none
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("drive = 1 with feed_length"), io::ParameterError);
  p = small("icedem_cone_bad_sponge");
  p.sponge_width = 0.2;  // both side bands would cover the 0.4 m wide sheet
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("sponge_width"), io::ParameterError);
  p = small("icedem_cone_bad_sink");
  p.sink_distance = 0.05;  // inside the cone's waterline radius 0.1 m
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("sink_distance"), io::ParameterError);
}

TEST_CASE("cone scenario: run times with no record, no frame, too many steps or a far too small dt are refused") {
  auto p = small("icedem_cone_bad_times");
  p.sample_every = 0.15;  // = t_end: no record before the end
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p),
                       doctest::Contains("sample_every = 0.15 s gives no record before t_end = 0.15 s; allowed range "
                                         "(0, 0.15) s"),
                       io::ParameterError);
  p = small("icedem_cone_bad_times");
  p.frame_every = 0.2;
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("frame_every = 0.2 s gives no frame after the first"),
                       io::ParameterError);
  p = small("icedem_cone_bad_times");
  p.checkpoint_every = 1.0;  // above t_end: no checkpoint, as with 0; allowed
  CHECK_NOTHROW(Cone::check(p));
  p = small("icedem_cone_bad_times");
  p.dt = 1e-12;  // 1.5e11 steps to t_end = 0.15 s
  CHECK_THROWS_WITH_AS(Cone::build<Config>(p), doctest::Contains("dt = 1e-12 s needs 1.5e+11 steps"),
                       io::ParameterError);
  // Within the step count but below min_dt_fraction of the critical step: refused once the
  // critical step is known, before the first step, with that step in the message.
  p = small("icedem_cone_bad_times");
  p.dt = 1e-9;
  try {
    (void)Cone::build<Config>(p);
    FAIL("build accepted dt = 1e-9 s");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("time step dt = 1e-09 s is far below the critical time step") != std::string::npos);
    CHECK(what.find("allowed range [") != std::string::npos);
  }
}

TEST_CASE("cone scenario: a fed sheet takes its reservoir's ice into the domain as it drifts") {
  // drive = 0: the rigid reservoir, bonded to the domain, drives it; drive = 2: the viscous face
  // in front of the feed line drives it, the reservoir following the band.
  for (const int drive : {0, 2}) {
    CAPTURE(drive);
    auto p = small("icedem_cone_fed" + std::to_string(drive));
    p.feed_length = 0.3;
    p.drive = drive;
    p.sink_distance = 0.2;
    p.sponge_width = 0.05;
    std::filesystem::remove_all(p.output_dir);
    auto sim = Cone::build<Config>(p);
    const Index live0 = sim.live_count();
    CHECK(live0 < sim.size());  // the reservoir lies behind the feed line, dormant
    std::ostringstream log;
    const auto s = Cone::run(sim, p, log);
    // The ice drifted 0.0625 m: about 0.0625 / 0.3 of the reservoir's elements crossed the feed
    // line (a few left past the sink).
    const double reservoir = double(sim.size() - live0);
    const double fed = double(sim.live_count()) - double(live0);
    MESSAGE(live0 << " live of " << sim.size() << " at the start; " << fed << " fed in");
    CHECK(fed > 0.5 * reservoir * 0.0625 / 0.3);
    CHECK(fed < 1.5 * reservoir * 0.0625 / 0.3);
    CHECK(s.broken > 0);
    CHECK(s.fx.mean > 0);
    // The reservoir moves at the drift speed (rigid) or with the band, which lags the far field
    // by the push over the face's impedance, P / (rho_i c_p h W): a few per cent here.
    Index rear = 0;  // the reservoir's rear-most element, still dormant
    for (Index i = 0; i < sim.size(); ++i)
      if (sim.position(i).x < sim.position(rear).x) rear = i;
    const double v_res = sim.velocity(rear).x;
    if (drive == 0) CHECK(v_res == p.drift_speed);
    if (drive == 2) CHECK(v_res == doctest::Approx(p.drift_speed).epsilon(0.1));
  }
}

TEST_CASE("cone scenario: a small run breaks bonds, pushes the cone along the drift, and repeats bit for bit") {
  std::string first;
  for (int run = 0; run < 2; ++run) {
    const auto p = small("icedem_cone_run" + std::to_string(run));
    std::filesystem::remove_all(p.output_dir);
    auto sim = Cone::build<Config>(p);
    std::ostringstream log;
    const auto s = Cone::run(sim, p, log);
    // The ice drifts in -x: it pushes the cone in -x and rides up its face, pressing it down.
    CHECK(s.broken > 0);
    CHECK(s.fx.mean > 0);
    CHECK(s.fx.max > s.fx.mean);
    const std::string loads = slurp(std::filesystem::path(p.output_dir) / "loads.csv");
    CHECK(loads.size() > 1000);
    if (run == 0)
      first = loads;
    else
      CHECK(loads == first);  // determinism (DESIGN.md sec. 5): same input, same bits
  }
}

TEST_CASE("cone scenario: a run stopped by wall_limit and resumed writes the records of the uncut run") {
  const auto whole_p = small("icedem_cone_whole");
  std::filesystem::remove_all(whole_p.output_dir);
  auto whole = Cone::build<Config>(whole_p);
  std::ostringstream log;
  const auto ref = Cone::run(whole, whole_p, log);
  const auto ref_dir = std::filesystem::path(whole_p.output_dir);

  // Part one stops at its first sample (a wall limit no step can meet), part two ends at
  // t = 0.1 s with a checkpoint every 0.02 s, part three raises t_end to the uncut run's.
  auto p = small("icedem_cone_parts");
  std::filesystem::remove_all(p.output_dir);
  p.wall_limit = 1e-9;
  {
    auto sim = Cone::build<Config>(p);
    const auto s = Cone::run(sim, p, log);
    CHECK(s.stopped_at > 0);
    CHECK(s.stopped_at < 0.01);
    CHECK(Cone::verdict(s) == 0);  // a part is not judged
  }
  p.wall_limit = 0;
  p.resume = 1;
  p.t_end = 0.1;
  p.checkpoint_every = 0.02;
  {
    // A run killed between two flushes can leave half a row behind: it is dropped.
    std::ofstream(std::filesystem::path(p.output_dir) / "loads.csv", std::ios::app) << "0.0421,-12.5,3";
    // What the simulation's fingerprint cannot see, the scenario's parameters must match.
    auto faster = p;
    faster.drift_speed = 0.6;
    auto sim = Cone::build<Config>(faster);
    CHECK_THROWS_WITH_AS(Cone::run(sim, faster, log), doctest::Contains("drift_speed (0.5 -> 0.6)"),
                         io::ParameterError);
  }
  {
    auto sim = Cone::build<Config>(p);
    const auto s = Cone::run(sim, p, log);
    CHECK(s.stopped_at == 0);
  }
  {
    auto short_p = p;
    short_p.t_end = 0.05;  // before the checkpoint at 0.1 s
    auto sim = Cone::build<Config>(short_p);
    CHECK_THROWS_WITH_AS(Cone::run(sim, short_p, log), doctest::Contains("the checkpoint is at t ="),
                         io::ParameterError);
  }
  p.t_end = whole_p.t_end;
  p.checkpoint_every = 0;
  auto sim = Cone::build<Config>(p);
  const auto s = Cone::run(sim, p, log);
  const auto dir = std::filesystem::path(p.output_dir);
  CHECK(slurp(dir / "loads.csv") == slurp(ref_dir / "loads.csv"));
  CHECK(slurp(dir / "breaks.csv") == slurp(ref_dir / "breaks.csv"));
  CHECK(s.fx.mean == ref.fx.mean);
  CHECK(s.fx.peak_mean == ref.fx.peak_mean);
  CHECK(s.tensile_breaks == ref.tensile_breaks);
  CHECK(s.broken == ref.broken);
  CHECK(s.simulated_s < 0.9 * whole_p.t_end);  // the last part ran only from t = 0.1 s

  // Resuming where no checkpoint exists, or with frames, is refused before anything is written.
  auto none = small("icedem_cone_no_checkpoint");
  std::filesystem::remove_all(none.output_dir);
  none.resume = 1;
  auto fresh = Cone::build<Config>(none);
  CHECK_THROWS_WITH_AS(Cone::run(fresh, none, log), doctest::Contains("checkpoint.bin does not exist"),
                       io::ParameterError);
  CHECK(!std::filesystem::exists(none.output_dir));
  none.frame_every = 0.05;
  CHECK_THROWS_WITH_AS(Cone::build<Config>(none), doctest::Contains("frame_every = 0 when resuming"),
                       io::ParameterError);
}

TEST_CASE("cone scenario: a fed sheet with a viscous rear resumes bit for bit") {
  // The fed rear's state between steps (released elements, bonds formed at release, a loose
  // piece's contact with the reservoir, whose looseness is found anew before each bond pass)
  // lives in the checkpoint: a run cut at t = 0.06 s and resumed writes the uncut run's records.
  auto whole_p = small("icedem_cone_fed_whole");
  whole_p.feed_length = 0.3;
  whole_p.drive = 2;
  whole_p.sink_distance = 0.2;
  std::filesystem::remove_all(whole_p.output_dir);
  std::ostringstream log;
  auto whole = Cone::build<Config>(whole_p);
  const auto ref = Cone::run(whole, whole_p, log);
  auto p = whole_p;
  p.output_dir = (std::filesystem::temp_directory_path() / "icedem_cone_fed_parts").string();
  std::filesystem::remove_all(p.output_dir);
  p.t_end = 0.06;
  p.checkpoint_every = 0.06;
  {
    auto sim = Cone::build<Config>(p);
    Cone::run(sim, p, log);
  }
  p.t_end = whole_p.t_end;
  p.checkpoint_every = 0;
  p.resume = 1;
  auto sim = Cone::build<Config>(p);
  const auto s = Cone::run(sim, p, log);
  const auto dir = std::filesystem::path(p.output_dir), ref_dir = std::filesystem::path(whole_p.output_dir);
  CHECK(slurp(dir / "loads.csv") == slurp(ref_dir / "loads.csv"));
  CHECK(slurp(dir / "breaks.csv") == slurp(ref_dir / "breaks.csv"));
  CHECK(s.broken == ref.broken);
  CHECK(sim.live_count() == whole.live_count());
}

TEST_CASE("Cone: a break at the rear boundary does not shorten the intact ice, one ahead of it does") {
  // The rear boundary is the feed line of a fed sheet (fixed in the world) and the front of the
  // driven rows otherwise (moving with the drift): break_frame, the break log's frame.
  Cone::Params fed = small("icedem_cone_intact_rule");
  fed.feed_length = 0.3;
  const auto l = Cone::layout(fed);
  const auto f = Cone::break_frame(fed);
  CHECK(f.rear(0.0) == doctest::Approx(l.feed).scale(0));
  CHECK(f.rear(0.1) == doctest::Approx(l.feed).scale(0));
  CHECK_FALSE(Cone::shortens_intact_ice(f, 0.1, l.feed));
  CHECK_FALSE(Cone::shortens_intact_ice(f, 0.1, l.feed + 0.5 * f.boundary_margin));
  CHECK(Cone::shortens_intact_ice(f, 0.1, l.feed + 2 * f.boundary_margin));
  Cone::Params driven = small("icedem_cone_intact_rule_driven");
  const auto g = Cone::break_frame(driven);
  const double t = 0.1, rear = g.rear(t);
  CHECK(rear > Cone::layout(driven).feed);  // the driven rows have moved on with the ice
  CHECK_FALSE(Cone::shortens_intact_ice(g, t, rear));
  CHECK(Cone::shortens_intact_ice(g, t, rear + 2 * g.boundary_margin));
}
