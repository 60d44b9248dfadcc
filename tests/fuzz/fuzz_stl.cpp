// SPDX-License-Identifier: MIT
// libFuzzer target: the STL reader (geometry::read_stl) on arbitrary bytes, ASCII or binary, and
// the mesh checks a hull read from a file goes through. A documented refusal (std::runtime_error
// naming the file) is an answer; anything else escaping, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_file.hpp"
#include "icedem/geometry/mesh_tools.hpp"
#include "icedem/geometry/stl.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = icedem::fuzz::write_input("stl", data, size);
  try {
    const auto mesh = icedem::geometry::read_stl(path);
    (void)icedem::geometry::is_closed(mesh);
    (void)icedem::geometry::signed_volume(mesh);
    (void)icedem::geometry::bounding_box(mesh);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
