// SPDX-License-Identifier: MIT
// Progress lines for long runs: simulated time, speed in steps/s and estimated wall time left.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

namespace icedem::io {

/// Prints a line such as `t = 1.23 / 90 s  (1.4 %)  12345 steps/s  left ~ 0:12:34` at most once per
/// min_interval_s of wall time, however often update() is called, so the step loop can call it every
/// step. Speed and time left are measured over the interval since the previous line: they follow the
/// current speed, which changes as ice breaks up and the contact count grows.
class ProgressReporter {
 public:
  /// Reports to os for a run that ends at simulated time t_end (s), one line per min_interval_s (s)
  /// at most. Throws std::invalid_argument unless t_end > 0 and min_interval_s >= 0.
  ProgressReporter(std::ostream& os, double t_end, double min_interval_s = 2.0)
      : os_(os), t_end_(t_end), min_interval_s_(min_interval_s), start_(std::chrono::steady_clock::now()) {
    if (!(t_end > 0.0) || !std::isfinite(t_end))
      throw std::invalid_argument("ProgressReporter: t_end must be a finite time > 0 s");
    if (!(min_interval_s >= 0.0)) throw std::invalid_argument("ProgressReporter: min_interval_s must be >= 0 s");
  }

  /// Notes the state after a step (sim_time in s, step count); prints a line if min_interval_s has
  /// passed since the last one. Returns true if it printed.
  bool update(double sim_time, std::uint64_t step) { return update_at(wall_seconds(), sim_time, step); }

  /// update() with the wall time given (s since construction), for deterministic tests.
  bool update_at(double wall_s, double sim_time, std::uint64_t step) {
    last_sim_ = sim_time;
    last_step_ = step;
    if (!have_base_) {
      // The first call is the baseline: a run resumed from a checkpoint starts at step > 0, and the
      // setup before the first step is not simulation speed.
      have_base_ = true;
      first_step_ = step;
      first_wall_ = wall_s;
      base_ = {wall_s, sim_time, step};
      return false;
    }
    if (!line_due(wall_s, base_.wall, min_interval_s_)) return false;
    const double dt_wall = wall_s - base_.wall;
    const double steps_per_s = static_cast<double>(step >= base_.step ? step - base_.step : 0) / dt_wall;
    const double sim_rate = (sim_time - base_.sim) / dt_wall;  // simulated s per wall s
    const double left = sim_rate > 0.0 ? (t_end_ - sim_time) / sim_rate : -1.0;
    os_ << format_line(sim_time, t_end_, steps_per_s, left) << '\n' << std::flush;
    base_ = {wall_s, sim_time, step};
    return true;
  }

  /// Whether a line is due at wall time wall_s (s), the previous line (or the baseline, the
  /// first update) at last_s: once min_interval_s has passed. Called after every step (the
  /// probe in probes/progress.hpp polls each step), the first line with its time left comes
  /// min_interval_s (2 s) after stepping starts, however long a record interval takes.
  [[nodiscard]] static bool line_due(double wall_s, double last_s, double min_interval_s) {
    return wall_s - last_s >= min_interval_s && wall_s > last_s;
  }

  /// Prints the closing line: `done  t = 90 / 90 s  123456 steps in 0:01:23  (1487 steps/s)`.
  /// Only the first call prints.
  void finish() { finish_at(wall_seconds()); }

  /// finish() with the wall time given (s since construction), for deterministic tests.
  void finish_at(double wall_s) {
    if (finished_) return;
    finished_ = true;
    const std::uint64_t steps = have_base_ && last_step_ >= first_step_ ? last_step_ - first_step_ : 0;
    const double elapsed = have_base_ ? wall_s - first_wall_ : 0.0;
    std::string line = "done  t = " + format_time(last_sim_) + " / " + format_time(t_end_) + " s  " +
                       std::to_string(steps) + " steps in " + format_duration(elapsed);
    if (elapsed > 0.0) line += "  (" + format_fixed(static_cast<double>(steps) / elapsed, 0) + " steps/s)";
    os_ << line << '\n' << std::flush;
  }

  /// One progress line from its numbers; left_s < 0 (unknown) prints as "?".
  [[nodiscard]] static std::string format_line(double sim_time, double t_end, double steps_per_s, double left_s) {
    return "t = " + format_time(sim_time) + " / " + format_time(t_end) + " s  (" +
           format_fixed(100.0 * sim_time / t_end, 1) + " %)  " + format_fixed(steps_per_s, 0) + " steps/s  left ~ " +
           format_duration(left_s);
  }

  /// Wall duration as H:MM:SS, rounded to the second; "?" for negative or non-finite input.
  [[nodiscard]] static std::string format_duration(double seconds) {
    if (!(seconds >= 0.0) || !std::isfinite(seconds) || seconds > 3.6e9) return "?";
    const auto total = static_cast<std::uint64_t>(std::llround(seconds));
    char buf[48];
    std::snprintf(buf, sizeof(buf), "%llu:%02llu:%02llu", static_cast<unsigned long long>(total / 3600),
                  static_cast<unsigned long long>(total / 60 % 60), static_cast<unsigned long long>(total % 60));
    return buf;
  }

 private:
  struct Sample {
    double wall = 0.0;
    double sim = 0.0;
    std::uint64_t step = 0;
  };

  double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  // Four significant digits below 1000 s ("1.23", "90", "0.0125"); whole seconds above, where
  // scientific notation ("1.2e+04") would be harder to read.
  static std::string format_time(double t) {
    char buf[48];
    if (std::fabs(t) < 1000.0)
      std::snprintf(buf, sizeof(buf), "%.4g", t);
    else
      std::snprintf(buf, sizeof(buf), "%.0f", t);
    return buf;
  }

  static std::string format_fixed(double x, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
    return buf;
  }

  std::ostream& os_;
  double t_end_;
  double min_interval_s_;
  std::chrono::steady_clock::time_point start_;
  bool have_base_ = false;
  bool finished_ = false;
  Sample base_;
  double first_wall_ = 0.0;
  std::uint64_t first_step_ = 0;
  double last_sim_ = 0.0;
  std::uint64_t last_step_ = 0;
};

}  // namespace icedem::io
