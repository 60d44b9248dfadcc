// SPDX-License-Identifier: MIT
// Serial host backend: thrust::cpp, the oracle every other backend is compared with.
#pragma once

#include <cstddef>
#include <cstdint>

#include <thrust/host_vector.h>
#include <thrust/system/cpp/execution_policy.h>

#include "icedem/backends/concepts.hpp"

namespace icedem::backends {

/// One host thread, thrust::cpp algorithms; defines the reference results.
struct Serial {
  template <class T>
  using vector = thrust::host_vector<T>;
  static constexpr const char* name = "serial";
  static constexpr bool is_host = true;
  static auto policy() { return thrust::cpp::par; }
  template <class F>
  static void for_each(std::size_t n, const F& f) {
    for (std::size_t i = 0; i < n; ++i) f(static_cast<std::uint32_t>(i));
  }
  static void synchronize() {}
};
static_assert(Backend<Serial>);

}  // namespace icedem::backends
