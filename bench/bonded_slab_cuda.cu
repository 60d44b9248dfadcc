// SPDX-License-Identifier: MIT
// CUDA benchmark of the floating bonded slab, N = 1e4 .. 1e7, with the achieved fraction of
// the measured device-to-device copy bandwidth.
// usage: bonded_slab_cuda [max_elements=10000000] [steps=100]
#include <cstdlib>

#include "bonded_slab.hpp"
#include "icedem/backends/cuda.hpp"

namespace {
/// Copy bandwidth (bytes read + written per second) of a 1 GiB device-to-device copy.
double copy_bandwidth() {
  const std::size_t bytes = std::size_t(1) << 30;
  void *a = nullptr, *b = nullptr;
  if (cudaMalloc(&a, bytes) != cudaSuccess || cudaMalloc(&b, bytes) != cudaSuccess) return 0;
  cudaMemset(a, 1, bytes);
  cudaEvent_t e0, e1;
  cudaEventCreate(&e0);
  cudaEventCreate(&e1);
  cudaMemcpy(b, a, bytes, cudaMemcpyDeviceToDevice);
  cudaEventRecord(e0);
  const int reps = 10;
  for (int k = 0; k < reps; ++k) cudaMemcpy(b, a, bytes, cudaMemcpyDeviceToDevice);
  cudaEventRecord(e1);
  cudaEventSynchronize(e1);
  float ms = 0;
  cudaEventElapsedTime(&ms, e0, e1);
  cudaFree(a);
  cudaFree(b);
  return 2.0 * bytes * reps / (ms * 1e-3);
}
}  // namespace

int main(int argc, char** argv) {
  const std::size_t max_n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10000000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 100;
  cudaDeviceProp prop{};
  cudaGetDeviceProperties(&prop, 0);
  const double bw = copy_bandwidth();
  std::printf("device: %s, measured copy bandwidth %.0f GB/s\n", prop.name, bw / 1e9);
  icedem::bench::print_header();
  for (std::size_t n = 10000; n <= max_n; n *= 10) {
    const auto r = icedem::bench::run_slab<icedem::backends::Cuda>(n, steps);
    icedem::bench::print_row(r);
    std::printf("        achieved fraction of copy bandwidth: %.3f\n",
                r.modelled_bytes_per_step * r.steps / r.seconds / bw);
  }
}
