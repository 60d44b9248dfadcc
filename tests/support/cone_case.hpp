// SPDX-License-Identifier: MIT
// The small cone case of the checkpoint tests and its stepping, shared by their files.
#pragma once

#include <cstdint>

#include "icedem/scenarios/level_ice_cone.hpp"

namespace icedem::test {

/// Every part of a step in one small case: bonds that break against the cone within 0.15 s,
/// contacts after breaking, a wall with friction history, water, driven rows whose speed and the
/// current follow a start-up ramp.
inline scenarios::LevelIceCone::Params small_cone() {
  scenarios::LevelIceCone::Params p;
  p.sheet_length = 0.3;
  p.sheet_width = 0.25;
  p.diameter = 0.2;
  p.neck_diameter = 0.1;
  p.gap = 0.005;
  p.ramp_time = 0.05;
  p.t_end = 0.15;
  p.frame_every = 0;
  p.drive = 0;  // rigid driven rows (the scenario's default, a viscous rear, is the cone test's)
  return p;
}

/// Steps from the current step to `last`, the drive and the current on the ramp (set between
/// steps, as LevelIceCone::run does).
template <class Sim>
void advance(Sim& sim, const scenarios::LevelIceCone::Params& p, std::uint64_t last) {
  while (sim.step_count() < last) {
    const double v = scenarios::LevelIceCone::drift_speed_at(p, double(sim.time()) + double(sim.dt()));
    sim.set_prescribed_velocity({v, 0, 0});
    sim.set_water_current({v, 0, 0});
    sim.set_boundary_velocity({v, 0, 0});
    sim.step();
  }
}

}  // namespace icedem::test
