// SPDX-License-Identifier: MIT
// CUDA benchmark of the floating bonded slab, N = 1e4 .. 1e7, with the achieved fraction of
// the measured device-to-device copy bandwidth.
// usage: bonded_slab_cuda [max_elements=10000000] [steps=100]
#include <cstdlib>

#include "bonded_slab.hpp"
#include "copy_bandwidth.hpp"
#include "icedem/backends/cuda.hpp"

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 100;
  cudaDeviceProp prop{};
  cudaGetDeviceProperties(&prop, 0);
  const double bw = icedem::bench::copy_bandwidth();
  std::printf("device: %s, measured copy bandwidth %.0f GB/s\n", prop.name, bw / 1e9);
  icedem::bench::print_header();
  for (std::size_t n = 10000; n <= max_n; n *= 10) {
    const auto r = icedem::bench::run_slab<icedem::backends::Cuda>(n, steps);
    icedem::bench::print_row(r);
    std::printf("        achieved fraction of copy bandwidth: %.3f\n",
                r.modelled_bytes_per_step * r.steps / r.seconds / bw);
  }
}
