// SPDX-License-Identifier: MIT
// The ship tests' CI-sized model hull and a file reader, shared by their files.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "icedem/scenarios/ship.hpp"

namespace icedem::test {

/// The CI model hull: 1 m long, 0.2 m beam, 0.1 m draft, 0.2 m deep, a 0.2 m bow of 6 stations
/// ahead of a 0.5 m parallel midbody.
inline void ci_hull(scenarios::ship::Hull& hull) {
  hull.form.length = 1.0;
  hull.form.beam = 0.2;
  hull.form.draft = 0.1;
  hull.form.depth = 0.2;
  hull.form.bow_length = 0.2;
  hull.form.parallel_length = 0.5;
  hull.form.bow_segments = 6;
}

/// A file's bytes.
inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace icedem::test
