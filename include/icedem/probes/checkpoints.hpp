// SPDX-License-Identifier: MIT
// Checkpoints of a long run as a probe (every so often, at a wall-time limit, at the end), and
// what makes a resumed run continue the run that wrote the checkpoint: the parameters stored in
// it, a stale checkpoint removed by a fresh run, the records kept up to it checked.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "icedem/engine/checkpoint.hpp"
#include "icedem/engine/run.hpp"
#include "icedem/io/csv.hpp"
#include "icedem/io/file.hpp"
#include "icedem/io/params.hpp"

namespace icedem::probes {

/// Saves sim's checkpoint to `path` on its sample steps: when `checkpoint_every` seconds of
/// simulated time have passed, when the run has used `wall_limit` seconds of wall time (and
/// then stops it), and at the last sample when either is set. It samples with the records
/// (`seconds` = their interval), so that the records end exactly where the checkpoint does;
/// `flush` writes them out first. Each checkpoint stores `run` beside the state (a scenario's
/// physics_parameters), which a resume compares with its own (restore_checkpoint below).
struct Checkpoints {
  std::filesystem::path path;
  double seconds;               ///< the records' interval, s
  double checkpoint_every = 0;  ///< s of simulated time; 0 = only at a wall limit or the end
  double wall_limit = 0;        ///< s of wall time; 0 = none
  std::function<void()> flush = [] {};
  std::string run;  ///< stored in each checkpoint: what the run simulates outside the simulation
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
      save_checkpoint(sim, path, run);
    }
    return out_of_time && c.step < c.last_step ? Verdict::stop : Verdict::go_on;
  }
};

namespace detail {

/// The keys whose values differ between two lists of (key, value), as " key (old -> new)" each;
/// a key in one list only shows "absent" on the other side.
inline std::string parameter_diff(const std::vector<std::pair<std::string, std::string>>& old_values,
                                  const std::vector<std::pair<std::string, std::string>>& new_values) {
  std::map<std::string, std::string> old_map(old_values.begin(), old_values.end());
  std::string diff;
  for (const auto& [key, value] : new_values) {
    const auto it = old_map.find(key);
    if (it == old_map.end())
      diff += " " + key + " (absent -> " + value + ")";
    else if (it->second != value)
      diff += " " + key + " (" + it->second + " -> " + value + ")";
    if (it != old_map.end()) old_map.erase(it);
  }
  for (const auto& [key, value] : old_map) diff += " " + key + " (" + value + " -> absent)";
  return diff;
}

/// The (key, value) of every parameter of p for which run_control(key) is false, in schema order.
template <class Params, class RunControl>
std::vector<std::pair<std::string, std::string>> physics_values(const Params& p, RunControl run_control) {
  Params copy = p;  // describe() binds non-const references
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : io::detail::collect(copy))
    if (!run_control(e.key)) out.emplace_back(e.key, e.get());
  return out;
}

}  // namespace detail

/// What a run of a scenario simulates and records, as text: one "key = value" line for every
/// parameter of p for which run_control(key) is false (the keys a resumed run may change: how
/// long and how it runs, not what it simulates), values as a config file holds them (numbers
/// exactly). Checkpoints stores it in each checkpoint; restore_checkpoint compares it.
template <class Params, class RunControl>
std::string physics_parameters(const Params& p, RunControl run_control) {
  std::string text;
  for (const auto& [key, value] : detail::physics_values(p, run_control)) text += key + " = " + value + "\n";
  return text;
}

/// Refuses a resume whose parameters differ from those recorded in `cfg` (the params.cfg of the
/// run that wrote the checkpoint) in any key for which run_control(key) is false: the
/// simulation's fingerprint cannot see what lives in the scenario (a ramp, a drift speed, the
/// sampling). `allowed` names the keys that may change, for the message. The checkpoint's own
/// copy of the parameters (restore_checkpoint) is what a hand-edited params.cfg cannot change.
template <class Params, class RunControl>
void check_resume_params(const Params& p, const std::filesystem::path& cfg, RunControl run_control,
                         const std::string& allowed) {
  if (!std::filesystem::exists(cfg))
    throw io::ParameterError("resume = 1: " + cfg.string() +
                             " is missing (the run that wrote the checkpoint records its parameters there)");
  // An emptied file would read as the defaults and list every key the run had set.
  std::error_code ec;
  if (std::filesystem::is_regular_file(cfg, ec) && std::filesystem::file_size(cfg, ec) == 0 && !ec)
    throw io::ParameterError("resume = 1: " + cfg.string() +
                             " is empty (the run that wrote the checkpoint records its parameters there)");
  Params old{};
  io::parse_args(old, {"--config=" + cfg.string()});
  const std::string diff =
      detail::parameter_diff(detail::physics_values(old, run_control), detail::physics_values(p, run_control));
  if (!diff.empty())
    throw io::ParameterError("resume = 1 with other parameters than the run that wrote the checkpoint (its " +
                             cfg.string() + "):" + diff + "; only " + allowed + " may change");
}

