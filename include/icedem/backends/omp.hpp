// SPDX-License-Identifier: MIT
// OpenMP host backend: thrust::omp over host memory. Needs the icedem::omp target.
#pragma once

#include <cstddef>
#include <cstdint>

#include <thrust/for_each.h>
#include <thrust/iterator/counting_iterator.h>
#include <thrust/system/omp/execution_policy.h>
#include <thrust/system/omp/vector.h>

#include "icedem/backends/concepts.hpp"

namespace icedem::backends {

/// All host cores through OpenMP. Every pass writes each output once from one thread, and
/// reductions use fixed-size chunks (engine/reduce.hpp), so results equal Serial bit for bit.
/// A step has several short parallel regions: on a shared host set OMP_WAIT_POLICY=passive,
/// since a spinning thread that loses its core stalls every barrier (measured 4-40x slower).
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
};
static_assert(Backend<Omp>);

}  // namespace icedem::backends
