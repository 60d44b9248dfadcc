// SPDX-License-Identifier: MIT
// The break log of a bonded run as a probe: every bond broken since the last look, in bond order.
#pragma once

#include <cstdint>

#include "icedem/engine/run.hpp"

namespace icedem::probes {

/// Every `seconds` of simulated time, hands each bond broken since the previous look to
/// on_break(event) (engine/results.hpp: BreakEvent), in bond order.
template <class OnBreak>
struct BreakLog {
  double seconds;
  OnBreak on_break;
  std::uint64_t last_scan_ = 0;
  double every() const { return seconds; }
  template <class Sim>
  void start(Sim& sim, const RunClock&) {
    last_scan_ = sim.step_count();
  }
  template <class Sim>
  void sample(Sim& sim, const RunClock&) {
    for (const auto& b : sim.breaks_since(last_scan_ + 1)) on_break(b);
    last_scan_ = sim.step_count();
  }
};
template <class OnBreak>
BreakLog(double, OnBreak) -> BreakLog<OnBreak>;

}  // namespace icedem::probes
