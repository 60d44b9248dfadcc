// SPDX-License-Identifier: MIT
// The ship in broken ice on the CUDA backend: the same source as main.cpp, compiled by nvcc
// (examples/bonded_ice_config.hpp picks the backend), so the dilated polyhedra's narrow phase,
// wall features, rigid-body step and panel water run as device functors.
#include "main.cpp"
