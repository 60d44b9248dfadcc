// SPDX-License-Identifier: MIT
// CUDA backend: device memory and thrust::cuda::par_nosync. Include only from .cu files.
#pragma once

#if !defined(__CUDACC__)
#error "icedem/backends/cuda.hpp must be compiled by nvcc (a .cu file)"
#endif

#include <cuda_runtime.h>
#include <thrust/device_vector.h>
#include <thrust/system/cuda/execution_policy.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "icedem/backends/concepts.hpp"

namespace icedem::backends {

namespace cuda_detail {

/// Threads per block of every pass.
inline constexpr unsigned block_threads = 256;

/// Blocks of `block_threads` that a pass asks each multiprocessor to hold at once: a functor
/// may name it (`static constexpr int cuda_min_blocks`), which caps its registers at
/// 65536 / (256 * blocks) per thread (__launch_bounds__); 1 leaves the compiler free.
template <class F>
constexpr int min_blocks() {
  if constexpr (requires { F::cuda_min_blocks; })
    return F::cuda_min_blocks;
  else
    return 1;
}

template <int MinBlocks, class F>
__global__ void __launch_bounds__(block_threads, MinBlocks) for_each_kernel(const F f, std::uint32_t n) {
  const std::uint32_t i = blockIdx.x * block_threads + threadIdx.x;
  if (i < n) f(i);
}

}  // namespace cuda_detail

/// One CUDA device. Passes are queued without waiting (par_nosync); the step loop waits once
/// per step, where it reads the neighbour-rebuild flag back.
struct Cuda {
  template <class T>
  using vector = thrust::device_vector<T>;
  static constexpr const char* name = "cuda";
  static constexpr bool is_host = false;
  static auto policy() { return thrust::cuda::par_nosync; }
  /// One thread per index on the default stream (where par_nosync queues thrust's algorithms);
  /// a launch error is reported at once, an execution error at the next synchronisation.
  template <class F>
  static void for_each(std::size_t n, const F& f) {
    if (n == 0) return;
    if (n > 0xffffffffu)
      throw std::length_error("Cuda::for_each: " + std::to_string(n) + " indices exceed the 32-bit index");
    const auto blocks = static_cast<unsigned>((n + cuda_detail::block_threads - 1) / cuda_detail::block_threads);
    cuda_detail::for_each_kernel<cuda_detail::min_blocks<F>()>
        <<<blocks, cuda_detail::block_threads>>>(f, static_cast<std::uint32_t>(n));
    const cudaError_t err = cudaGetLastError();
    if (err != cudaSuccess) throw std::runtime_error(std::string("CUDA launch error: ") + cudaGetErrorString(err));
  }
  static void synchronize() {
    const cudaError_t err = cudaDeviceSynchronize();
    if (err != cudaSuccess) throw std::runtime_error(std::string("CUDA error: ") + cudaGetErrorString(err));
  }
};
static_assert(Backend<Cuda>);

}  // namespace icedem::backends
