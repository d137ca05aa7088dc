// Velocity Verlet per particle, the same arithmetic as the CPU backend: half-kick, drift,
// predicted end-of-step velocities; the second half-kick is fused into the next step's drift.
// Device functions shared by the one-kernel-per-phase graph path and the persistent kernel.
#pragma once

#include "dem/cuda/ball.cuh"
#include "dem/cuda/step_guards.cuh"

namespace pdsim::cuda {

// Second half-kick of the previous step (when `complete_kick`), first half-kick, drift,
// predicted velocities, and the neighbour list's staleness flag.
template <class T>
__device__ __forceinline__ void drift_particle(const DeviceState<T>& s, int i, T dt, bool complete_kick) {
  if (s.cavity[i] < 0) return;
  const unsigned long long seq = sequence(s.ctl, kPhaseDrift);
  if (stopped(s.ctl, seq)) return;
  const T half = T(0.5) * dt;
  const V3<T> a = s.a[i];
  const Ball<T> ball = load_ball(&s.ball[i]);
  V3<T> v = s.v[i], x = ball.x;
  if (complete_kick) {
    v += a * half;
    if (motion_guard(s, i, x, v, seq)) {
      s.v[i] = v;
      return;
    }
  }
  v += a * half;
  x += v * dt;
  s.v[i] = v;
  store_ball(&s.ball[i], x, ball.r);
  s.v_pred[i] = v + a * half;
  if (s.rotation) {
    const V3<T> wd = s.wdot[i];
    V3<T> w = s.w[i];
    if (complete_kick) w += wd * half;
    w += wd * half;
    s.w[i] = w;
    s.w_pred[i] = w + wd * half;
  }
  if (s.grids[s.cavity[i]].active && norm2(V3d(x) - s.x_ref[i]) > s.half_skin2) s.ctl->rebuild = 1;
}

// The second half-kick alone (end of a piece), with the motion guards.
template <class T>
__device__ __forceinline__ void kick_particle(const DeviceState<T>& s, int i, T half) {
  if (s.cavity[i] < 0) return;
  const unsigned long long seq = sequence(s.ctl, kPhaseKick);
  if (stopped(s.ctl, seq)) return;
  const V3<T> v = s.v[i] + s.a[i] * half;
  s.v[i] = v;
  if (s.rotation) s.w[i] = s.w[i] + s.wdot[i] * half;
  motion_guard(s, i, s.ball[i].x, v, seq);
}

}  // namespace pdsim::cuda
