// SPDX-License-Identifier: MIT
// Where a step's time goes, pass by pass (issue 14: the benchmarks' time split per pass), on any
// backend, without a profiler (the GPU machines do not always have hardware counters). Opt-in:
// while it is on, each timed pass waits for the backend before and after it, which serialises
// what would overlap (on CUDA: a launch behind the previous kernel), so a timed run is slower
// than an untimed one. Read its split, not its total.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <unordered_map>
#include <utility>
#include <vector>

#if __has_include(<cxxabi.h>)
#include <cxxabi.h>
#endif

namespace icedem {

/// Wall time of one pass (a functor launched over elements, pairs or bonds) or one phase of
/// the step (a neighbour rebuild with its sorts and scans), summed over the timed steps.
struct PassTime {
  std::string name;
  std::uint64_t calls = 0;
  double seconds = 0;
};

namespace detail {

/// A functor type's name without namespaces and template arguments ("BondPass").
inline std::string pass_name(const std::type_info& type) {
  std::string s = type.name();
#if __has_include(<cxxabi.h>)
  int status = 0;
  char* d = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  if (status == 0 && d) s = d;
  std::free(d);
#endif
  s = s.substr(0, s.find('<'));
  const auto colon = s.rfind("::");
  return colon == std::string::npos ? s : s.substr(colon + 2);
}

class PassClock {
 public:
  /// Switches timing on or off and forgets what was timed.
  void enable(bool on) {
    on_ = on;
    entries_.clear();
    index_.clear();
    phases_.clear();
  }
  /// In first-timed order.
  const std::vector<PassTime>& entries() const { return entries_; }

  /// Runs body, timed under the name of functor type F when on. Inside a phase() a pass is
  /// counted in the phase, not on its own.
  template <class Backend, class F, class Body>
  void pass(Body&& body) {
    if (!on_ || depth_ > 0) {
      body();
      return;
    }
    const double s = timed<Backend>(body);
    const auto slot = index_.try_emplace(std::type_index(typeid(F)), entries_.size());
    add(
        slot.first->second, slot.second, [] { return pass_name(typeid(F)); }, s);
  }
  /// Runs body, timed as one entry called `name` (a string literal) when on.
  template <class Backend, class Body>
  void phase(const char* name, Body&& body) {
    if (!on_ || depth_ > 0) {
      body();
      return;
    }
    ++depth_;
    double s = 0;
    try {
      s = timed<Backend>(body);
    } catch (...) {
      --depth_;
      throw;
    }
    --depth_;
    const auto slot = phases_.try_emplace(name, entries_.size());
    add(
        slot.first->second, slot.second, [name] { return std::string(name); }, s);
  }

 private:
  /// Seconds of body, the backend idle before and after it.
  template <class Backend, class Body>
  static double timed(Body& body) {
    Backend::synchronize();
    const auto t0 = std::chrono::steady_clock::now();
    body();
    Backend::synchronize();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  template <class Name>
  void add(std::size_t at, bool is_new, Name&& name, double seconds) {
    if (is_new) entries_.push_back({name(), 0, 0});
    ++entries_[at].calls;
    entries_[at].seconds += seconds;
  }

  bool on_ = false;
  int depth_ = 0;
  std::vector<PassTime> entries_;
  std::unordered_map<std::type_index, std::size_t> index_;
  std::unordered_map<const char*, std::size_t> phases_;  // by the literal's address
};

}  // namespace detail
}  // namespace icedem
