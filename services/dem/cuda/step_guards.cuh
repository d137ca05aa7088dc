// Guard bookkeeping on the device: the first hit (lowest phase, then lowest storage index) wins,
// whatever the scheduling, so a stopped run reports the same particle every time.
#pragma once

#include "dem/core/guard_kind.h"
#include "dem/cuda/device_state.h"

namespace pdsim::cuda {

// The clock's counters (Control's steps, frame and evaluations) as a phase sees them. Graph
// kernels read them from Control as they start, and a step's last force block moves Control.
// The persistent kernel counts them in each block from the launch's values, so no step waits
// for its last block to move the clock (persistent_kernel.cu).
struct StepCount {
  unsigned long long steps;  // completed steps
  int frame;                 // the step's frame
  int evaluations;           // force evaluations before this one: their parity picks the buffers
  // The count q steps on (each step advances all three).
  __device__ __forceinline__ StepCount after(int q) const {
    return StepCount{steps + static_cast<unsigned long long>(q), frame + q, evaluations + q};
  }
};

__device__ __forceinline__ StepCount step_count(const Control* c) {
  return StepCount{c->steps, c->frame, c->evaluations};
}

__device__ __forceinline__ unsigned long long sequence(const StepCount& k, int phase) {
  return 8ull * k.steps + static_cast<unsigned long long>(phase);
}

// The neighbour list's staleness flag for the evaluation of count k (0 or 1).
__device__ __forceinline__ int& rebuild_flag(Control* c, const StepCount& k) {
  return c->rebuild[k.evaluations & 1];
}

// Scene `scene`'s own staleness flag for the evaluation of count k (DeviceState::scene_rebuild).
__device__ __forceinline__ int& scene_rebuild_flag(int* flags, int scenes, const StepCount& k, int scene) {
  return flags[(k.evaluations & 1) * scenes + scene];
}

// True when a guard tripped in an earlier kernel: later kernels leave the state alone.
__device__ __forceinline__ bool stopped(const Control* c, unsigned long long seq) {
  const unsigned long long key = c->guard_key;
  return key != kNoGuard && (key >> 24) < seq;
}

// Whether this step's rebuild phases run: the list is flagged stale and no guard of an earlier
// phase stopped the run (after one, a drift in the forces may still have flagged it, from a
// buffer that is never read again).
__device__ __forceinline__ bool rebuilding(Control* c, const StepCount& k) {
  return rebuild_flag(c, k) && !stopped(c, sequence(k, kPhaseForces));
}

template <class T>
__device__ __forceinline__ void record_guard(const DeviceState<T>& s, int i, unsigned long long seq,
                                             GuardKind kind, double value, int partner) {
  s.guard[i] = GuardRecord{static_cast<int>(kind), partner, value};
  atomicMin(&s.ctl->guard_key, (seq << 24) | static_cast<unsigned long long>(i));
}

// NaN and speed guards on the state after a kick (speed_limit2: the particle's cavity's); true
// when one tripped.
template <class T>
__device__ __forceinline__ bool motion_guard(const DeviceState<T>& s, int i, const V3<T>& x,
                                             const V3<T>& v, unsigned long long seq, T speed_limit2) {
  const T s2 = norm2(v);
  if (!isfinite(s2) || !isfinite(norm2(x))) {
    record_guard(s, i, seq, GuardKind::kNan, 0.0, 0);
    return true;
  }
  if (s2 > speed_limit2) {
    record_guard(s, i, seq, GuardKind::kSpeed, sqrt(static_cast<double>(s2)), 0);
    return true;
  }
  return false;
}

}  // namespace pdsim::cuda
