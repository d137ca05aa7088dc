// Contact forces per reduction block, and the booking that closes a step: `lanes` threads per
// particle (one with Mindlin history) walk its walls and its full neighbour list and call the
// same evaluate_contact as the CPU backend. Each pair is evaluated from both sides (no atomics,
// no reaction pass); each side books half of the pair's energies. A particle's lanes split its
// list (lane q takes entries q, q + lanes, ...) and sum their forces in a fixed butterfly, so
// small scenes are not one long serial chain. The last block of a scene to finish sums the
// scene's blocks in a fixed order and books it (losses, wall work, wrench); the last scene to be
// booked moves the clock. Device functions shared by the graph path's force kernel and the
// persistent kernel.
#pragma once

#include <climits>

#include "dem/cuda/ball.cuh"
#include "dem/cuda/contact_laws.cuh"
#include "dem/cuda/phase_clock.cuh"
#include "dem/cuda/step_guards.cuh"

namespace pdsim::cuda {

constexpr int kOwnFields = kSceneFields + 6;  // losses, elastic, then this particle's wall F, M
constexpr int kNeighbourOrder = 1 << 16;     // guard order: walls first, then list entries

template <class T>
__device__ __forceinline__ T group_sum(T v, int lanes) {
  for (int off = lanes / 2; off > 0; off /= 2) v += __shfl_xor_sync(0xffffffffu, v, off, lanes);
  return v;
}

template <class T>
__device__ __forceinline__ V3<T> group_sum(V3<T> v, int lanes) {
  return V3<T>{group_sum(v.x, lanes), group_sum(v.y, lanes), group_sum(v.z, lanes)};
}

template <class T, class Laws>
struct ParticleWork {
  const DeviceState<T>& s;
  int i, lane, lanes, cur, nxt, count = 0;
  unsigned long long seq;
  // This particle's share of the sums, in the step's precision (a few terms each; the block sums
  // are double): float fields take half the registers of double ones.
  T acc[kOwnFields] = {};
  V3<T> f{}, tq{};
  // The first guard this lane hit, in the CPU's order (walls, then list entries); the group's
  // earliest is recorded, so the report does not depend on how the list was split.
  int order = 0, guard_order = INT_MAX, guard_partner = 0;
  GuardKind guard_kind{};
  double guard_value = 0;

  __device__ __forceinline__ void guard(GuardKind kind, double value, int partner) {
    if (guard_order != INT_MAX) return;
    guard_order = order;
    guard_kind = kind;
    guard_value = value;
    guard_partner = partner;
  }

  // Every thread of the warp calls this (the shuffles need the whole group).
  __device__ __forceinline__ void settle_group() {
    f = group_sum(f, lanes);
    tq = group_sum(tq, lanes);
    int first = guard_order;
    for (int off = lanes / 2; off > 0; off /= 2) first = min(first, __shfl_xor_sync(0xffffffffu, first, off, lanes));
    if (guard_order != INT_MAX && guard_order == first)
      record_guard(s, i, seq, guard_kind, guard_value, guard_partner);
  }

  // The slot carrying the pair's tangential spring (Mindlin only), keyed by the partner's id.
  __device__ __forceinline__ V3<T>* history_slot(int partner) {
    if (!s.history) return nullptr;
    if (count >= kHistory) {
      guard(GuardKind::kContacts, count + 1.0, partner);
      return nullptr;
    }
    const int base = i * kHistory;
    V3<T> carried{};
    for (int k = 0; k < s.contacts[cur][i]; ++k)
      if (s.partner[cur][base + k] == partner) { carried = s.spring[cur][base + k]; break; }
    s.partner[nxt][base + count] = partner;
    s.spring[nxt][base + count] = carried;
    return &s.spring[nxt][base + count++];
  }

