// The broadphase's kernels of the graph path (neighbor_phases.cuh), one thread per cell or
// particle; they return at once unless the list is stale, so they sit in every step of a graph.
// Also the re-sort's keys.
#include <algorithm>

#include "dem/cuda/grid_stride.cuh"
#include "dem/cuda/neighbor_phases.cuh"
#include "dem/cuda/precision_unit.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

// At most s.rebuild_blocks blocks, grid-stride: a list that is still fresh (most steps) costs one
// flag read per thread of a small grid, not of one thread per particle.
template <class T>
__global__ void clear_cells_kernel(DeviceState<T> s) {
  const StepCount k = step_count(s.ctl);
  if (rebuilding(s.ctl, k)) grid_stride(s.cells, [&](int c) { clear_cell(s, k, c); });
}

template <class T>
__global__ void bin_kernel(DeviceState<T> s, int buffer) {
  const StepCount k = step_count(s.ctl);
  if (rebuilding(s.ctl, k)) grid_stride(s.n, [&](int i) { bin_particle(s, k, i, buffer); });
}

template <class T>
__global__ void sort_cells_kernel(DeviceState<T> s) {
  const StepCount k = step_count(s.ctl);
  if (rebuilding(s.ctl, k)) grid_stride(s.cells, [&](int c) { sort_cell(s, k, c); });
}

template <class T>
__global__ void build_list_kernel(DeviceState<T> s, int buffer) {
  const StepCount k = step_count(s.ctl);
  if (rebuilding(s.ctl, k)) grid_stride(s.n, [&](int i) { build_list(s, k, i, buffer); });
}

template <class T>
__global__ void sort_keys_kernel(DeviceState<T> s, unsigned long long* keys, int* order) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= s.n) return;
  // Scene-major keys keep every particle (and the padding, last) inside its scene's blocks.
  const unsigned long long scene = static_cast<unsigned long long>(s.block_scene[i / kBlock]) << 32;
  unsigned long long cell = 0xffffffffull;
  if (s.cavity[i] >= 0) {
    const CavityGrid& g = s.grids[s.cavity[i]];
    cell = 0xfffffffeull;
    if (g.active) {
      int c[3];
      grid_coords(g, s.motion[0].ball[i].x, c);  // between pieces: buffer 0
      cell = static_cast<unsigned long long>(grid_cell_index(g, c));
    }
  }
  keys[i] = scene | cell;
  order[i] = i;
}

}  // namespace

template <class T>
void launch_rebuild(const DeviceState<T>& s, int buffer, cudaStream_t st) {
  const auto grid = [&](int count) { return std::min(grid_of(count), s.rebuild_blocks); };
  clear_cells_kernel<T><<<grid(s.cells), kBlock, 0, st>>>(s);
  bin_kernel<T><<<grid(s.n), kBlock, 0, st>>>(s, buffer);
  sort_cells_kernel<T><<<grid(s.cells), kBlock, 0, st>>>(s);
  build_list_kernel<T><<<grid(s.n), kBlock, 0, st>>>(s, buffer);
}

template <class T>
void launch_sort_keys(const DeviceState<T>& s, unsigned long long* keys, int* order, cudaStream_t st) {
  sort_keys_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s, keys, order);
}


template void launch_rebuild<Real>(const DeviceState<Real>&, int, cudaStream_t);
template void launch_sort_keys<Real>(const DeviceState<Real>&, unsigned long long*, int*, cudaStream_t);

}  // namespace pdsim::cuda
