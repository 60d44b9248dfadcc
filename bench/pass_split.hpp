// SPDX-License-Identifier: MIT
// The time split per pass of a benchmark's step (Simulation::time_passes), printed on one line.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "icedem/engine/pass_clock.hpp"

namespace icedem::bench {

/// Wall time per pass of a run of `steps` steps, each pass waited for before and after.
struct PassSplit {
  std::vector<PassTime> passes;
  int steps = 0;
};

/// Steps sim min(steps, most) more times (at least once) with the pass clock on, after the
/// benchmark's own figures, and returns their split.
template <class Sim>
PassSplit time_split(Sim& sim, int steps, int most) {
  PassSplit split{{}, std::max(1, std::min(steps, most))};
  sim.time_passes(true);
  sim.run(std::uint64_t(split.steps));
  split.passes = sim.pass_times();
  sim.time_passes(false);
  return split;
}

/// "split: BondPass 56.1 %, ElementPass 30.2 %, ..." of the timed passes' summed wall time, and
/// that sum per step (each pass waited for before and after, so slower than the untimed step).
inline void print_pass_split(const PassSplit& split) {
  double total = 0;
  for (const PassTime& p : split.passes) total += p.seconds;
  std::printf("        split (%.3g ms per step timed pass by pass):", 1e3 * total / double(split.steps));
  for (const PassTime& p : split.passes)
    std::printf(" %s %.1f %% (%llu),", p.name.c_str(), 100 * p.seconds / total,
                static_cast<unsigned long long>(p.calls));
  std::printf("\n");
}

}  // namespace icedem::bench
