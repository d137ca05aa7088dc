// The booking that closes a step: a scene's blocks are summed in a fixed order, by groups
// (scene_groups), and the block that sums the last group books the scene (losses, wall work,
// wrench); the last scene to be booked moves the clock. A small scene's step waits on this, one block's chain of L2 round
// trips, so the loads it needs are issued together and the fences it does not need are left
// out (the phase clock put it at 7.4 µs of a 23 µs step at 10^3 grains, docs/PERFORMANCE.md).
// A one-scene persistent launch books aside instead: the last force block only moves the clock,
// and a block of its own books the step during the next (persistent_kernel.cu).
#pragma once

#include "dem/cuda/block_sums.cuh"
#include "dem/cuda/phase_clock.cuh"
#include "dem/cuda/step_guards.cuh"

namespace pdsim::cuda {

// What thread t of the booking block reads besides the block sums, loaded before the sums so
// that all of these loads are in flight at once. Thread 6 b + q books component q of body b's
// wrench; threads t < kLosses book loss t; thread 0 the wall work.
struct BookingInputs {
  double row[3] = {};         // row q % 3 of body b's rotation (body -> world)
  double speed = 0;           // component q of the body's (velocity, omega), world
  double impulse = 0, end = 0;  // the component's trapezoid impulse so far, and its last value
  double loss = 0;            // rec.losses[t]
  double wall_work = 0, wall_power = 0;  // thread 0
};

// Half `half` of the block sums (DeviceState::block_sums).
template <class T>
__device__ __forceinline__ double* block_sums_half(const DeviceState<T>& s, int half) {
  return s.block_sums + static_cast<size_t>(half) * s.blocks * s.lanes * s.stride;
}

template <class T>
__device__ __forceinline__ BookingInputs load_booking_inputs(const DeviceState<T>& s, const SceneRecord& rec,
                                                             int frame) {
  BookingInputs in;
  const int t = static_cast<int>(threadIdx.x);
  if (t < 6 * rec.body_count) {
    const int b = t / 6, q = t % 6;
    const StepFrame<T>& f = s.frames[static_cast<size_t>(frame) * s.bodies + rec.first_body + b];
    for (int k = 0; k < 3; ++k) in.row[k] = f.rotation.m[q % 3][k];
    const V3d& rate = q < 3 ? f.velocity : f.omega;
    in.speed = q % 3 == 0 ? rate.x : q % 3 == 1 ? rate.y : rate.z;
    in.impulse = s.body_impulse[rec.first_body * 6 + t];
    in.end = s.body_end[rec.first_body * 6 + t];
  }
  if (t < kLosses) in.loss = rec.losses[t];
  if (t == 0) in.wall_work = rec.wall_work, in.wall_power = rec.wall_power;
  return in;
}

// Books one step of a scene from its block totals. Every thread of the block calls it: thread
// 6 b + q turns component q of body b's wrench to the world frame and carries its trapezoid
// impulse; thread 0 then sums the wall power (bodies and terms in the serial order).
template <class T>
__device__ __forceinline__ void book_scene(const DeviceState<T>& s, SceneRecord& rec, const double* total,
                                           const BookingInputs& in, double dt) {
  __shared__ double world[6 * kMaxBodiesPerScene];  // body b: force (world) then moment
  __shared__ double speed[6 * kMaxBodiesPerScene];  // body b: velocity then omega
  const int t = static_cast<int>(threadIdx.x), bodies = rec.body_count;
  if (t < 6 * bodies) {
    const double* w = total + kSceneFields + 6 * (t / 6) + (t % 6 < 3 ? 0 : 3);
    const double now = in.row[0] * w[0] + in.row[1] * w[1] + in.row[2] * w[2];  // Mat3d::apply's row
    world[t] = now;
    speed[t] = in.speed;
    const int k = rec.first_body * 6 + t;
    s.body_impulse[k] = in.impulse + 0.5 * dt * (in.end + now);
    s.body_end[k] = now;
  }
  if (t < kLosses) rec.losses[t] = in.loss + total[t];
  __syncthreads();
  if (t != 0) return;
  double power = 0;
  for (int b = 0; b < bodies; ++b) {
    const double* f = world + 6 * b;
    const double* v = speed + 6 * b;
    // The walls push the particles with -w; they move with V and spin with omega (dot's order).
    power -= (f[0] * v[0] + f[1] * v[1] + f[2] * v[2]) + (f[3] * v[3] + f[4] * v[4] + f[5] * v[5]);
  }
  rec.wall_work = in.wall_work + 0.5 * dt * (in.wall_power + power);
  rec.wall_power = power;
  rec.elastic = total[kLosses];
}

// Rows [0, count) of `rows` (row r at rows + r * step * s.stride) summed in a fixed tree: thread
// t adds rows t, t + kBlock, ..., then the block tree. A one-body scene's kOwnFields loads per
// row are unrolled so they are issued together; a run-time field count keeps them one after
// another.
template <class T>
__device__ __forceinline__ void sum_rows(const DeviceState<T>& s, const SceneRecord& rec, const double* rows,
                                         int count, int step, double* total) {
  const size_t row_stride = static_cast<size_t>(step) * s.stride;
  if (rec.body_count == 1) {  // uniform
    double v[kTransposed] = {};
#pragma unroll 1  // one row's loads in flight at a time: more would raise the kernel's registers
    for (int b = static_cast<int>(threadIdx.x); b < count; b += kBlock) {
      const double* row = rows + b * row_stride;
#pragma unroll
      for (int q = 0; q < kOwnFields; ++q) v[q] += __ldcg(row + q);
    }
    write_block_sums_one_body(v, kOwnFields, total);
    return;
  }
  const int fields = kSceneFields + 6 * rec.body_count;
  double mine[kMaxFields] = {};
  for (int b = static_cast<int>(threadIdx.x); b < count; b += kBlock)
    for (int q = 0; q < fields; ++q) mine[q] += __ldcg(&rows[b * row_stride + q]);
  write_block_sums([&](int q) { return mine[q]; }, fields, total);
}

// A scene's force blocks are summed in groups of kBlock consecutive blocks, one row per thread:
// each group's tree, then the tree of the group totals. Where the last block of a scene summed
// all of them, a scene of 3907 blocks (10^6 grains) held its step for 15 rounds of L2 loads in
// one block, about 30 us of a 204 us step on an H100 (docs/PERFORMANCE.md, Design of the CUDA
// kernels). Now the last block of each group sums that group, while the other groups still run, and
// the last group's block sums the group totals. A scene of one group (up to kBlock force blocks) is
// summed as before, to the bit.
template <class T>
__device__ __forceinline__ int scene_groups(const DeviceState<T>& s, const SceneRecord& rec) {
  return (rec.block_count * s.lanes + kBlock - 1) / kBlock;
}

// Group j's total into `total` (shared) and, unless the scene is this one group, into its row of
// s.group_sums (the row of its first block).
template <class T>
__device__ __forceinline__ void sum_group(const DeviceState<T>& s, const SceneRecord& rec, const double* sums, int j,
                                          double* total) {
  const int first = rec.first_block * s.lanes + j * kBlock;
  const int count = min(kBlock, rec.block_count * s.lanes - j * kBlock);
  sum_rows(s, rec, sums + static_cast<size_t>(first) * s.stride, count, 1, total);
  const int fields = rec.body_count == 1 ? kOwnFields : kSceneFields + 6 * rec.body_count;
  if (count < rec.block_count * s.lanes && static_cast<int>(threadIdx.x) < fields)
    s.group_sums[static_cast<size_t>(first) * s.stride + threadIdx.x] = total[threadIdx.x];
}

// The scene's totals from its groups' rows in s.group_sums.
template <class T>
__device__ __forceinline__ void sum_scene_groups(const DeviceState<T>& s, const SceneRecord& rec, double* total) {
  sum_rows(s, rec, s.group_sums + static_cast<size_t>(rec.first_block) * s.lanes * s.stride, scene_groups(s, rec),
           kBlock, total);
}

// The scene's totals from its blocks' sums in `sums` (one half), all in this block (the booking
// block of a persistent launch): each group, then the groups, the same tree as close_step's.
template <class T>
__device__ __forceinline__ void sum_scene_blocks(const DeviceState<T>& s, const SceneRecord& rec, const double* sums,
                                                 double* total) {
  const int groups = scene_groups(s, rec);
  if (groups == 1) {  // uniform
    sum_group(s, rec, sums, 0, total);
    return;
  }
  for (int j = 0; j < groups; ++j) sum_group(s, rec, sums, j, total);
  __syncthreads();  // the group rows, written by this block, are read next
  sum_scene_groups(s, rec, total);
}

// Books step `seq` of scene `scene` from its totals, which `totals(rec, total)` writes to the
// shared `total`, the bodies at `frame`. Every thread of the block calls it. A guard of this
// step's forces does not stop the booking of the forces it was raised on: guards of earlier
// phases do.
template <class T, class Totals>
__device__ __forceinline__ void book_scene_totals(const DeviceState<T>& s, int scene, Totals totals, int frame,
                                                  unsigned long long seq, double dt) {
  __shared__ double total[kMaxFields];
  SceneRecord& rec = s.scenes_rec[scene];
  if (stopped(s.ctl, seq)) return;  // uniform
  const BookingInputs in = load_booking_inputs(s, rec, frame);
  totals(rec, total);
  book_scene(s, rec, total, in, dt);
}

// The same from its blocks' sums in `sums`, all summed in this block.
template <class T>
__device__ __forceinline__ void book_scene_step(const DeviceState<T>& s, int scene, const double* sums, int frame,
                                                unsigned long long seq, double dt) {
  book_scene_totals(s, scene, [&](const SceneRecord& rec, double* total) { sum_scene_blocks(s, rec, sums, total); },
                    frame, seq, dt);
}

// The step's end on the clock: the next step's frame, history parity and sequence. It moves even
// after a guard tripped (nothing was booked): the phase sequence must keep growing, or the
// closing half-kick would rank before the guard and run on the offending forces.
template <class T>
__device__ __forceinline__ void move_clock(const DeviceState<T>& s, const StepCount& k, bool advance) {
  rebuild_flag(s.ctl, k) = 0;  // this evaluation's; the next one's may already be set (its drift ran)
  for (int scene = 0; scene < s.scenes; ++scene) scene_rebuild_flag(s.scene_rebuild, s.scenes, k, scene) = 0;
  if (advance) ++s.ctl->steps;
  ++s.ctl->frame;
  ++s.ctl->evaluations;
}

// What a force block does once its sums are written (forces_block).
enum class StepClose {
  kBookAndMoveClock,  // graphs: the scene's last block books it, the batch's last scene moves the clock
  kBook,              // persistent, not booked aside: the scene's last block books it (every block
                      // counts the clock itself, persistent_kernel.cu)
  kNothing,           // persistent, booked aside: the barrier that ends the step is the hand-off
};

// Whether this block is the last of `count` to count in on `counter` (every thread gets the
// answer). The fence makes what the block wrote visible before it counts in, and what the others
// wrote visible to the last, which resets the counter for the next step.
__device__ __forceinline__ bool last_to_count_in(unsigned* counter, unsigned count) {
  __shared__ bool last;
  __syncthreads();  // the block's writes are done
  if (threadIdx.x == 0) {
    __threadfence();
    last = atomicAdd(counter, 1u) == count - 1;
    if (last) *counter = 0;
  }
  __syncthreads();
  if (last) __threadfence();
  return last;
}

// Called by every thread of a block that has written its sums (or skipped them after a guard):
// unless `close` is kNothing, the scene's blocks are summed by the last block of each group and
// then by the last group's (scene_groups; the sums are taken in block order, so the bits do not
// depend on which block that is), which books the scene; with kBookAndMoveClock the batch's last
// scene moves the clock. No fence follows the clock's move: nothing in this phase reads it
// (every force block read the step's sequence before it counted in), and the kernel's end
// publishes it.
template <class T>
__device__ __forceinline__ void close_step(const DeviceState<T>& s, const StepCount& k, int force_block,
                                           unsigned long long seq, double dt, bool advance, int half, StepClose close) {
  if (close == StepClose::kNothing) {  // uniform
    if (s.phase_clock && threadIdx.x == 0) atomicMax(&s.phase_clock[kClockStampForcesDone], global_ns());
    return;
  }
  const int scene = s.block_scene[force_block / s.lanes];
  const SceneRecord& rec = s.scenes_rec[scene];
  if (s.phase_clock) {  // uniform
    __syncthreads();  // this block's sums are written
    if (threadIdx.x == 0) atomicMax(&s.phase_clock[kClockStampForcesDone], global_ns());
  }
  const double* sums = block_sums_half(s, half);
  const int groups = scene_groups(s, rec), first = rec.first_block * s.lanes;
  bool booker;
  if (groups == 1) {
    booker = last_to_count_in(&s.scene_blocks_done[scene], static_cast<unsigned>(rec.block_count * s.lanes));
  } else {
    __shared__ double group_total[kMaxFields];
    const int j = (force_block - first) / kBlock;
    const unsigned in_group = static_cast<unsigned>(min(kBlock, rec.block_count * s.lanes - j * kBlock));
    if (!last_to_count_in(&s.group_done[first + j * kBlock], in_group)) return;
    sum_group(s, rec, sums, j, group_total);
    booker = last_to_count_in(&s.scene_blocks_done[scene], static_cast<unsigned>(groups));
  }
  if (!booker) return;
  if (s.phase_clock && threadIdx.x == 0) s.phase_clock[kClockStampBookStart] = global_ns();
  book_scene_totals(
      s, scene,
      [&](const SceneRecord& r, double* total) {
        if (groups == 1) sum_group(s, r, sums, 0, total);
        else sum_scene_groups(s, r, total);
      },
      k.frame, seq, dt);
  if (threadIdx.x != 0) return;
  if (close == StepClose::kBookAndMoveClock) {
    if (s.scenes > 1) {  // uniform; the only scene is the last without counting
      __threadfence();
      if (atomicAdd(&s.ctl->books_done, 1u) != static_cast<unsigned>(s.scenes) - 1) return;
      s.ctl->books_done = 0;
    }
    move_clock(s, k, advance);
  }
  if (s.phase_clock) s.phase_clock[kClockStampBookEnd] = global_ns();
}

}  // namespace pdsim::cuda
