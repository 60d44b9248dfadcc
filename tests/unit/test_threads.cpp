// SPDX-License-Identifier: MIT
// The run loop's thread count: chosen by timing, rechecked, restored, and left alone on request.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdlib>
#include <functional>

#include "icedem/engine/threads.hpp"

namespace {

/// A clock the test advances by hand.
struct FakeClock {
  using duration = std::chrono::nanoseconds;
  using rep = duration::rep;
  using period = duration::period;
  using time_point = std::chrono::time_point<FakeClock>;
  [[maybe_unused]] static constexpr bool is_steady = true;  // the Clock requirement; clang sees no reader
  static inline time_point t{};
  static time_point now() { return t; }
};

/// A backend of four threads that only records the count it is told.
struct FourThreads {
  static inline int threads = 4;
  static int max_threads() { return threads; }
  static void set_threads(int k) { threads = k; }
};

using Governor = icedem::detail::ThreadGovernor<FourThreads, FakeClock>;

/// Steps `n` times, each step lasting cost(threads in use) seconds.
void run(Governor& g, int n, const std::function<double(int)>& cost) {
  for (int k = 0; k < n; ++k) {
    g.tick();
    FakeClock::t +=
        std::chrono::duration_cast<FakeClock::duration>(std::chrono::duration<double>(cost(FourThreads::threads)));
  }
}

// Step times of a 2-core host's kind, scaled to four threads: idle, a step shrinks with every
// thread; shared with busy processes, every barrier waits for a thread that lost its core.
double idle(int k) { return 4e-3 / k; }
double busy(int k) { return k == 1 ? 2e-3 : 20e-3; }

}  // namespace

TEST_CASE("threads: the run loop uses the count that steps fastest, measures again, and restores it") {
  FourThreads::threads = 4;
  {
    Governor g(2.0);
    CHECK(g.candidates() == std::vector<int>{4, 2, 1});
    run(g, 400, idle);
    CHECK(g.threads() == 4);
    CHECK(g.per_step()[0] == doctest::Approx(1e-3));
    CHECK(g.per_step()[2] == doctest::Approx(4e-3));
    // The host turns busy; within the 2 s recheck (and its measuring steps) the loop drops to 1.
    run(g, 400, busy);
    run(g, 400, busy);
    CHECK(g.threads() == 1);
    CHECK(FourThreads::threads == 1);
    // Quiet again: back to four after the next recheck.
    run(g, 2000, idle);
    run(g, 400, idle);
    CHECK(g.threads() == 4);
    run(g, 5000, busy);
    CHECK(FourThreads::threads == 1);
  }
  CHECK(FourThreads::threads == 4);  // the next run starts from all threads
}

TEST_CASE("threads: ICEDEM_THREADS=fixed keeps the count the run starts with") {
  FourThreads::threads = 4;
  setenv("ICEDEM_THREADS", "fixed", 1);
  {
    Governor g(2.0);
    run(g, 5000, busy);
    CHECK(FourThreads::threads == 4);
  }
  unsetenv("ICEDEM_THREADS");
}

TEST_CASE("threads: a backend without threads is left alone") {
  icedem::detail::ThreadGovernor<void, FakeClock> g;
  g.tick();
  CHECK(g.threads() == 1);
}