  __device__ __forceinline__ void book(const ContactResult<T>& r, const V3<T>* slot, T share) {
    if (slot) s.spring_energy[nxt][slot - s.spring[nxt]] = r.spring;
    acc[0] += share * r.loss_normal;
    acc[1] += share * r.loss_tangential;
    acc[2] += share * r.loss_sliding;
    acc[3] += share * r.loss_rolling;
    acc[4] += share * r.loss_stiffness;
    acc[5] += share * r.elastic;
  }

  __device__ __forceinline__ void walls(T dt) {
    const int c = s.cavity[i];
    const Ball<T> bi = load_ball(&s.ball[i]);
    const V3<T> xi = bi.x;
    const T ri = bi.r;
    V3<T> fw{}, tw{};
    for (int w = s.cav_first_surface[c]; w < s.cav_first_surface[c] + s.cav_surface_count[c]; ++w) {
      order = w - s.cav_first_surface[c];
      ContactGeometry<T> g;
      const T d = surface_distance(s.surfaces[w], xi, &g.n);
      if (d >= ri) continue;
      if (d < T(0)) guard(GuardKind::kEscape, d, w);
      g.delta = ri - d;
      if (g.delta > s.cav_overlap_limit[c] * ri) guard(GuardKind::kOverlap, g.delta / ri, -1 - w);
      g.arm_i = d > T(0) ? d : T(0);
      g.r_eff = ri;
      g.m_eff = s.mass[i];
      const ContactMotion<T> m{s.v_pred[i], s.w_pred[i], V3<T>{}, s.v[i], s.w[i], V3<T>{}};
      const PairLaw<T>& law = s.laws[s.material[i] * s.n_materials + s.cav_wall_material[c]];
      V3<T>* slot = history_slot(-1 - w);
      const ContactResult<T> r = evaluate_contact(Laws::config(s.config), law, g, m, slot, dt);
      fw += r.force;
      tw += r.torque;
      book(r, slot, T(1));
    }
    f += fw;
    tq += tw;
    // The walls get the opposite force and angular impulse about the body origin.
    const V3<T> moment = cross(xi, fw) + tw;
    acc[6] -= fw.x; acc[7] -= fw.y; acc[8] -= fw.z;
    acc[9] -= moment.x; acc[10] -= moment.y; acc[11] -= moment.z;
  }

  __device__ __forceinline__ void particles(T dt) {
    const Ball<T> bi = load_ball(&s.ball[i]);
    const V3<T> xi = bi.x;
    const T ri = bi.r;
    const T overlap_limit = s.cav_overlap_limit[s.cavity[i]];
    for (int k = lane; k < s.nbr_count[i]; k += lanes) {
      order = kNeighbourOrder + k;
      const int j = s.nbr[k * s.n + i];
      const Ball<T> bj = load_ball(&s.ball[j]);
      const V3<T> d = xi - bj.x;
      const T rj = bj.r;
      const T reach = ri + rj;
      const T dist2 = norm2(d);
      if (dist2 >= reach * reach || dist2 <= T(0)) continue;
      const T dist = sqrt(dist2);
      ContactGeometry<T> g;
      g.n = d * (T(1) / dist);
      g.delta = reach - dist;
      const T r_small = ri < rj ? ri : rj;
      if (g.delta > overlap_limit * r_small) guard(GuardKind::kOverlap, g.delta / r_small, s.id[j]);
      g.arm_i = ri - T(0.5) * g.delta;
      g.arm_j = rj - T(0.5) * g.delta;
      g.r_eff = ri * rj / reach;
      g.m_eff = s.mass[i] * s.mass[j] / (s.mass[i] + s.mass[j]);
      const ContactMotion<T> m{s.v_pred[i] - s.v_pred[j], s.w_pred[i], s.w_pred[j],
                               s.v[i] - s.v[j], s.w[i], s.w[j]};
      const PairLaw<T>& law = s.laws[s.material[i] * s.n_materials + s.material[j]];
      V3<T>* slot = history_slot(s.id[j]);
      const ContactResult<T> r = evaluate_contact(Laws::config(s.config), law, g, m, slot, dt);
      f += r.force;
      tq += r.torque;
      book(r, slot, T(0.5));
    }
  }

