// SPDX-License-Identifier: MIT
// libFuzzer target: the command-line parser (io::parse_args) of the cone's and the ship's
// parameters, the input's lines as arguments (those naming a config file are left out: the config
// target reads files). A refusal (io::ParameterError naming the key) is an answer; anything else
// escaping, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "icedem/io/params.hpp"
#include "icedem/scenarios/level_ice_cone.hpp"
#include "icedem/scenarios/ship_level_ice.hpp"

template <class P>
static void parse(const std::vector<std::string>& args) {
  P p;
  try {
    if (icedem::io::parse_args(p, args) == icedem::io::ParseOutcome::run) icedem::io::validate(p);
  } catch (const icedem::io::ParameterError&) {
  }
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string a;
  for (std::size_t i = 0; i <= size && args.size() < 64; ++i) {
    if (i == size || data[i] == '\n') {
      if (a.find("config") == std::string::npos) args.push_back(a);
      a.clear();
    } else {
      a.push_back(char(data[i]));
    }
  }
  parse<icedem::scenarios::LevelIceCone::Params>(args);
  parse<icedem::scenarios::ShipLevelIce::Params>(args);
  return 0;
}
