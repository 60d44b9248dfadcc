// SPDX-License-Identifier: MIT
// Checkpoints of a long run as a probe (every so often, at a wall-time limit, at the end), and
// the check that a resumed run simulates what the run that wrote the checkpoint simulated.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "icedem/engine/run.hpp"
#include "icedem/io/params.hpp"

namespace icedem::probes {

/// Saves sim's checkpoint to `path` on its sample steps: when `checkpoint_every` seconds of
/// simulated time have passed, when the run has used `wall_limit` seconds of wall time (and
/// then stops it), and at the last sample when either is set. It samples with the records
/// (`seconds` = their interval), so that the records end exactly where the checkpoint does;
/// `flush` writes them out first.
struct Checkpoints {
  std::filesystem::path path;
  double seconds;               ///< the records' interval, s
  double checkpoint_every = 0;  ///< s of simulated time; 0 = only at a wall limit or the end
  double wall_limit = 0;        ///< s of wall time; 0 = none
  std::function<void()> flush = [] {};
  std::uint64_t checkpoint_steps_ = 0;
  std::chrono::steady_clock::time_point t0_{};

  double every() const { return checkpoint_every > 0 || wall_limit > 0 ? seconds : 0.0; }
  template <class Sim>
  void start(Sim& sim, const RunClock&) {
    checkpoint_steps_ = interval_steps(checkpoint_every, double(sim.dt()));
    t0_ = std::chrono::steady_clock::now();
  }
  template <class Sim>
  Verdict sample(Sim& sim, const RunClock& c) {
    const bool out_of_time =
        wall_limit > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() >= wall_limit;
    const bool due = checkpoint_steps_ && (c.step / checkpoint_steps_ != (c.step - c.every) / checkpoint_steps_);
    if (out_of_time || due || c.last_sample()) {
      flush();
      sim.save_checkpoint(path);
    }
    return out_of_time && c.step < c.last_step ? Verdict::stop : Verdict::go_on;
  }
};

/// Refuses a resume whose parameters differ from those recorded in `cfg` (the params.cfg of the
/// run that wrote the checkpoint) in any key for which run_control(key) is false: the
/// simulation's fingerprint cannot see what lives in the scenario (a ramp, a drift speed, the
/// sampling). `allowed` names the keys that may change, for the message.
template <class Params, class RunControl>
void check_resume_params(const Params& p, const std::filesystem::path& cfg, RunControl run_control,
                         const std::string& allowed) {
  if (!std::filesystem::exists(cfg))
    throw io::ParameterError("resume = 1: " + cfg.string() +
                             " is missing (the run that wrote the checkpoint records its parameters there)");
  Params old{}, now = p;
  io::parse_args(old, {"--config=" + cfg.string()});
  const auto a = io::detail::collect(old), b = io::detail::collect(now);
  std::string diff;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!run_control(a[k].key) && a[k].get() != b[k].get())
      diff += " " + a[k].key + " (" + a[k].get() + " -> " + b[k].get() + ")";
  if (!diff.empty())
    throw io::ParameterError("resume = 1 with other parameters than the run that wrote the checkpoint:" + diff +
                             "; only " + allowed + " may change");
}

}  // namespace icedem::probes
