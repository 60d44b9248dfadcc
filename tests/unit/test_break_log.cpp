// SPDX-License-Identifier: MIT
// Break-log analysis on a synthetic log: cracks, their length, direction, distance and reach,
// and the breaking length of each load event.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "icedem/analysis/break_log.hpp"

namespace {

using icedem::analysis::BreakRecord;
constexpr double pi = 3.14159265358979323846;

/// Ice drifting in +x at 0.5 m/s against a cone of waterline radius 0.25 m in a 1.4 m wide domain
/// whose rear is 3.2 m behind the cone axis. Three cracks and some noise:
///  A: radial, along -x from the cone, 20 breaks 0.02 m apart, at t = 1.0005-1.0195 s;
///  B: circumferential, 0.6 m from the cone, 41 breaks from -40 to 40 deg, at t = 2 s;
///  C: across the sheet at x = -3 m, from y = 0.2 m to the side wall, at t = 3 s;
///  a shear break beside A (not a crack) and a tensile break where A was, but 0.5 s later.
std::vector<BreakRecord> synthetic_log() {
  std::vector<BreakRecord> log;
  for (int k = 0; k < 20; ++k) log.push_back({1.0005 + 0.001 * k, -(0.25 + 0.02 * k), 0.0, -0.05, 1});
  for (int k = 0; k <= 40; ++k) {
    const double a = (-40.0 + 2.0 * k) * pi / 180, rho = 0.25 + 0.6;
    log.push_back({2.0, -rho * std::cos(a), rho * std::sin(a), -0.05, 1});
  }
  for (int k = 0; k <= 14; ++k) log.push_back({3.0, -3.0, 0.2 + 0.035 * k, -0.05, 1});
  log.push_back({1.005, -0.3, 0.01, -0.05, 2});
  log.push_back({1.5, -0.35 + 0.25, 0.0, -0.05, 1});  // A's ice has drifted 0.25 m by then
  return log;
}

icedem::analysis::BreakLogFrame frame() {
  icedem::analysis::BreakLogFrame f;
  f.drift = [](double t) { return 0.5 * t; };
  f.link_distance = 0.05;
  f.link_time = 0.05;
  f.structure_radius = 0.25;
  f.half_width = 0.7;
  f.rear = [](double t) { return -3.2 + 0.0 * t; };
  f.boundary_margin = 0.02;
  return f;
}

}  // namespace

TEST_CASE(
    "break log: tensile breaks linked in the drifting ice form cracks with their length, direction and distance") {
  const auto cracks = icedem::analysis::crack_clusters(synthetic_log(), frame());
  REQUIRE(cracks.size() == 4);  // A, the late break, B, C
  const auto& a = cracks[0];
  CHECK(a.breaks == 20);
  // Points 0.02 m apart in the world drift 0.0005 m per break: 19 x 0.0205 m in the ice, plus
  // one link distance.
  CHECK(a.length == doctest::Approx(19 * 0.0205 + 0.05).epsilon(1e-9).scale(0));
  CHECK((a.direction < 1e-9 || a.direction > 180 - 1e-9));
  CHECK(a.distance_min == doctest::Approx(0.0));
  CHECK(a.distance_median == doctest::Approx(0.19).scale(0));
  CHECK(!a.reaches_boundary);
  CHECK(cracks[1].breaks == 1);  // the same ice, 0.5 s later: another crack
  const auto& b = cracks[2];
  CHECK(b.breaks == 41);
  CHECK(b.direction == doctest::Approx(90.0).epsilon(1e-6).scale(0));
  // Chord of the arc along y, 2 x 0.85 sin 40 deg, plus one link distance.
  CHECK(b.length == doctest::Approx(2 * 0.85 * std::sin(40 * pi / 180) + 0.05).epsilon(1e-9).scale(0));
  CHECK(b.distance_median == doctest::Approx(0.6).epsilon(1e-9).scale(0));
  CHECK(!b.reaches_boundary);
  const auto& c = cracks[3];
  CHECK(c.breaks == 15);
  CHECK(c.reaches_boundary);  // its last break lies at y = 0.69 m, within 0.02 m of the side
  CHECK(c.direction == doctest::Approx(90.0).epsilon(1e-6).scale(0));
}

