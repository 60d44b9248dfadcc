// SPDX-License-Identifier: MIT
// Progress lines of a long run (simulated time, steps/s, time left) as a probe.
#pragma once

#include <ostream>

#include "icedem/engine/run.hpp"
#include "icedem/io/progress.hpp"

namespace icedem::probes {

/// Reports progress to a stream, looked at every `seconds` of simulated time (io::ProgressReporter
/// prints at most one line per 2 s of wall time).
struct Progress {
  io::ProgressReporter reporter;
  double seconds;
  Progress(std::ostream& os, double t_end, double seconds) : reporter(os, t_end), seconds(seconds) {}
  double every() const { return seconds; }
  template <class Sim>
  void start(Sim& sim, const RunClock&) {
    reporter.update(double(sim.time()), sim.step_count());
  }
  template <class Sim>
  void sample(Sim& sim, const RunClock&) {
    reporter.update(double(sim.time()), sim.step_count());
  }
  template <class Sim>
  void finish(Sim&, const RunClock&) {
    reporter.finish();
  }
};

}  // namespace icedem::probes
