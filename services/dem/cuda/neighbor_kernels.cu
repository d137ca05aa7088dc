// The broadphase on the device: fixed-capacity cell bins (atomic placement, then each cell's
// slots sorted so the order does not depend on scheduling), then a full Verlet list with the
// CPU backend's skin, scanned in the CPU's cell order. All kernels return at once unless the
// drift flagged the list as stale, so they can sit in every step of a CUDA graph.
#include "dem/cuda/device_buffer.h"
#include "dem/cuda/step_guards.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

template <class T>
__global__ void clear_cells_kernel(DeviceState<T> s) {
  const int c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c < s.cells && s.ctl->rebuild) s.cell_count[c] = 0;
}

template <class T>
__global__ void bin_kernel(DeviceState<T> s) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= s.n || !s.ctl->rebuild || s.cavity[i] < 0) return;
  const CavityGrid& g = s.grids[s.cavity[i]];
  if (!g.active) return;
  int c[3];
  grid_coords(g, s.x[i], c);
  const int cell = grid_cell_index(g, c);
  const int k = atomicAdd(&s.cell_count[cell], 1);
  if (k < s.cell_cap)
    s.cell_slots[cell * s.cell_cap + k] = i;
  else if (k == s.cell_cap)
    record_guard(s, i, sequence(s.ctl, kPhaseForces), GuardKind::kCellFull, k + 1.0, 0);
}

template <class T>
__global__ void sort_cells_kernel(DeviceState<T> s) {
  const int c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= s.cells || !s.ctl->rebuild) return;
  int* slot = s.cell_slots + c * s.cell_cap;
  const int count = min(s.cell_count[c], s.cell_cap);
  for (int k = 1; k < count; ++k) {  // insertion sort: a cell holds a handful of particles
    const int v = slot[k];
    int q = k - 1;
    for (; q >= 0 && slot[q] > v; --q) slot[q + 1] = slot[q];
    slot[q + 1] = v;
  }
}

template <class T>
__global__ void build_list_kernel(DeviceState<T> s) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= s.n || !s.ctl->rebuild || s.cavity[i] < 0) return;
  const V3<T> xi = s.x[i];
  s.x_ref[i] = V3d(xi);
  const CavityGrid& g = s.grids[s.cavity[i]];
  int count = 0;
  if (g.active) {
    int c[3];
    grid_coords(g, xi, c);
    const T ri = s.radius[i];
    for (int z = max(c[2] - 1, 0); z <= min(c[2] + 1, g.n[2] - 1); ++z)
      for (int y = max(c[1] - 1, 0); y <= min(c[1] + 1, g.n[1] - 1); ++y)
        for (int x = max(c[0] - 1, 0); x <= min(c[0] + 1, g.n[0] - 1); ++x) {
          const int q[3] = {x, y, z};
          const int cell = grid_cell_index(g, q);
          const int* slot = s.cell_slots + cell * s.cell_cap;
          const int in_cell = min(s.cell_count[cell], s.cell_cap);
          for (int k = 0; k < in_cell; ++k) {
            const int j = slot[k];
            if (j == i) continue;
            const double reach = static_cast<double>(ri + s.radius[j]) + s.skin;
            if (norm2(V3d(xi) - V3d(s.x[j])) >= reach * reach) continue;
            if (count < s.nbr_cap) s.nbr[count * s.n + i] = j;
            ++count;
          }
        }
  }
  if (count > s.nbr_cap)
    record_guard(s, i, sequence(s.ctl, kPhaseForces), GuardKind::kNeighbors, count, 0);
  s.nbr_count[i] = min(count, s.nbr_cap);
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
      grid_coords(g, s.x[i], c);
      cell = static_cast<unsigned long long>(grid_cell_index(g, c));
    }
  }
  keys[i] = scene | cell;
  order[i] = i;
}

// Copies the drift's staleness flag into the step's conditional node (one thread).
__global__ void decide_rebuild_kernel(const Control* c, cudaGraphConditionalHandle handle) {
  cudaGraphSetConditional(handle, c->rebuild ? 1u : 0u);
}

__global__ void gather_kernel(const unsigned* in, unsigned* out, const int* order, int n, int words) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= n) return;
  const unsigned* from = in + static_cast<size_t>(order[k]) * words;
  unsigned* to = out + static_cast<size_t>(k) * words;
  for (int q = 0; q < words; ++q) to[q] = from[q];
}

int grid_of(int n) { return (n + kBlock - 1) / kBlock; }

}  // namespace

template <class T>
void launch_rebuild(const DeviceState<T>& s, cudaStream_t st) {
  clear_cells_kernel<T><<<grid_of(s.cells), kBlock, 0, st>>>(s);
  bin_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s);
  sort_cells_kernel<T><<<grid_of(s.cells), kBlock, 0, st>>>(s);
  build_list_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s);
}

cudaGraph_t capture_rebuild_if_stale(const Control* ctl, cudaStream_t st) {
  cudaStreamCaptureStatus status;
  cudaGraph_t graph = nullptr;
  check(cudaStreamGetCaptureInfo(st, &status, nullptr, &graph), "capturing the rebuild test");
  cudaGraphConditionalHandle handle;
  check(cudaGraphConditionalHandleCreate(&handle, graph, 0, 0), "creating the rebuild condition");
  decide_rebuild_kernel<<<1, 1, 0, st>>>(ctl, handle);
  const cudaGraphNode_t* deps = nullptr;
  const cudaGraphEdgeData* edges = nullptr;
  size_t count = 0;
  check(cudaStreamGetCaptureInfo(st, &status, nullptr, &graph, &deps, &edges, &count), "capturing the rebuild test");
  cudaGraphNodeParams p{};
  p.type = cudaGraphNodeTypeConditional;
  p.conditional.handle = handle;
  p.conditional.type = cudaGraphCondTypeIf;
  p.conditional.size = 1;
  cudaGraphNode_t node;
  check(cudaGraphAddNode(&node, graph, deps, edges, count, &p), "adding the rebuild node");
  check(cudaStreamUpdateCaptureDependencies(st, &node, nullptr, 1, cudaStreamSetCaptureDependencies),
        "capturing after the rebuild node");
  return p.conditional.phGraph_out[0];
}

template <class T>
void launch_sort_keys(const DeviceState<T>& s, unsigned long long* keys, int* order, cudaStream_t st) {
  sort_keys_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s, keys, order);
}

void launch_gather(const void* in, void* out, const int* order, int n, int stride, int bytes,
                   cudaStream_t st) {
  gather_kernel<<<grid_of(n), kBlock, 0, st>>>(static_cast<const unsigned*>(in),
                                               static_cast<unsigned*>(out), order, n,
                                               stride * bytes / 4);
}

template void launch_rebuild<float>(const DeviceState<float>&, cudaStream_t);
template void launch_rebuild<double>(const DeviceState<double>&, cudaStream_t);
template void launch_sort_keys<float>(const DeviceState<float>&, unsigned long long*, int*, cudaStream_t);
template void launch_sort_keys<double>(const DeviceState<double>&, unsigned long long*, int*, cudaStream_t);

}  // namespace pdsim::cuda
