// SPDX-License-Identifier: MIT
// VTK frames (elements, bonds, walls) at an interval, as a probe.
#pragma once

#include <filesystem>
#include <optional>

#include "icedem/engine/run.hpp"
#include "icedem/io/frames.hpp"

namespace icedem::probes {

/// Writes a frame at the start and every `seconds` of simulated time into `dir`; none at all
/// when seconds = 0 (and the folder is not made).
struct Frames {
  std::filesystem::path dir;
  double seconds;
  std::optional<io::FrameWriter> writer;
  Frames(std::filesystem::path dir, double seconds) : dir(std::move(dir)), seconds(seconds) {
    if (seconds > 0) writer.emplace(this->dir);
  }
  double every() const { return seconds; }
  template <class Sim>
  void start(Sim& sim, const RunClock&) {
    if (writer) writer->write(sim);
  }
  template <class Sim>
  void sample(Sim& sim, const RunClock&) {
    writer->write(sim);
  }
};

}  // namespace icedem::probes
