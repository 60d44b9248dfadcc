// SPDX-License-Identifier: MIT
// How a scenario's run steps, samples and goes on in parts: describable groups whose keys sit at
// the scenario's top level, and the keys a resumed run may change.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include "icedem/engine/run.hpp"
#include "icedem/io/check.hpp"
#include "icedem/io/params.hpp"

namespace icedem::scenarios {

/// How a long run goes on in parts (probes/checkpoints.hpp): a checkpoint
/// (output_dir/checkpoint.bin) at sample times; a run that reaches wall_limit saves one and
/// stops; resume = 1 continues from it bit for bit (the records up to it are kept), and t_end may
/// be raised to run on. RunParams holds it; a scenario with its own step and sampling keys (and
/// defaults) holds it alone (ShipBrokenIce).
struct LongRunParams {
  double checkpoint_every = 0.0;  ///< simulated s between checkpoints; 0 = only at wall_limit
  double wall_limit = 0.0;        ///< wall s after which the run saves a checkpoint and stops; 0 = none
  int resume = 0;                 ///< 1 = continue from output_dir/checkpoint.bin

  /// Keys at the level of the scenario (call as LongRunParams::describe(v)).
  template <class V>
  void describe(V& v) {
    v("checkpoint_every", checkpoint_every, "s", io::at_least(0.0),
      "simulated time between checkpoints (0 = only at wall_limit)");
    v("wall_limit", wall_limit, "s", io::at_least(0.0),
      "wall time after which the run saves a checkpoint and stops (0 = none)");
    v("resume", resume, "-", io::at_least(0).upto(1), "1 = continue from output_dir/checkpoint.bin");
  }

  /// Keys a resumed run may change: how long and how it runs, not what it simulates.
  static bool run_control(const std::string& key) {
    return key == "t_end" || key == "resume" || key == "wall_limit" || key == "checkpoint_every" ||
           key == "frame_every" || key == "output_dir" || key == "packing.cache";
  }
  /// Those keys, for messages.
  static constexpr const char* run_control_keys = "t_end, wall_limit, checkpoint_every, frame_every and output_dir";

  /// A resume that cannot go on, refused before any work (io::ParameterError naming the key): no
  /// checkpoint in output_dir (a run with wall_limit or checkpoint_every writes it), or VTK frames
  /// asked for (a resumed run does not continue their series).
  void check_resume(const std::string& output_dir, double frame_every) const {
    if (!resume) return;
    const auto checkpoint = std::filesystem::path(output_dir) / "checkpoint.bin";
    if (!std::filesystem::exists(checkpoint))
      io::refuse("resume = 1: ", checkpoint.string(),
                 " does not exist (a run with wall_limit or checkpoint_every writes it); allowed: resume = 0");
    if (frame_every > 0)
      io::refuse("resume = 1 with frame_every = ", frame_every,
                 " s: a resumed run does not continue the VTK frame series; allowed: frame_every = 0 when resuming");
  }
};

/// The time step, the records' sampling and the checkpoints of a long run (LongRunParams).
/// A scenario adds its own t_end, frame_every and output_dir, whose defaults are its own.
struct RunParams : LongRunParams {
  double dt = 0.0;             ///< s; 0 = dt_safety x critical
  double dt_safety = 0.4;      ///< fraction of the critical step (power-iteration estimate of the bonded sheet), -
  double sample_every = 1e-3;  ///< sampling interval of the records, s

  /// Keys at the level of the scenario (call as RunParams::describe(v)).
  template <class V>
  void describe(V& v) {
    v("dt", dt, "s", io::at_least(0.0), "time step (0 = automatic)");
    v("dt_safety", dt_safety, "-", io::above(0.0).upto(1.0), "fraction of the critical step");
    v("sample_every", sample_every, "s", io::above(0.0), "sampling interval of the records");
    LongRunParams::describe(v);
  }

  /// Combinations of the run's times that no single range can express, refused before any work
  /// (io::ParameterError naming the key and its allowed range): a sampling interval that gives
  /// no record before t_end (s), a frame interval that gives no frame after the first, an
  /// explicit dt that needs more steps than a run can count (max_run_steps). checkpoint_every
  /// above t_end is allowed: the run then writes none, as with 0.
  void check_times(double t_end, double frame_every) const {
    if (!(sample_every < t_end))
      io::refuse("sample_every = ", sample_every, " s gives no record before t_end = ", t_end, " s; allowed range (0, ",
                 t_end, ") s");
    if (frame_every > t_end)
      io::refuse("frame_every = ", frame_every, " s gives no frame after the first before t_end = ", t_end,
                 " s; allowed range (0, ", t_end, "] s, or 0 for no frames");
    if (dt > 0 && !(t_end / dt <= double(max_run_steps)))
      io::refuse("dt = ", dt, " s needs ", t_end / dt, " steps to t_end = ", t_end, " s, more than a run can count (",
                 double(max_run_steps), "); allowed range [", t_end / double(max_run_steps),
                 ", critical] s, or dt = 0 for dt_safety x critical");
  }
};

}  // namespace icedem::scenarios
