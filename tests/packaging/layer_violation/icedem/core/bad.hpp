// SPDX-License-Identifier: MIT
// A fixture for check_layers.cmake, never compiled: core may include no other part, so the
// check must refuse this header.
#pragma once

#include "icedem/engine/simulation.hpp"
