// SPDX-License-Identifier: MIT
// The broken-ice CI field against a small cone, shared by the host and CUDA tests.
#pragma once

#include "icedem/scenarios/broken_ice.hpp"

namespace icedem::test {

/// 7 Voronoi floes of about 0.15 m in a 0.5 m x 0.3 m field, drifting at 0.2 m/s against a 0.2 m
/// cone 1 cm ahead (first contact near 0.15 s); cores at least 3.4 cm apart at the start.
inline scenarios::BrokenIceCone::Params small_floe_field() {
  scenarios::BrokenIceCone::Params p;
  p.field_length = 0.5;
  p.field_width = 0.3;
  p.floe_size = 0.15;
  p.diameter = 0.2;
  p.neck_diameter = 0.1;
  p.gap = 0.01;
  return p;
}

}  // namespace icedem::test
