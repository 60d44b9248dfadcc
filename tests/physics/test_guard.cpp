// SPDX-License-Identifier: MIT
// The run guard (probes/guard.hpp): each breach it watches for stops the run with a message
// before that step's records are written; a healthy run is left alone.
#include "support/doctest_config.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "icedem/icedem.hpp"
#include "icedem/probes/basic.hpp"
#include "icedem/probes/guard.hpp"

namespace {

using V3 = icedem::math::Vec3<double>;
using Config =
    icedem::Policies<icedem::shapes::Sphere<double>, icedem::contact::LinearSpringDashpot<double>,
                     icedem::bonds::NoBond<double>, icedem::integrators::VelocityVerlet, ICEDEM_TEST_BACKEND>;
constexpr double r = 0.05;  // m

/// A sphere resting on a fixed one under gravity, with restitution e and the step set to
/// `dt_fraction` of the critical one.
icedem::Simulation<Config> resting(double restitution, double dt_fraction) {
  icedem::Settings<double> probe_settings;
  icedem::Simulation<Config> probe(probe_settings);  // to learn the critical step
  icedem::contact::Material m;
  m.restitution = restitution;
  m.linear_stiffness = 2e5;
  const unsigned a = probe.add_material(m);
  probe.add_element({0, 0, 0}, r, a);
  probe.add_element({0, 0, 2 * r}, r, a);
  probe.initialize();
  icedem::Settings<double> s;
  s.dt = dt_fraction * probe.critical_time_step();
  icedem::Simulation<Config> sim(s);
  const unsigned b = sim.add_material(m);
  sim.prescribe(sim.add_element({0, 0, 0}, r, b), true, true);
  sim.add_element({0, 0, 2 * r - 1e-4}, r, b);
  sim.initialize();
  return sim;
}

/// Runs to t_end with the guard first and a record of the upper sphere's height after it;
/// returns the guard's message ("" when it did not trip) and the record.
std::string guarded(icedem::Simulation<Config>& sim, double t_end, const icedem::probes::GuardLimits& limits,
                    std::vector<double>& heights) {
  icedem::probes::Guard guard{1e-3, limits};
  icedem::probes::Every record{1e-3, [&](auto& s, const icedem::RunClock&) { heights.push_back(s.position(1).z); }};
  try {
    icedem::run_until(sim, t_end, guard, record);
  } catch (const icedem::probes::GuardTrip& e) {
    return e.what();
  }
  return "";
}

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

}  // namespace

TEST_CASE("guard: a healthy run is left alone") {
  auto sim = resting(0.3, 0.25);
  std::vector<double> z;
  CHECK(guarded(sim, 0.5, {}, z) == "");
  CHECK(z.size() > 400);
}

TEST_CASE("guard: a non-finite state stops the run, naming the element, before its records") {
  auto sim = resting(0.3, 0.25);
  sim.run(100);
  sim.set_external_force(1, {std::numeric_limits<double>::quiet_NaN(), 0, 0});
  std::vector<double> z;
  const std::string m = guarded(sim, 0.5, {}, z);
  CHECK(m.find("non-finite position, velocity or spin, the first 1") != std::string::npos);
  CHECK(m.find("step") != std::string::npos);
  CHECK(all_finite(z));
}

TEST_CASE("guard: kinetic energy growing past its factor stops the run with the likely cause") {
  // A sphere at rest (reference: the stated 0.01 J) driven by a force it cannot hold: its
  // kinetic energy passes 1e3 x 0.01 J within a few hundredths of a second.
  auto sim = resting(0.3, 0.25);
  sim.set_external_force(1, {500.0, 0, 0});
  icedem::probes::GuardLimits limits;
  limits.reference_energy = 0.01;
  std::vector<double> z;
  const std::string m = guarded(sim, 0.5, limits, z);
  CAPTURE(m);
  CHECK(m.find("times its reference") != std::string::npos);
  CHECK(m.find("likely cause: a time step too large") != std::string::npos);
  CHECK(sim.time() < 0.5);
  CHECK(all_finite(z));
}

TEST_CASE("guard: an element leaving the domain, and an overlap beyond the limit, stop the run") {
  {
    icedem::Settings<double> s;
    s.gravity = {0, 0, 0};
    icedem::Simulation<Config> sim(s);
    const unsigned a = sim.add_material({});
    sim.add_element({0, 0, 0}, r, a, {2.0, 0, 0});
    sim.initialize();
    icedem::probes::GuardLimits limits;
    limits.lo[0] = -1;
    limits.hi[0] = 1;
    std::vector<double> z;
    const std::string m = guarded(sim, 1.0, limits, z);
    CHECK(m.find("left the domain along x") != std::string::npos);
    CHECK(sim.time() == doctest::Approx(0.5).epsilon(0.01));  // s: 1 m at 2 m/s
  }
  {
    auto sim = resting(0.3, 0.25);
    sim.set_external_force(1, {0, 0, -2e5 * r});  // N: pushes the contact toward a whole radius deep
    icedem::probes::GuardLimits limits;
    limits.energy_factor = 1e30;
    limits.max_overlap = 0.5;
    std::vector<double> z;
    const std::string m = guarded(sim, 0.5, limits, z);
    CHECK(m.find("elements 0 and 1 overlap by") != std::string::npos);
    // and says where: the fixed sphere at the origin, the pushed one on the z axis above it
    CHECK(m.find("centres at (0, 0, 0) and (0, 0, ") != std::string::npos);
  }
}
