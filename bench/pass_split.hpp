// SPDX-License-Identifier: MIT
// The time split per pass of a benchmark's step (Simulation::time_passes), printed on one line.
#pragma once

#include <cstdio>
#include <vector>

#include "icedem/engine/pass_clock.hpp"

namespace icedem::bench {

/// "split: BondPass 56.1 %, ElementPass 30.2 %, ..." of the timed passes' summed wall time, and
/// that sum per step (each pass waited for before and after, so slower than the untimed step).
inline void print_pass_split(const std::vector<PassTime>& passes, std::uint64_t steps) {
  double total = 0;
  for (const PassTime& p : passes) total += p.seconds;
  std::printf("        split (%.3g ms per step timed pass by pass):", 1e3 * total / double(steps));
  for (const PassTime& p : passes)
    std::printf(" %s %.1f %% (%llu),", p.name.c_str(), 100 * p.seconds / total,
                static_cast<unsigned long long>(p.calls));
  std::printf("\n");
}

}  // namespace icedem::bench
