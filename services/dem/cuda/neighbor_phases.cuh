// The broadphase per cell and per particle: fixed-capacity cell bins (atomic placement, then
// each cell's slots sorted so the order does not depend on scheduling), then a full Verlet list
// with the CPU backend's skin, scanned in the CPU's cell order. Each does nothing unless the
// drift flagged the list as stale. Device functions shared by the graph path's kernels and the
// persistent kernel; the four run in this order, each after the previous one has finished.
// `buffer`: the motion buffer the coming forces read (Motion).
#pragma once

#include "dem/cuda/ball.cuh"
#include "dem/cuda/step_guards.cuh"

namespace pdsim::cuda {

template <class T>
__device__ __forceinline__ void clear_cell(const DeviceState<T>& s, const StepCount& k, int c) {
  if (rebuilding(s.ctl, k)) s.cell_count[c] = 0;
}

template <class T>
__device__ __forceinline__ void bin_particle(const DeviceState<T>& s, const StepCount& k, int i, int buffer) {
  if (!rebuilding(s.ctl, k) || s.cavity[i] < 0) return;
  const CavityGrid& g = s.grids[s.cavity[i]];
  if (!g.active) return;
  int c[3];
  grid_coords(g, s.motion[buffer].ball[i].x, c);
  const int cell = grid_cell_index(g, c);
  const int slot = atomicAdd(&s.cell_count[cell], 1);
  if (slot < s.cell_cap)
    s.cell_slots[cell * s.cell_cap + slot] = i;
  else if (slot == s.cell_cap)
    record_guard(s, i, sequence(k, kPhaseForces), GuardKind::kCellFull, slot + 1.0, 0);
}

template <class T>
__device__ __forceinline__ void sort_cell(const DeviceState<T>& s, const StepCount& k, int c) {
  if (!rebuilding(s.ctl, k)) return;
  int* slot = s.cell_slots + c * s.cell_cap;
  const int count = min(s.cell_count[c], s.cell_cap);
  for (int m = 1; m < count; ++m) {  // insertion sort: a cell holds a handful of particles
    const int v = slot[m];
    int q = m - 1;
    for (; q >= 0 && slot[q] > v; --q) slot[q + 1] = slot[q];
    slot[q + 1] = v;
  }
}

// Only the lists of the scenes flagged stale (the bins above are every scene's: cheap, and read
// only here).
template <class T>
__device__ __forceinline__ void build_list(const DeviceState<T>& s, const StepCount& k, int i, int buffer) {
  if (!rebuilding(s.ctl, k) || s.cavity[i] < 0) return;
  if (!scene_rebuild_flag(s.scene_rebuild, s.scenes, k, s.block_scene[i / kBlock])) return;
  const Ball<T>* balls = s.motion[buffer].ball;
  const Ball<T> bi = load_ball(&balls[i]);
  const V3<T> xi = bi.x;
  s.x_ref[i] = V3d(xi);
  const CavityGrid& g = s.grids[s.cavity[i]];
  int count = 0;
  if (g.active) {
    int c[3];
    grid_coords(g, xi, c);
    const T ri = bi.r;
    for (int z = max(c[2] - 1, 0); z <= min(c[2] + 1, g.n[2] - 1); ++z)
      for (int y = max(c[1] - 1, 0); y <= min(c[1] + 1, g.n[1] - 1); ++y)
        for (int x = max(c[0] - 1, 0); x <= min(c[0] + 1, g.n[0] - 1); ++x) {
          const int q[3] = {x, y, z};
          const int cell = grid_cell_index(g, q);
          const int* slot = s.cell_slots + cell * s.cell_cap;
          const int in_cell = min(s.cell_count[cell], s.cell_cap);
          for (int e = 0; e < in_cell; ++e) {
            const int j = slot[e];
            if (j == i) continue;
            const Ball<T> bj = load_ball(&balls[j]);
            const double reach = static_cast<double>(ri + bj.r) + s.skin;
            if (norm2(V3d(xi) - V3d(bj.x)) >= reach * reach) continue;
            if (count < s.nbr_cap) s.nbr[count * s.n + i] = j;
            ++count;
          }
        }
  }
  if (count > s.nbr_cap)
    record_guard(s, i, sequence(k, kPhaseForces), GuardKind::kNeighbors, count, 0);
  s.nbr_count[i] = min(count, s.nbr_cap);
}

}  // namespace pdsim::cuda
