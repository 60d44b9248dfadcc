// SPDX-License-Identifier: MIT
// Probes made of a function: one called at an interval, one called before every step.
#pragma once

#include <cstdint>
#include <utility>

#include "icedem/engine/run.hpp"

namespace icedem::probes {

/// Calls f(sim, clock) every `seconds` of simulated time (a sampled record, a feed line, a
/// sink); f may return a Verdict to stop the run.
template <class F>
struct Every {
  double seconds;
  F f;
  double every() const { return seconds; }
  template <class Sim>
  auto sample(Sim& sim, const RunClock& clock) {
    return f(sim, clock);
  }
};
template <class F>
Every(double, F) -> Every<F>;

/// Calls f(sim, clock) every `steps` steps (a test paced in strain or travel, whose interval
/// in steps is fixed by its own rate); f may return a Verdict to stop the run.
template <class F>
struct EverySteps {
  std::uint64_t steps;
  F f;
  std::uint64_t every_steps() const { return steps; }
  template <class Sim>
  auto sample(Sim& sim, const RunClock& clock) {
    return f(sim, clock);
  }
};
template <class F>
EverySteps(std::uint64_t, F) -> EverySteps<F>;

/// Calls f(sim) before every step (a drive or a current that follows a ramp).
template <class F>
struct BeforeEachStep {
  F f;
  double every() const { return 0; }
  template <class Sim>
  void before_step(Sim& sim) {
    f(sim);
  }
};
template <class F>
BeforeEachStep(F) -> BeforeEachStep<F>;

}  // namespace icedem::probes
