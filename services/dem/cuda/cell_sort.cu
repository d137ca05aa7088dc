// Re-sorting storage by cell (for locality): CUB's stable radix sort of the keys, then the gather
// of each array in the new order. Compiled once: nothing here depends on the step's precision.
#include <cub/device/device_radix_sort.cuh>

#include "dem/cuda/grid_stride.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

__global__ void gather_kernel(const unsigned* in, unsigned* out, const int* order, int n, int words) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  const unsigned* from = in + static_cast<size_t>(order[k]) * words;
  unsigned* to = out + static_cast<size_t>(k) * words;
  for (int q = 0; q < words; ++q) to[q] = from[q];
}

}  // namespace

size_t cell_sort_temp_bytes(int n) {
  size_t bytes = 0;
  cub::DeviceRadixSort::SortPairs(nullptr, bytes, static_cast<const unsigned long long*>(nullptr),
                                  static_cast<unsigned long long*>(nullptr),
                                  static_cast<const int*>(nullptr), static_cast<int*>(nullptr), n);
  return bytes;
}

void launch_cell_sort(const unsigned long long* keys_in, unsigned long long* keys_out,
                      const int* order_in, int* order_out, int n, int end_bit, void* temp,
                      size_t temp_bytes, cudaStream_t st) {
  cub::DeviceRadixSort::SortPairs(temp, temp_bytes, keys_in, keys_out, order_in, order_out, n, 0,
                                  end_bit, st);
}

void launch_gather(const void* in, void* out, const int* order, int n, int stride, int bytes,
                   cudaStream_t st) {
  gather_kernel<<<grid_of(n), kBlock, 0, st>>>(static_cast<const unsigned*>(in),
                                               static_cast<unsigned*>(out), order, n,
                                               stride * bytes / 4);
}

}  // namespace pdsim::cuda
