// SPDX-License-Identifier: MIT
// The host thread count of a run, chosen by measurement while it runs.
#pragma once

#include <chrono>
#include <concepts>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace icedem::detail {

/// A host backend whose thread count can be set between passes (backends::Omp).
template <class B>
concept ThreadedBackend = requires(int k) {
  { B::max_threads() } -> std::convertible_to<int>;
  B::set_threads(k);
};

/// Picks the thread count that steps fastest now, by timing a few steps at each of max, max/2,
/// ..., 1 threads, and times them again every `recheck` seconds of wall time. Why: a step is a
/// dozen short parallel regions, each ending at a barrier that waits for its slowest thread; on
/// a host shared with another busy process one of the threads keeps losing its core, and every
/// barrier waits for it to get one back (the main job on the 2-core host with two other busy
/// processes: 31-51 steps/s on 2 threads, about 500 on one, 1300 on 2 when the host is idle).
/// The results do not depend on the count (backends::Omp equals Serial bit for bit), only the
/// speed does. ICEDEM_THREADS=fixed in the environment keeps the count OpenMP starts with.
template <class Backend, class Clock = std::chrono::steady_clock>
class ThreadGovernor {
 public:
  explicit ThreadGovernor(double recheck_s = 2.0) : recheck_(recheck_s) {
    if constexpr (ThreadedBackend<Backend>) {
      max_ = Backend::max_threads();
      const char* fixed = std::getenv("ICEDEM_THREADS");
      enabled_ = max_ > 1 && !(fixed && std::strcmp(fixed, "fixed") == 0);
      for (int k = max_; k >= 1; k /= 2) candidates_.push_back(k);
      if (candidates_.back() != 1) candidates_.push_back(1);
      current_ = max_;
    }
  }
  ThreadGovernor(const ThreadGovernor&) = delete;
  ThreadGovernor& operator=(const ThreadGovernor&) = delete;
  /// The next run starts from all threads again.
  ~ThreadGovernor() {
    if constexpr (ThreadedBackend<Backend>)
      if (enabled_ && current_ != max_) Backend::set_threads(max_);
  }

  /// Call once before each step (its probes included): the time between two calls is a step's.
  void tick() {
    if constexpr (ThreadedBackend<Backend>) {
      if (!enabled_) return;
      const auto now = Clock::now();
      if (!measuring_) {
        if (started_ && now < next_check_) return;
        started_ = true;
        measuring_ = true;
        index_ = 0;
        use(candidates_[0]);
        steps_ = 0;
        return;
      }
      // The first step after a switch is not timed (the pool may wake or start threads).
      if (++steps_ == 1) {
        begin_ = now;
        return;
      }
      if (steps_ <= window_) return;
      const double seconds = std::chrono::duration<double>(now - begin_).count();
      per_step_.resize(candidates_.size());
      per_step_[index_] = seconds / double(window_);
      if (seconds < 0.02 && window_ < 4096) window_ *= 2;  // windows long enough to time
      if (++index_ < candidates_.size()) {
        use(candidates_[index_]);
        steps_ = 0;
        return;
      }
      std::size_t best = 0;  // ties go to more threads (listed first)
      for (std::size_t k = 1; k < candidates_.size(); ++k)
        if (per_step_[k] < per_step_[best]) best = k;
      use(candidates_[best]);
      measuring_ = false;
      next_check_ = now + std::chrono::duration_cast<typename Clock::duration>(std::chrono::duration<double>(recheck_));
    }
  }
  /// Threads in use now (1 for a backend without threads).
  int threads() const { return current_; }
  /// Seconds per step at each candidate count of the last measurement (max threads first).
  const std::vector<double>& per_step() const { return per_step_; }
  const std::vector<int>& candidates() const { return candidates_; }

 private:
  void use(int k) {
    if constexpr (ThreadedBackend<Backend>)
      if (k != current_) {
        Backend::set_threads(k);
        current_ = k;
      }
  }
  double recheck_;
  bool enabled_ = false, measuring_ = false, started_ = false;
  int max_ = 1, current_ = 1;
  std::vector<int> candidates_;
  std::vector<double> per_step_;
  std::size_t index_ = 0;
  std::uint64_t steps_ = 0, window_ = 16;
  typename Clock::time_point begin_{}, next_check_{};
};

}  // namespace icedem::detail
