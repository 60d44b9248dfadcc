// SPDX-License-Identifier: MIT
// CUDA benchmark of the floating, colliding floe field, N = 1e4 .. 1e6 floes (the floe field's
// cap, geometry::FloeFieldParams::max_seeds), with the card and its measured copy bandwidth.
// usage: floe_field_cuda [max_floes=1000000] [steps=200]
#include <cstdlib>

#include "copy_bandwidth.hpp"
#include "floe_field.hpp"
#include "icedem/backends/cuda.hpp"

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 200;
  cudaDeviceProp prop{};
  cudaGetDeviceProperties(&prop, 0);
  std::printf("device: %s, measured copy bandwidth %.0f GB/s\n", prop.name, icedem::bench::copy_bandwidth() / 1e9);
  icedem::bench::print_header();
  bool ok = true;
  for (std::size_t n = 10000; n <= max_n; n *= 10) {
    const auto r = icedem::bench::run_floe_field<icedem::backends::Cuda>(n, steps);
    icedem::bench::print_row(r);
    ok = ok && r.ok;
  }
  return ok ? 0 : 1;
}
