// SPDX-License-Identifier: MIT
// The fuzz targets' one helper: the readers under test take a path, so each input is written to
// a file of its own in a RAM folder first (/dev/shm where there is one).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace icedem::fuzz {

/// Writes the input to <tmp>/icedem-fuzz-<pid>-<name> and returns the path.
inline std::string write_input(const char* name, const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path dir = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  const std::string path = (dir / ("icedem-fuzz-" + std::to_string(::getpid()) + "-" + name)).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::logic_error("fuzz harness: cannot write " + path);
  return path;
}

}  // namespace icedem::fuzz
