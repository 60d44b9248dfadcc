// SPDX-License-Identifier: MIT
// OpenMP host backend: thrust::omp over host memory. Needs the icedem::omp target.
#pragma once

#include <cstddef>
#include <cstdint>

#include <omp.h>

#include <thrust/for_each.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/system/omp/execution_policy.h>
#include <thrust/system/omp/vector.h>

#include "icedem/backends/concepts.hpp"

namespace icedem::backends {

/// All host cores through OpenMP. Every pass writes each output once from one thread, and
/// reductions use fixed-size chunks (engine/reduce.hpp), so results equal Serial bit for bit,
/// whatever the thread count. A step has several short parallel regions, and on a shared host
/// a thread that loses its core stalls every barrier: the run loop (engine/threads.hpp) times
/// the step at several thread counts and uses the fastest.
struct Omp {
  template <class T>
  using vector = thrust::omp::vector<T>;
  static constexpr const char* name = "omp";
  static constexpr bool is_host = true;
  static auto policy() { return thrust::omp::par; }
  template <class F>
  static void for_each(std::size_t n, const F& f) {
    thrust::for_each_n(policy(), thrust::counting_iterator<std::uint32_t>(0), n, f);
  }
  static void synchronize() {}
  /// Threads of the next parallel regions (OpenMP's nthreads-var; OMP_NUM_THREADS sets the first).
  static int max_threads() { return omp_get_max_threads(); }
  static void set_threads(int k) { omp_set_num_threads(k); }
};
static_assert(Backend<Omp>);

}  // namespace icedem::backends
