// SPDX-License-Identifier: MIT
// A random packing kept in the cache reads back bit for bit as the one its parameters make.
#include <doctest/doctest.h>

#include <filesystem>

#include "icedem/scenarios/specimen.hpp"

TEST_CASE(
    "packing cache: a random packing read back equals the generated one bit for bit, another seed does not match it") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "icedem_packing_cache_test";
  fs::remove_all(dir);
  icedem::scenarios::PackingParams p;
  p.packing = "random";
  p.max_sweeps = 50;
  const auto fresh = icedem::scenarios::make_specimen({0, 0, 0}, {0.2, 0.1, 0.06}, 0.02, p);
  p.cache = dir.string();
  const auto written = icedem::scenarios::make_specimen({0, 0, 0}, {0.2, 0.1, 0.06}, 0.02, p);
  REQUIRE(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1);
  const auto read = icedem::scenarios::make_specimen({0, 0, 0}, {0.2, 0.1, 0.06}, 0.02, p);
  CHECK(read.method.find("read from") != std::string::npos);
  REQUIRE(read.size() == fresh.size());
  bool same = written.size() == fresh.size();
  for (std::size_t k = 0; k < fresh.size(); ++k)
    same = same && read.x[k].x == fresh.x[k].x && read.x[k].y == fresh.x[k].y && read.x[k].z == fresh.x[k].z &&
           read.radius[k] == fresh.radius[k];
  CHECK(same);
  CHECK(read.solid_fraction == fresh.solid_fraction);
  CHECK(read.sweeps == fresh.sweeps);
  p.seed = 2;  // another packing: another file
  (void)icedem::scenarios::make_specimen({0, 0, 0}, {0.2, 0.1, 0.06}, 0.02, p);
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 2);
  fs::remove_all(dir);
}
