// Guard bookkeeping on the device: the first hit (lowest phase, then lowest storage index) wins,
// whatever the scheduling, so a stopped run reports the same particle every time.
#pragma once

#include "dem/core/guard_kind.h"
#include "dem/cuda/device_state.h"

namespace pdsim::cuda {

__device__ __forceinline__ unsigned long long sequence(const Control* c, int phase) {
  return 8ull * c->steps + static_cast<unsigned long long>(phase);
}

// The sequence of the next step's drift, from this step's forces (the drift in the forces).
__device__ __forceinline__ unsigned long long next_drift_sequence(unsigned long long forces_seq) {
  return forces_seq + 8 - kPhaseForces + kPhaseDrift;
}

// The neighbour list's staleness flag for evaluation `ahead` of the current one (0 or 1).
__device__ __forceinline__ int& rebuild_flag(Control* c, int ahead = 0) {
  return c->rebuild[(c->evaluations + ahead) & 1];
}

// True when a guard tripped in an earlier kernel: later kernels leave the state alone.
__device__ __forceinline__ bool stopped(const Control* c, unsigned long long seq) {
  const unsigned long long key = c->guard_key;
  return key != kNoGuard && (key >> 24) < seq;
}

// Whether this step's rebuild phases run: the list is flagged stale and no guard of an earlier
// phase stopped the run (after one, a drift in the forces may still have flagged it, from a
// buffer that is never read again).
__device__ __forceinline__ bool rebuilding(Control* c) {
  return rebuild_flag(c) && !stopped(c, sequence(c, kPhaseForces));
}

template <class T>
__device__ __forceinline__ void record_guard(const DeviceState<T>& s, int i, unsigned long long seq,
                                             GuardKind kind, double value, int partner) {
  s.guard[i] = GuardRecord{static_cast<int>(kind), partner, value};
  atomicMin(&s.ctl->guard_key, (seq << 24) | static_cast<unsigned long long>(i));
}

// NaN and speed guards on the state after a kick; true when one tripped.
template <class T>
__device__ __forceinline__ bool motion_guard(const DeviceState<T>& s, int i, const V3<T>& x,
                                             const V3<T>& v, unsigned long long seq) {
  const T s2 = norm2(v);
  if (!isfinite(s2) || !isfinite(norm2(x))) {
    record_guard(s, i, seq, GuardKind::kNan, 0.0, 0);
    return true;
  }
  if (s2 > s.cav_speed_limit2[s.cavity[i]]) {
    record_guard(s, i, seq, GuardKind::kSpeed, sqrt(static_cast<double>(s2)), 0);
    return true;
  }
  return false;
}

}  // namespace pdsim::cuda
