// SPDX-License-Identifier: MIT
// libFuzzer target: the config-file reader (--config=FILE of io::parse_args) of the cone's and the
// ship's parameters on arbitrary bytes. A refusal (io::ParameterError naming the file, the line
// and the key) is an answer; anything else escaping, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_file.hpp"
#include "icedem/io/params.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"
#include "icedem/scenarios/ship_level_ice.hpp"

template <class P>
static void parse(const std::string& path) {
  P p;
  try {
    if (icedem::io::parse_args(p, {"--config=" + path}) == icedem::io::ParseOutcome::run) icedem::io::validate(p);
  } catch (const icedem::io::ParameterError&) {
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = icedem::fuzz::write_input("cfg", data, size);
  parse<icedem::scenarios::LevelIceCone::Params>(path);
  parse<icedem::scenarios::ShipLevelIce::Params>(path);
  return 0;
}