  // A contact that opened since the last step takes its spring's energy with it (booked as
  // sliding friction; half here for a particle pair, the partner books the other half).
  __device__ __forceinline__ void released_springs() {
    const int base = i * kHistory;
    for (int k = 0; k < s.contacts[cur][i]; ++k) {
      const int partner = s.partner[cur][base + k];
      bool kept = false;
      for (int q = 0; q < count && !kept; ++q) kept = s.partner[nxt][base + q] == partner;
      if (!kept) acc[2] += (partner >= 0 ? T(0.5) : T(1)) * s.spring_energy[cur][base + k];
    }
    s.contacts[nxt][i] = count;
  }

  __device__ __forceinline__ void accelerations() {
    const FrameAcceleration<T>& fr = s.frames[s.ctl->frame * s.bodies + s.cav_body[s.cavity[i]]].accel;
    s.a[i] = f * s.inv_mass[i] + frame_acceleration(fr, s.ball[i].x, s.v_pred[i]);
    if (s.rotation) s.wdot[i] = tq * s.inv_inertia[i] + frame_spin_acceleration(fr, s.w_pred[i]);
  }
};

// The block's last stage of a sum: thread q < count adds field q's warp sums in warp order and
// writes the total to out[q]. The barriers on either side let the warps' sums in first and free
// the shared array afterwards (a persistent block sums several times).
template <int kWidth>
__device__ __forceinline__ void add_warp_sums(const double (&warp_sums)[kBlock / 32][kWidth], int count,
                                              double* out) {
  __syncthreads();
  if (static_cast<int>(threadIdx.x) < count) {
    double total = 0;
    for (int w = 0; w < kBlock / 32; ++w) total += warp_sums[w][threadIdx.x];
    out[threadIdx.x] = total;
  }
  __syncthreads();
}

// Sums every thread's fields [0, count) over the block in a fixed tree (warp shuffles, then the
// warps in order) and writes field q's total to out[q]. All fields share one barrier (and one
// more before returning, so the shared array can be reused).
template <class Value>
__device__ __forceinline__ void write_block_sums(Value value, int count, double* out) {
  __shared__ double warp_sums[kBlock / 32][kMaxFields];
  const int warp = threadIdx.x / 32, lane = threadIdx.x % 32;
#pragma unroll  // fixed field indices keep a thread's fields in registers, not local memory
  for (int q = 0; q < kMaxFields; ++q) {
    if (q >= count) break;
    double v = value(q);
    for (int off = 16; off > 0; off /= 2) v += __shfl_down_sync(0xffffffffu, v, off);
    if (lane == 0) warp_sums[warp][q] = v;
  }
  add_warp_sums(warp_sums, count, out);
}

constexpr int kTransposed = 16;  // kOwnFields padded to a power of two for warp_transposed_sum
static_assert(kOwnFields <= kTransposed, "a particle's fields must fit the transposing sum");

// Sums each of 16 fields over the warp in 16 shuffles instead of 16 x 5: each round halves the
// fields a lane carries, handing the half it gives up to its partner (a reduce-scatter).
// Afterwards lanes 2f and 2f + 1 both hold field f's warp total (a + b == b + a exactly). The
// order is fixed, so the bits are the same every run.
template <class W>
__device__ __forceinline__ W warp_transposed_sum(W (&v)[kTransposed], int lane) {
#pragma unroll
  for (int half = kTransposed / 2, off = 16; half >= 1; half /= 2, off /= 2) {
    const bool upper = (lane & off) != 0;
#pragma unroll
    for (int k = 0; k < half; ++k) {
      const W give = upper ? v[k] : v[k + half];
      const W keep = upper ? v[k + half] : v[k];
      v[k] = keep + __shfl_xor_sync(0xffffffffu, give, off);
    }
  }
  return v[0] + __shfl_xor_sync(0xffffffffu, v[0], 1);
}

// write_block_sums for a scene of one body, whose fields are a particle's own: the warp sums by
// warp_transposed_sum in the step's precision, then the warps in order in double.
template <class W>
__device__ __forceinline__ void write_block_sums_one_body(W (&v)[kTransposed], int count, double* out) {
  __shared__ double warp_sums[kBlock / 32][kTransposed];
  const int warp = threadIdx.x / 32, lane = threadIdx.x % 32;
  const W sum = warp_transposed_sum(v, lane);
  if ((lane & 1) == 0) warp_sums[warp][lane >> 1] = static_cast<double>(sum);
  add_warp_sums(warp_sums, count, out);
}

// Books one step of a scene from its block totals. Every thread of the block calls it: thread
// 6 b + q turns component q of body b's wrench to the world frame and carries its trapezoid
// impulse, so the 6 loads and stores of each body do not wait on one another; thread 0 then
// sums the wall power (bodies and terms in the serial order) and books energies and losses.
template <class T>
__device__ __forceinline__ void book_scene(const DeviceState<T>& s, SceneRecord& rec, const double* total, double dt) {
  __shared__ double world[6 * kMaxBodiesPerScene];  // body b: force (world) then moment
  const int t = static_cast<int>(threadIdx.x), bodies = rec.body_count;
  const StepFrame<T>* frames = s.frames + static_cast<size_t>(s.ctl->frame) * s.bodies + rec.first_body;
  if (t < 6 * bodies) {
    const int b = t / 6, q = t % 6, row = q % 3;
    const double* w = total + kSceneFields + 6 * b + (q < 3 ? 0 : 3);
    const double (&m)[3][3] = frames[b].rotation.m;
    const double now = m[row][0] * w[0] + m[row][1] * w[1] + m[row][2] * w[2];  // Mat3d::apply's row
    world[t] = now;
    const int k = (rec.first_body + b) * 6 + q;
    s.body_impulse[k] += 0.5 * dt * (s.body_end[k] + now);
    s.body_end[k] = now;
  }
  __syncthreads();
  if (t != 0) return;
  double power = 0;
  for (int b = 0; b < bodies; ++b) {
    const V3d force{world[6 * b], world[6 * b + 1], world[6 * b + 2]};
    const V3d moment{world[6 * b + 3], world[6 * b + 4], world[6 * b + 5]};
    // The walls push the particles with -w; they move with V and spin with omega.
    power -= dot(force, frames[b].velocity) + dot(moment, frames[b].omega);
  }
  rec.wall_work += 0.5 * dt * (rec.wall_power + power);
  rec.wall_power = power;
  for (int k = 0; k < kLosses; ++k) rec.losses[k] += total[k];
  rec.elastic = total[kLosses];
}

// Called by every thread of a block that has written its sums: the scene's last block (in
// finishing order; the sums are taken in block order, so the bits do not depend on which) books
// the scene, and the batch's last booked scene moves the clock. A guard of this step's forces
// does not stop the booking of the forces it was raised on: guards of earlier phases do.
template <class T>
__device__ __forceinline__ void book_if_last(const DeviceState<T>& s, int force_block, unsigned long long seq,
                                             double dt, bool advance) {
  __shared__ bool last;
  __shared__ double total[kMaxFields];
  const int scene = s.block_scene[force_block / s.lanes];
  SceneRecord& rec = s.scenes_rec[scene];
  __syncthreads();  // this block's sums are written
  if (threadIdx.x == 0) {
    if (s.phase_clock) atomicMax(&s.phase_clock[kClockStampForcesDone], global_ns());
    __threadfence();  // ... and visible before it counts in
    last = atomicAdd(&s.scene_blocks_done[scene], 1u) == static_cast<unsigned>(rec.block_count * s.lanes) - 1;
  }
  __syncthreads();
  if (!last) return;
  if (s.phase_clock && threadIdx.x == 0) s.phase_clock[kClockStampBookStart] = global_ns();
  __threadfence();
  if (!stopped(s.ctl, seq)) {
    // Thread t sums blocks t, t + kBlock, ... for every field, then the block sums those.
    const int fields = kSceneFields + 6 * rec.body_count;
    const int first = rec.first_block * s.lanes, count = rec.block_count * s.lanes;
    double mine[kMaxFields] = {};
    for (int b = static_cast<int>(threadIdx.x); b < count; b += kBlock)
      for (int q = 0; q < fields; ++q) mine[q] += __ldcg(&s.block_sums[static_cast<size_t>(first + b) * s.stride + q]);
    write_block_sums([&](int q) { return mine[q]; }, fields, total);
    book_scene(s, rec, total, dt);
  }
  if (threadIdx.x != 0) return;
  s.scene_blocks_done[scene] = 0;
  __threadfence();
  if (atomicAdd(&s.ctl->books_done, 1u) != static_cast<unsigned>(s.scenes) - 1) return;
  // The last scene: every block has read the clock, so it may move. It moves even after a
  // guard tripped (nothing was booked): the phase sequence must keep growing, or the closing
  // half-kick would rank before the guard and run on the offending forces.
  s.ctl->books_done = 0;
  s.ctl->rebuild = 0;
  if (advance) ++s.ctl->steps;
  ++s.ctl->frame;
  ++s.ctl->evaluations;
  if (s.phase_clock) s.phase_clock[kClockStampBookEnd] = global_ns();
  __threadfence();
}

// Force block `force_block` (blocks * lanes of them): its particles' forces, accelerations and
// sums, then the booking when it is its scene's last. Every thread of the block calls it.
template <class T, class Laws>
__device__ __forceinline__ void forces_block(const DeviceState<T>& s, int force_block, T dt, double book_dt,
                                             bool advance) {
  const unsigned long long seq = sequence(s.ctl, kPhaseForces);
  if (!stopped(s.ctl, seq)) {  // uniform: earlier phases wrote the key
    const int lanes = s.lanes, particle_block = force_block / lanes;
    const int i = particle_block * kBlock + (force_block % lanes) * (kBlock / lanes) + threadIdx.x / lanes;
    const int parity = s.ctl->evaluations & 1;
    ParticleWork<T, Laws> p{s, i, static_cast<int>(threadIdx.x) % lanes, lanes, parity, 1 - parity, 0, seq};
    const bool live = s.cavity[i] >= 0;  // i < n: the grid covers the padded storage exactly
    if (live) {
      if (p.lane == 0) p.walls(dt);
      p.particles(dt);
    }
    p.settle_group();
    int body = -1;
    if (live && p.lane == 0) {
      if (s.history) p.released_springs();
      p.accelerations();
    }
    if (live) body = s.cav_local_body[s.cavity[i]];
    const SceneRecord& rec = s.scenes_rec[s.block_scene[particle_block]];
    double* out = s.block_sums + static_cast<size_t>(force_block) * s.stride;
    if (rec.body_count == 1) {  // uniform: a block belongs to one scene
      T v[kTransposed] = {};
      for (int q = 0; q < kOwnFields; ++q) v[q] = p.acc[q];
      write_block_sums_one_body(v, kOwnFields, out);
    } else {
      const auto value = [&](int field) {
        if (field < kSceneFields) return static_cast<double>(p.acc[field]);
        return (field - kSceneFields) / 6 == body ? static_cast<double>(p.acc[kSceneFields + (field - kSceneFields) % 6]) : 0.0;
      };
      write_block_sums(value, kSceneFields + 6 * rec.body_count, out);
    }
  }
  book_if_last(s, force_block, seq, book_dt, advance);
}

}  // namespace pdsim::cuda
