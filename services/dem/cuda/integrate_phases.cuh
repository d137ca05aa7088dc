// Velocity Verlet per particle, the same arithmetic as the CPU backend: half-kick, drift,
// predicted end-of-step velocities; the second half-kick is fused into the next step's drift.
// A piece's first step drifts in a phase of its own. With DeviceState::drift_in_forces every later
// step's drift runs in the forces phase before it, each particle right after its own forces,
// from one motion buffer into the other (Motion); without, each step drifts in a phase of its
// own, in buffer 0. Device functions shared by the graph path and the persistent kernel.
#pragma once

#include "dem/cuda/ball.cuh"
#include "dem/cuda/step_guards.cuh"
#include "dem/physics/compensated.h"

namespace pdsim::cuda {

// Particle i's motion from buffer `from` to `to` as it stands (a stopped particle keeps its place).
template <class T>
__device__ __forceinline__ void copy_motion(const DeviceState<T>& s, const Motion<T>& from, const Motion<T>& to, int i) {
  to.ball[i] = from.ball[i];
  if constexpr (kCarriesLowPart<T>) to.low[i] = from.low[i];
  to.v[i] = from.v[i];
  to.v_pred[i] = from.v_pred[i];
  if (s.rotation) {
    to.w[i] = from.w[i];
    to.w_pred[i] = from.w_pred[i];
  }
}

// What a drift reads besides the accelerations: the grain's ball and velocities in the buffer it
// drifts from, its cavity's speed limit and list grid, and the list's reference position.
template <class T>
struct DriftInputs {
  Ball<T> ball;
  V3<T> v, w;  // w: with rotation
  T speed_limit2;
  bool searched;
  V3d ref;
};

// Loaded together: loaded where they are used, they made a chain of loads (the cavity, then its
// limit or grid) in the guard and after the stores, at the end of each grain's step.
template <class T>
__device__ __forceinline__ DriftInputs<T> drift_inputs(const DeviceState<T>& s, int i, const Motion<T>& from) {
  const int c = s.cavity[i];
  DriftInputs<T> in;
  in.speed_limit2 = s.cav_speed_limit2[c];
  in.searched = s.grids[c].active;
  in.ref = s.x_ref[i];
  in.ball = load_ball(&from.ball[i]);
  in.v = from.v[i];
  if (s.rotation) in.w = from.w[i];
  return in;
}

// Second half-kick of the previous step (when `complete_kick`), first half-kick, drift and
// predicted velocities of particle i, whose accelerations are a and wd, from buffer `from` into
// `to` (the same buffer for a piece's first step), `in` read from `from`; then the staleness flag
// of the drifted step's evaluation. `drifted`: the clock at the drifted step.
template <class T>
__device__ __forceinline__ void drift_motion(const DeviceState<T>& s, int i, T dt, bool complete_kick, const V3<T>& a,
                                             const V3<T>& wd, const Motion<T>& from, const Motion<T>& to,
                                             const StepCount& drifted, const DriftInputs<T>& in) {
  const unsigned long long seq = sequence(drifted, kPhaseDrift);
  const T half = T(0.5) * dt;
  V3<T> v = in.v, x = in.ball.x;
  if (complete_kick) {
    v += a * half;
    if (motion_guard(s, i, x, v, seq, in.speed_limit2)) {
      copy_motion(s, from, to, i);
      to.v[i] = v;
      return;
    }
  }
  v += a * half;
  if constexpr (kCarriesLowPart<T>) {
    V3<T> low = from.low[i];
    compensated_drift(&x, &low, v * dt);
    to.low[i] = low;
  } else {
    x += v * dt;
  }
  to.v[i] = v;
  store_ball(&to.ball[i], x, in.ball.r);
  to.v_pred[i] = v + a * half;
  if (s.rotation) {
    V3<T> w = in.w;
    if (complete_kick) w += wd * half;
    w += wd * half;
    to.w[i] = w;
    to.w_pred[i] = w + wd * half;
  }
  if (in.searched && norm2(V3d(x) - in.ref) > s.half_skin2) {
    rebuild_flag(s.ctl, drifted) = 1;
    scene_rebuild_flag(s.scene_rebuild, s.scenes, drifted, s.block_scene[i / kBlock]) = 1;
  }
}

template <class T>
__device__ __forceinline__ void drift_motion(const DeviceState<T>& s, int i, T dt, bool complete_kick, const V3<T>& a,
                                             const V3<T>& wd, const Motion<T>& from, const Motion<T>& to,
                                             const StepCount& drifted) {
  drift_motion(s, i, dt, complete_kick, a, wd, from, to, drifted, drift_inputs(s, i, from));
}

// A drift in a phase of its own, in buffer 0: a piece's first (the previous piece's closing kick
// completed its step), or, without drift_in_forces, each step's (`complete_kick` after the first).
template <class T>
__device__ __forceinline__ void drift_particle(const DeviceState<T>& s, const StepCount& k, int i, T dt,
                                               bool complete_kick) {
  if (s.cavity[i] < 0) return;
  if (stopped(s.ctl, sequence(k, kPhaseDrift))) return;
  const V3<T> wd = s.rotation ? s.wdot[i] : V3<T>{};
  drift_motion(s, i, dt, complete_kick, s.a[i], wd, s.motion[0], s.motion[0], k);
}

// The buffer a piece of `steps` steps left its state in: that of its last step, or, when a
// guard stopped it, that of the guard's step (the state stays at the offending step). Step q of
// the piece (from 0) reads buffer q & 1; the clock (k) has moved `steps` times since the piece
// began. A guard of an earlier piece (an advance after a GuardError) left its state in buffer 0
// when that piece closed; buffer 1 may hold drifts from after it.
__device__ __forceinline__ int piece_end_buffer(const Control* c, const StepCount& k, int steps) {
  if (!stopped(c, sequence(k, kPhaseKick))) return (steps - 1) & 1;
  const unsigned long long guard_step = (c->guard_key >> 24) / 8, first = k.steps - static_cast<unsigned long long>(steps);
  if (guard_step < first) return 0;
  return static_cast<int>((guard_step - first) & 1);
}

// The second half-kick alone (end of a piece of `steps` steps), with the motion guards, into
// buffer 0 (copied there first when the piece ended in buffer 1).
template <class T>
__device__ __forceinline__ void kick_particle(const DeviceState<T>& s, const StepCount& k, int i, T half, int steps) {
  if (s.cavity[i] < 0) return;
  const unsigned long long seq = sequence(k, kPhaseKick);
  if (s.drift_in_forces && piece_end_buffer(s.ctl, k, steps) == 1) copy_motion(s, s.motion[1], s.motion[0], i);
  if (stopped(s.ctl, seq)) return;
  const Motion<T>& m = s.motion[0];
  const V3<T> v = m.v[i] + s.a[i] * half;
  m.v[i] = v;
  if (s.rotation) m.w[i] = m.w[i] + s.wdot[i] * half;
  motion_guard(s, i, m.ball[i].x, v, seq, s.cav_speed_limit2[s.cavity[i]]);
}

}  // namespace pdsim::cuda
