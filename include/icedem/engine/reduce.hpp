// SPDX-License-Identifier: MIT
// Deterministic reductions: the same summation order on every backend and thread count.
#pragma once

#include "icedem/core/macros.hpp"
#include "icedem/core/types.hpp"

namespace icedem::detail {

/// Elements summed sequentially by one thread. The tree shape depends only on n, never on the
/// backend or its thread count, so a sum on Omp equals Serial bit for bit (DESIGN.md sec. 5).
/// Small, because each level's time on a GPU is one thread's chain of dependent loads: chunks
/// of 256 took 0.54 ms for 183,310 elements (716 threads; ncu, H200), chunks of 16 give 16x the
/// threads and a 16x shorter chain for one more level or two.
inline constexpr Index reduce_chunk = 16;

template <class Value, class Source, class Op>
struct ChunkReduce {
  Source source;  // value of item k: source(k)
  Value* out;     // one partial per chunk
  Index n;
  Value identity;
  Op op;
  ICEDEM_HD void operator()(Index chunk) const {
    Value acc = identity;
    const Index end = (chunk + 1) * reduce_chunk < n ? (chunk + 1) * reduce_chunk : n;
    for (Index k = chunk * reduce_chunk; k < end; ++k) acc = op(acc, source(k));
    out[chunk] = acc;
  }
};

template <class Value>
struct ReadPartial {
  const Value* partial;
  ICEDEM_HD Value operator()(Index k) const { return partial[k]; }
};

/// Reduces source(0..n-1) with op in fixed chunks of reduce_chunk, level by level, and returns
/// the result on the host. `scratch` is a backend vector of Value reused between calls.
template <class Backend, class Value, class Source, class Op, class Scratch>
Value deterministic_reduce(Source source, Index n, Value identity, Op op, Scratch& scratch) {
  if (n == 0) return identity;
  Index chunks = (n + reduce_chunk - 1) / reduce_chunk;
  // Level sizes shrink by reduce_chunk; two buffers side by side in one scratch vector.
  const Index second = (chunks + reduce_chunk - 1) / reduce_chunk;
  if (scratch.size() < static_cast<std::size_t>(chunks + second)) scratch.resize(chunks + second);
  Value* a = thrust::raw_pointer_cast(scratch.data());
  Value* b = a + chunks;
  Backend::for_each(chunks, ChunkReduce<Value, Source, Op>{source, a, n, identity, op});
  while (chunks > 1) {
    const Index next = (chunks + reduce_chunk - 1) / reduce_chunk;
    Backend::for_each(next, ChunkReduce<Value, ReadPartial<Value>, Op>{ReadPartial<Value>{a}, b, chunks, identity, op});
    Value* t = a;
    a = b;
    b = t;
    chunks = next;
  }
  Backend::synchronize();
  // One element back to the host; thrust's copy handles device memory.
  Value result = scratch[static_cast<std::size_t>(a - thrust::raw_pointer_cast(scratch.data()))];
  return result;
}

struct Plus {
  template <class V>
  ICEDEM_HD V operator()(const V& a, const V& b) const {
    return a + b;
  }
};

}  // namespace icedem::detail
