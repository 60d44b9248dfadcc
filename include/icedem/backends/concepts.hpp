// SPDX-License-Identifier: MIT
// Contract of an execution backend: a container template and an execution policy.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>

#include "icedem/core/macros.hpp"

namespace icedem::backends {

namespace detail {
/// A pass that does nothing: the concept only asks that for_each accepts a functor of an index.
struct IndexSink {
  ICEDEM_HD void operator()(std::uint32_t) const {}
};
}  // namespace detail

/// A Backend names its container (`vector<T>`) and returns the Thrust execution policy that
/// every algorithm of a step receives explicitly; `for_each(n, f)` calls f(i) for i in [0, n)
/// (the passes of a step); `synchronize()` waits for every queued pass (results read back).
template <class B>
concept Backend = requires {
  typename B::template vector<double>;
  { B::name } -> std::convertible_to<const char*>;
  B::policy();
  B::for_each(std::size_t{1}, detail::IndexSink{});
  B::synchronize();
};

}  // namespace icedem::backends