/// Continues sim from the checkpoint at `path` (icedem::restore_checkpoint: checksum, version,
/// the model's fingerprint, the clocks and the state's numbers checked), refusing, before any
/// state changes, a checkpoint whose stored parameters (Checkpoints::run, physics_parameters)
/// differ from p's in a key for which run_control(key) is false: io::ParameterError naming each
/// key with its two values; `allowed` names the keys that may change, for the message.
template <class Sim, class Params, class RunControl>
void restore_checkpoint(Sim& sim, const std::filesystem::path& path, const Params& p, RunControl run_control,
                        const std::string& allowed) {
  icedem::restore_checkpoint(sim, path, [&](std::string_view stored) {
    std::vector<std::pair<std::string, std::string>> old_values;
    while (!stored.empty()) {
      const auto end = stored.find('\n');
      const std::string_view line = stored.substr(0, end);
      const auto eq = line.find(" = ");
      if (eq == std::string_view::npos)
        throw std::runtime_error(path.string() + " holds no parameters of this program's runs (line \"" +
                                 std::string(line) + "\")");
      old_values.emplace_back(std::string(line.substr(0, eq)), std::string(line.substr(eq + 3)));
      stored.remove_prefix(end == std::string_view::npos ? stored.size() : end + 1);
    }
    if (old_values.empty())
      throw io::ParameterError("resume = 1: " + path.string() +
                               " holds no parameters of the run that wrote it (saved by a program that stores none)");
    const std::string diff = detail::parameter_diff(old_values, detail::physics_values(p, run_control));
    if (!diff.empty())
      throw io::ParameterError("resume = 1: " + path.string() + " was written by a run with other parameters:" + diff +
                               "; only " + allowed + " may change (params.cfg beside it was edited, or the " +
                               "checkpoint is another run's)");
  });
}

/// A run started afresh (not resumed) removes the checkpoint an earlier run left at `path`
/// (and its half-written `.tmp`), saying so in one line on `log`: a later resume must never
/// continue that run's state under this run's records.
inline void remove_stale_checkpoint(const std::filesystem::path& path, std::ostream& log) {
  std::filesystem::remove(path.string() + ".tmp");
  if (std::filesystem::remove(path))
    log << "removed " << path.string() << " of an earlier run (this run starts afresh: resume = 0)\n";
}

/// Starts or resumes a scenario's run in folder `dir`, before any record is written. A resumed
/// run (`resume`) restores sim from dir/checkpoint.bin, refusing (io::ParameterError) a missing
/// checkpoint, parameters other than those of the run that wrote it (its params.cfg and the
/// checkpoint's own copy: check_resume_params, restore_checkpoint) and a t_end not after it;
/// the caller then reads its records back (records_until) before it writes anything, so that a
/// wrong resume leaves the folder as it was. A fresh run removes an earlier run's checkpoint.
/// Throws std::runtime_error naming dir if it cannot be made or written (io::require_writable_folder).
/// `allowed` names the keys for which run_control is true, for the messages.
template <class Sim, class Params, class RunControl>
void start_or_resume(Sim& sim, const Params& p, const std::filesystem::path& dir, bool resume, double t_end,
                     RunControl run_control, const std::string& allowed, std::ostream& log) {
  namespace fs = std::filesystem;
  const fs::path checkpoint = dir / "checkpoint.bin";
  // An unwritable output_dir is refused here, before any step; a resume is checked first, so
  // that a wrong one leaves the file system as it was.
  if (!resume) {
    io::require_writable_folder(dir);
    remove_stale_checkpoint(checkpoint, log);
    return;
  }
  if (!fs::exists(checkpoint))
    throw io::ParameterError("resume = 1: " + checkpoint.string() +
                             " does not exist (a run with wall_limit or checkpoint_every writes it)");
  io::require_writable_folder(dir);
  check_resume_params(p, dir / "params.cfg", run_control, allowed);
  restore_checkpoint(sim, checkpoint, p, run_control, allowed);
  if (!(double(sim.time()) < t_end))
    throw io::ParameterError("resume = 1 with t_end = " + std::to_string(t_end) +
                             " s: the checkpoint is at t = " + std::to_string(double(sim.time())) +
                             " s; allowed range (" + std::to_string(double(sim.time())) + ", inf) s");
}

/// Writes p into dir/params.cfg (making dir), beside and renamed over: a kill leaves a whole one.
template <class Params>
void write_params(const std::filesystem::path& dir, const Params& p) {
  io::write_file_atomically(dir / "params.cfg", [&](std::ostream& os) { io::write_config(os, p); });
}

/// The rows of a records table that a checkpoint at time t saw (io::read_csv_rows_until), refused
/// unless there are `expected` of them (the rows the run that wrote the checkpoint had written
/// by then): records cut short, with a hole, or written by another run cannot be continued.
inline std::vector<std::vector<double>> records_until(const std::filesystem::path& file, double t,
                                                      std::size_t expected) {
  auto rows = io::read_csv_rows_until(file, t);
  if (rows.size() != expected)
    throw std::runtime_error("resume = 1: " + file.string() + " holds " + std::to_string(rows.size()) +
                             " rows up to the checkpoint's t = " + io::detail::format_number(t) +
                             " s, the run that wrote the checkpoint had written " + std::to_string(expected) +
                             " (records cut short or of another run; start afresh with resume = 0)");
  return rows;
}

}  // namespace icedem::probes
