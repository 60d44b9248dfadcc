// SPDX-License-Identifier: MIT
// The refusals of the scenarios' own checks (what no single range of io/params.hpp can express):
// a message built from text and numbers, thrown as io::ParameterError.
#pragma once

#include <concepts>
#include <cstdio>
#include <string>
#include <string_view>

#include "icedem/io/params.hpp"

namespace icedem::io {

/// x as a refusal prints it: printf's %.6g, six significant digits, the exponent form below 1e-4
/// and from 1e6 on (0.479149, 0.005, 2e+12, 4.29497e+09).
inline std::string message_number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

namespace detail {

inline void append_message_part(std::string& m, std::string_view text) { m += text; }
template <std::floating_point X>
void append_message_part(std::string& m, X x) {
  m += message_number(double(x));
}

}  // namespace detail

/// Refuses input that no single range can express: throws io::ParameterError with the message
/// of `parts` in order, text as it is and floating-point numbers as message_number writes them,
/// e.g. refuse("sheet_width = ", w, " m is narrower than the cone diameter ", d, " m; ...").
/// An integer is none of these and does not compile: write double(n) or std::to_string(n), the
/// text the message means.
template <class... Parts>
[[noreturn]] void refuse(const Parts&... parts) {
  std::string m;
  (detail::append_message_part(m, parts), ...);
  throw ParameterError(m);
}

}  // namespace icedem::io
