// SPDX-License-Identifier: MIT
// One run loop for every scenario: the end time and each probe's interval, given in seconds,
// turned into steps once; then step, and call the probes that are due, in the order given.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "icedem/engine/threads.hpp"

namespace icedem {

/// The most steps a run may count: bonds record the step of their break in 32 bits
/// (BondColumns::break_step, engine/state.hpp) with all ones meaning intact, so a step past
/// 2^32 - 2 would date breaks wrongly or mark a broken bond intact. 4.3e9 steps are 12 hours
/// at 1e5 steps/s; the longest bundled case (the full-scale ship) needs about 1e7.
inline constexpr std::uint64_t max_run_steps = 0xfffffffeull;

/// Where a run stands when a probe is called.
struct RunClock {
  std::uint64_t step = 0;        ///< the step just taken (at start: the step count the run starts from)
  std::uint64_t first_step = 0;  ///< the step count when the run began (> 0 for a resumed run)
  std::uint64_t last_step = 0;   ///< the step the run ends at: ceil(t_end / dt)
  std::uint64_t every = 0;       ///< this probe's interval in steps; 0 = never sampled
  /// No further sample of this probe comes before the end.
  bool last_sample() const { return every != 0 && step + every > last_step; }
};

/// What a probe's sample() may return: go on, or stop the run after this step (the probes after
/// it are not called on this step).
enum class Verdict { go_on, stop };

/// What a run did.
struct RunOutcome {
  std::uint64_t first_step = 0;  ///< step count at the start
  std::uint64_t last_step = 0;   ///< step count at the end
  bool stopped = false;          ///< a probe stopped the run before t_end
  double wall_s = 0;             ///< wall time from the first probe's start to the end, s
  double simulated_s = 0;        ///< simulated time the steps covered, s
};

/// Steps in an interval of `seconds` at step dt: the nearest whole number, at least 1; 0 for an
/// interval of 0 (never).
inline std::uint64_t interval_steps(double seconds, double dt) {
  return seconds > 0 ? std::max<std::uint64_t>(1, std::llround(seconds / dt)) : 0;
}

namespace detail {
template <class P, class Sim>
Verdict call_sample(P& probe, Sim& sim, const RunClock& clock) {
  if constexpr (std::is_same_v<decltype(probe.sample(sim, clock)), Verdict>)
    return probe.sample(sim, clock);
  else {
    probe.sample(sim, clock);
    return Verdict::go_on;
  }
}
/// The backend of a simulation (void for a stand-in without one: no threads to choose).
template <class Sim>
struct BackendOf {
  using type = void;
};
template <class Sim>
requires requires { typename Sim::Backend; }
struct BackendOf<Sim> {
  using type = typename Sim::Backend;
};
}  // namespace detail

/// A probe's interval in steps: every_steps() where it counts in steps (a test paced in strain
/// or travel), else its every() seconds at step dt.
template <class P>
std::uint64_t probe_steps(const P& probe, double dt) {
  if constexpr (requires { probe.every_steps(); })
    return std::uint64_t(probe.every_steps());
  else
    return interval_steps(double(probe.every()), dt);
}

/// Runs sim from its current step to step `last`. A probe has every() (its interval in
/// simulated seconds; 0 = never sampled) or every_steps(), and any of: start(sim, clock) before
/// the first step, before_step(sim) before every step, sample(sim, clock) after each step that
/// is a multiple of its interval (returning void or a Verdict), finish(sim, clock) at the end.
/// Probes are called in the order given, so one that reads what an earlier one changed sees it.
/// On a threaded host backend the loop picks the fastest thread count as it goes
/// (detail::ThreadGovernor); the results do not depend on it.
template <class Sim, class... Probes>
RunOutcome run_to_step(Sim& sim, std::uint64_t last, Probes&... probes) {
  if (last > max_run_steps)
    throw std::invalid_argument("a run to step " + std::to_string(last) + " is longer than a run can count (" +
                                std::to_string(max_run_steps) + " steps: bonds date their breaks in 32 bits)");
  const double dt = double(sim.dt());
  RunOutcome out;
  out.first_step = sim.step_count();
  const std::uint64_t every[] = {probe_steps(probes, dt)..., 0};
  auto clock_of = [&](std::size_t k, std::uint64_t step) { return RunClock{step, out.first_step, last, every[k]}; };
  const auto t0 = std::chrono::steady_clock::now();
  {
    std::size_t k = 0;
    (
        [&](auto& p) {
          if constexpr (requires { p.start(sim, clock_of(k, out.first_step)); })
            p.start(sim, clock_of(k, out.first_step));
          ++k;
        }(probes),
        ...);
  }
  detail::ThreadGovernor<typename detail::BackendOf<Sim>::type> threads;
  for (std::uint64_t s = out.first_step + 1; s <= last && !out.stopped; ++s) {
    threads.tick();
    (
        [&](auto& p) {
          if constexpr (requires { p.before_step(sim); }) p.before_step(sim);
        }(probes),
        ...);
    sim.step();
    std::size_t k = 0;
    (
        [&](auto& p) {
          if constexpr (requires { p.sample(sim, clock_of(k, s)); })
            if (!out.stopped && every[k] && s % every[k] == 0 &&
                detail::call_sample(p, sim, clock_of(k, s)) == Verdict::stop)
              out.stopped = true;
          ++k;
        }(probes),
        ...);
  }
  out.last_step = sim.step_count();
  {
    std::size_t k = 0;
    (
        [&](auto& p) {
          if constexpr (requires { p.finish(sim, clock_of(k, out.last_step)); })
            p.finish(sim, clock_of(k, out.last_step));
          ++k;
        }(probes),
        ...);
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.simulated_s = double(sim.time()) - double(out.first_step) * dt;
  return out;
}

/// Runs sim from its current step to ceil(t_end / dt) steps (run_to_step). Throws
/// std::invalid_argument, before any step, when that is more than max_run_steps (a cast of a
/// larger or non-finite double to an integer is undefined).
template <class Sim, class... Probes>
RunOutcome run_until(Sim& sim, double t_end, Probes&... probes) {
  const double steps = std::ceil(t_end / double(sim.dt()));
  if (!(steps <= double(max_run_steps))) {
    char b[256];
    std::snprintf(b, sizeof b,
                  "t_end = %.6g s at dt = %.6g s needs %.6g steps, more than a run can count (%.6g: bonds date "
                  "their breaks in 32 bits); allowed t_end up to %.6g s at this dt",
                  t_end, double(sim.dt()), steps, double(max_run_steps), double(max_run_steps) * double(sim.dt()));
    throw std::invalid_argument(b);
  }
  return run_to_step(sim, static_cast<std::uint64_t>(steps), probes...);
}

}  // namespace icedem
