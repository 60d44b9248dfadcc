// SPDX-License-Identifier: MIT
// Progress lines of a long run (simulated time, steps/s, time left) as a probe.
#pragma once

#include <ostream>

#include "icedem/engine/run.hpp"
#include "icedem/io/progress.hpp"

namespace icedem::probes {

/// Reports progress to a stream. It looks after every step, not at the records' interval: one
/// read of the wall clock (about 25 ns) against a step of 10 us and more, so that the first
/// line, with its time left, comes 2 s of wall time after stepping starts (io::ProgressReporter
/// prints at most one line per 2 s) even where one record interval takes minutes.
struct Progress {
  io::ProgressReporter reporter;
  Progress(std::ostream& os, double t_end) : reporter(os, t_end) {}
  static int every_steps() { return 1; }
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
