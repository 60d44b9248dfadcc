// SPDX-License-Identifier: MIT
// Comma-separated lists of numbers in a text parameter (a study's thicknesses, speeds), each range checked.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "icedem/io/params.hpp"

namespace icedem::io {

/// The numbers of a comma-separated list (e.g. "0.1, 0.15,0.2"), in the order given; blanks and
/// tabs around an entry are ignored. Each entry must lie inside allowed, whose unit names the
/// entries' unit in messages ("m", "m/s"). Throws ParameterError naming the key, the list, the
/// entry and the allowed range for an empty, malformed, out-of-range or repeated entry: a
/// repeated entry would run the same case twice, and a study keys its runs by value.
inline std::vector<double> parse_list(const std::string& text, const std::string& key, const Range& allowed,
                                      const std::string& unit) {
  std::vector<double> out;
  auto fail = [&](const std::string& why) {
    throw ParameterError("parameter " + key + " = \"" + text + "\": " + why + "; allowed: numbers in " +
                         allowed.to_string(unit) + " separated by commas");
  };
  std::stringstream ss(text);
  std::size_t n = 0;
  for (std::string item; std::getline(ss, item, ',');) {
    ++n;
    const auto a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    const std::string_view t =
        a == std::string::npos ? std::string_view{} : std::string_view(item).substr(a, b - a + 1);
    if (t.empty()) fail("entry " + std::to_string(n) + " is empty");
    double x = 0;
    // from_chars, not stod: no locale, and the whole entry must be the number ("0.1m" is refused).
    const auto res = std::from_chars(t.data(), t.data() + t.size(), x);
    if (res.ec != std::errc{} || res.ptr != t.data() + t.size())
      fail("entry \"" + std::string(t) + "\" is not a number");
    if (!allowed.contains(x)) fail("entry " + std::string(t) + " is out of range");
    if (std::find(out.begin(), out.end(), x) != out.end()) fail("entry " + std::string(t) + " is given twice");
    out.push_back(x);
  }
  // getline yields no item for a trailing comma or an empty text: refused here, not silently dropped.
  if (text.empty() || text.back() == ',') fail(out.empty() ? "no entry" : "the list ends with an empty entry");
  return out;
}

}  // namespace icedem::io
