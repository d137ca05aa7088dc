// Sums over a block of 256 threads in a fixed tree (warp shuffles, then the warps in order), so
// a scene's totals have the same bits every run on one card. Shared by the force blocks (their
// particles' fields) and the booking (the blocks' sums).
#pragma once

#include "dem/cuda/device_state.h"

namespace pdsim::cuda {

constexpr int kOwnFields = kSceneFields + 6;  // losses, elastic, then this particle's wall F, M

// The block's last stage of a sum: thread q < count adds field q's warp sums in warp order and
// writes the total to out[q]. The barriers on either side let the warps' sums in first and free
// the shared array afterwards (a persistent block sums several times).
template <int kWidth>
__device__ __forceinline__ void add_warp_sums(const double (&warp_sums)[kBlock / 32][kWidth], int count,
                                              double* out) {
  __syncthreads();
  if (static_cast<int>(threadIdx.x) < count) {
    double total = 0;
    for (int w = 0; w < kBlock / 32; ++w) total += warp_sums[w][threadIdx.x];
    out[threadIdx.x] = total;
  }
  __syncthreads();
}

// Sums every thread's fields [0, count) over the block in a fixed tree (warp shuffles, then the
// warps in order) and writes field q's total to out[q]. All fields share one barrier (and one
// more before returning, so the shared array can be reused).
template <class Value>
__device__ __forceinline__ void write_block_sums(Value value, int count, double* out) {
  __shared__ double warp_sums[kBlock / 32][kMaxFields];
  const int warp = threadIdx.x / 32, lane = threadIdx.x % 32;
#pragma unroll  // fixed field indices keep a thread's fields in registers, not local memory
  for (int q = 0; q < kMaxFields; ++q) {
    if (q >= count) break;
    double v = value(q);
    for (int off = 16; off > 0; off /= 2) v += __shfl_down_sync(0xffffffffu, v, off);
    if (lane == 0) warp_sums[warp][q] = v;
  }
  add_warp_sums(warp_sums, count, out);
}

constexpr int kTransposed = 16;  // kOwnFields padded to a power of two for warp_transposed_sum
static_assert(kOwnFields <= kTransposed, "a particle's fields must fit the transposing sum");

// Sums each of 16 fields over the warp in 16 shuffles instead of 16 x 5: each round halves the
// fields a lane carries, handing the half it gives up to its partner (a reduce-scatter).
// Afterwards lanes 2f and 2f + 1 both hold field f's warp total (a + b == b + a exactly). The
// order is fixed, so the bits are the same every run.
template <class W>
__device__ __forceinline__ W warp_transposed_sum(W (&v)[kTransposed], int lane) {
#pragma unroll
  for (int half = kTransposed / 2, off = 16; half >= 1; half /= 2, off /= 2) {
    const bool upper = (lane & off) != 0;
#pragma unroll
    for (int k = 0; k < half; ++k) {
      const W give = upper ? v[k] : v[k + half];
      const W keep = upper ? v[k + half] : v[k];
      v[k] = keep + __shfl_xor_sync(0xffffffffu, give, off);
    }
  }
  return v[0] + __shfl_xor_sync(0xffffffffu, v[0], 1);
}

// write_block_sums for a scene of one body, whose fields are a particle's own: the warp sums by
// warp_transposed_sum in the step's precision, then the warps in order in double.
template <class W>
__device__ __forceinline__ void write_block_sums_one_body(W (&v)[kTransposed], int count, double* out) {
  __shared__ double warp_sums[kBlock / 32][kTransposed];
  const int warp = threadIdx.x / 32, lane = threadIdx.x % 32;
  const W sum = warp_transposed_sum(v, lane);
  if ((lane & 1) == 0) warp_sums[warp][lane >> 1] = static_cast<double>(sum);
  add_warp_sums(warp_sums, count, out);
}

}  // namespace pdsim::cuda
