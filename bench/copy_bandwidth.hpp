// SPDX-License-Identifier: MIT
// The card's measured device-to-device copy bandwidth, beside which the CUDA benchmarks put
// their traffic (include from .cu files only).
#pragma once

#include <cstddef>

#include <cuda_runtime.h>

namespace icedem::bench {

/// Copy bandwidth (bytes read + written per second) of a 1 GiB device-to-device copy; 0 when
/// the card cannot hold two such buffers.
inline double copy_bandwidth() {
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

}  // namespace icedem::bench