TEST_CASE("break log: each load event's breaking length is the far end of its own tensile breaks") {
  // Load: triangles of 100 N at t = 1 s, 150 N at 2 s and 120 N at 3 s, 20 ms wide, on zero,
  // sampled at 1 ms: mean 3.7 N s / 3.001 s = 1.23 N, so each excursion ends 10 ms after its peak
  // (the sample at +10 ms is 0; at +9 ms, 10 N or more).
  std::vector<double> t, f;
  for (int k = 0; k <= 3100; ++k) {
    const double tk = 0.001 * k;
    t.push_back(tk);
    auto tri = [&](double at, double h) { return h * std::max(0.0, 1 - std::abs(tk - at) / 0.01); };
    f.push_back(tri(1.0, 100) + tri(2.0, 150) + tri(3.0, 120));
  }
  const auto events = icedem::analysis::load_events(t, f, synthetic_log(), frame(), 1.0);
  REQUIRE(events.size() == 3);
  CHECK(events[0].t_peak == doctest::Approx(1.0).scale(0));
  CHECK(events[0].t_end == doctest::Approx(1.01).scale(0));
  // A's breaks up to 1.0095 s (k = 0-9, 0.02 k m from the waterline circle; the shear break
  // and the tensile break 0.5 s later are not the event's): 0.9 quantile at 8.1 of 9, 0.162 m.
  CHECK(events[0].breaks == 10);
  CHECK(events[0].breaking_length == doctest::Approx(0.162).epsilon(1e-9).scale(0));
  // B: 41 breaks 0.6 m from the waterline circle.
  CHECK(events[1].peak == doctest::Approx(150.0).scale(0));
  CHECK(events[1].breaks == 41);
  CHECK(events[1].breaking_length == doctest::Approx(0.6).epsilon(1e-9).scale(0));
  // C: 15 breaks across the sheet, the last at y = 0.69 m within the 0.02 m margin of the side
  // at 0.7 m: the domain's, left out.
  CHECK(events[2].breaks == 14);
  CHECK(events[2].found);
}

TEST_CASE("break log: link distance and time must be positive") {
  auto f = frame();
  f.link_time = 0;
  CHECK_THROWS_WITH_AS(icedem::analysis::crack_clusters(synthetic_log(), f), doctest::Contains("link_time"),
                       std::invalid_argument);
}

TEST_CASE("break log: cracks grown batch by batch are the cracks of the whole log, and the rearmost wide one") {
  const auto log = synthetic_log();
  const double wide = 0.5;  // wider than A (0.39 m in the world) and C (0.49 m), narrower than B's chord 1.09 m
  icedem::analysis::CrackTracker grown(frame(), wide);
  // Batches of the log's breaks by time, each in reverse order (the break log's scan is by bond
  // index, not time): t < 1.2 s, < 2.5 s, the rest.
  for (const auto& [lo, hi] : {std::pair{0.0, 1.2}, {1.2, 2.5}, {2.5, 10.0}}) {
    std::vector<BreakRecord> batch;
    for (auto r = log.rbegin(); r != log.rend(); ++r)
      if (r->t >= lo && r->t < hi) batch.push_back(*r);
    grown.add(batch);
    if (hi == 1.2) CHECK(grown.rearmost() == std::numeric_limits<double>::infinity());               // A only: 0.39 m
    if (hi == 2.5) CHECK(grown.rearmost() == doctest::Approx(-0.85 - 1.0).epsilon(1e-12).scale(0));  // B at t = 2 s
  }
  // C lies at x = -3 m but spans only 0.49 m: the rearmost wide crack is still B, x - drift = -0.85 - 1 m.
  CHECK(grown.rearmost() == doctest::Approx(-1.85).epsilon(1e-12).scale(0));
  const auto whole = icedem::analysis::crack_clusters(log, frame());
  std::size_t roots = 0;
  for (std::size_t k = 0; k < grown.size(); ++k) roots += grown.crack_of(k) == k;
  CHECK(roots == whole.size());
  CHECK(grown.size() == 20 + 41 + 15 + 1);  // the tensile breaks
  std::vector<BreakRecord> late{{0.5, 0, 0, 0, 1}};
  CHECK_THROWS_WITH_AS(grown.add(late), doctest::Contains("comes after"), std::invalid_argument);
}
