// Re-sorting storage by cell (every hundred steps, for locality): CUB's stable radix sort.
#include <cub/device/device_radix_sort.cuh>

#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {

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

}  // namespace pdsim::cuda
