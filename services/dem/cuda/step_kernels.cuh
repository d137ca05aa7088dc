// Driver functions of the CUDA backend's step (HOOMD style: plain functions taking the state,
// so host code never sees device code). Each enqueues on `stream`; none synchronises.
#pragma once

#include <cuda_runtime_api.h>

#include "dem/cuda/device_state.h"

namespace pdsim::cuda {

// A drift in a kernel of its own, in motion buffer 0 (a piece's first step, or every step without
// drift_in_forces): the second half-kick of the previous step (when `complete_kick`), the first
// half-kick, the drift, the predicted velocities, and the neighbour list's staleness check.
template <class T> void launch_drift(const DeviceState<T>& s, T dt, bool complete_kick, cudaStream_t st);
// Rebuilds the cell bins and the neighbour list from motion buffer `buffer` when a drift flagged
// it (no-ops otherwise).
template <class T> void launch_rebuild(const DeviceState<T>& s, int buffer, cudaStream_t st);
// Contact forces from motion buffer `buffer`, per-block sums of losses, elastic energy and wall
// wrenches, and then either the accelerations (stored) or, with `drift_next`, the next step's
// drift into the other buffer; then, per scene, the booking of wall work (trapezoid over
// book_dt), losses and wrenches, and the clock's move: the step counter (when `advance`), the
// frame and the history parity.
template <class T> void launch_forces(const DeviceState<T>& s, T dt, double book_dt, bool advance, int buffer,
                                      bool drift_next, cudaStream_t st);
// The second half-kick alone (end of a piece of `steps` steps), with the motion guards, into
// motion buffer 0.
template <class T> void launch_kick(const DeviceState<T>& s, T half_dt, int steps, cudaStream_t st);

// The persistent path: one cooperative kernel runs `steps` whole steps (drift, rebuild when
// stale, forces and booking, then the closing half-kick), the phases separated by grid-wide
// barriers instead of kernel boundaries. Only for states whose force blocks fit on the card at
// once: persistent_launch says how, with grid 0 when they do not fit.
struct PersistentLaunch {
  int grid = 0;           // blocks; 0: the scene runs on graphs
  int blocks_per_sm = 0;  // the kernel's register bound: 2, or 3 (float) for scenes too big for 2
};
template <class T> PersistentLaunch persistent_launch(const DeviceState<T>& s);
template <class T> void launch_persistent_steps(const DeviceState<T>& s, T dt, double book_dt, int steps,
                                                PersistentLaunch launch, cudaStream_t st);

// Re-sorting storage by cell: keys per particle (scene-major, padding last), then the order.
template <class T> void launch_sort_keys(const DeviceState<T>& s, unsigned long long* keys,
                                         int* order, cudaStream_t st);
// out[k * stride + q] = in[order[k] * stride + q], for `bytes`-sized elements.
void launch_gather(const void* in, void* out, const int* order, int n, int stride, int bytes,
                   cudaStream_t st);

}  // namespace pdsim::cuda

namespace pdsim::cuda {

// Stable radix sort of (key, order) pairs (CUB): temporary storage it needs for n pairs.
size_t cell_sort_temp_bytes(int n);
void launch_cell_sort(const unsigned long long* keys_in, unsigned long long* keys_out,
                      const int* order_in, int* order_out, int n, int end_bit, void* temp,
                      size_t temp_bytes, cudaStream_t st);

}  // namespace pdsim::cuda
