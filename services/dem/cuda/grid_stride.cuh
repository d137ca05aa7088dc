// Grids of the graph path's one-thread-per-item kernels, and grid-stride loops: every thread of
// the grid calls `each(k)` for its share of k in [0, count).
#pragma once

#include "dem/cuda/device_state.h"

namespace pdsim::cuda {

// Blocks of kBlock threads that cover n items.
inline int grid_of(int n) { return (n + kBlock - 1) / kBlock; }

template <class Each>
__device__ __forceinline__ void grid_stride(int count, Each each) {
  for (int k = static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x); k < count;
       k += static_cast<int>(gridDim.x * blockDim.x))
    each(k);
}

}  // namespace pdsim::cuda
