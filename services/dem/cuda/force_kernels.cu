// Contact forces on the device: one thread per particle walks its walls and its full neighbour
// list and calls the same evaluate_contact as the CPU backend. Each pair is evaluated from both
// sides (no atomics, no reaction pass); each side books half of the pair's energies.
#include "dem/cuda/step_guards.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

constexpr int kOwnFields = kSceneFields + 6;  // losses, elastic, then this particle's wall F, M

template <class T>
struct ParticleWork {
  const DeviceState<T>& s;
  int i, cur, nxt, count = 0;
  unsigned long long seq;
  bool hit = false;
  double acc[kOwnFields] = {};
  V3<T> f{}, tq{};

  __device__ void guard(GuardKind kind, double value, int partner) {
    if (hit) return;
    hit = true;
    record_guard(s, i, seq, kind, value, partner);
  }

  // The slot carrying the pair's tangential spring (Mindlin only), keyed by the partner's id.
  __device__ V3<T>* history_slot(int partner) {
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

  __device__ void book(const ContactResult<T>& r, const V3<T>* slot, double share) {
    if (slot) s.spring_energy[nxt][slot - s.spring[nxt]] = r.spring;
    acc[0] += share * r.loss_normal;
    acc[1] += share * r.loss_tangential;
    acc[2] += share * r.loss_sliding;
    acc[3] += share * r.loss_rolling;
    acc[4] += share * r.loss_stiffness;
    acc[5] += share * r.elastic;
  }

  __device__ void walls(T dt) {
    const int c = s.cavity[i];
    const V3<T> xi = s.x[i];
    const T ri = s.radius[i];
    V3<T> fw{}, tw{};
    for (int w = s.cav_first_surface[c]; w < s.cav_first_surface[c] + s.cav_surface_count[c]; ++w) {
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
      const ContactResult<T> r = evaluate_contact(s.config, law, g, m, slot, dt);
      fw += r.force;
      tw += r.torque;
      book(r, slot, 1.0);
    }
    f += fw;
    tq += tw;
    // The walls get the opposite force and angular impulse about the body origin.
    const V3<T> moment = cross(xi, fw) + tw;
    acc[6] -= fw.x; acc[7] -= fw.y; acc[8] -= fw.z;
    acc[9] -= moment.x; acc[10] -= moment.y; acc[11] -= moment.z;
  }

  __device__ void particles(T dt) {
    const V3<T> xi = s.x[i];
    const T ri = s.radius[i];
    const T overlap_limit = s.cav_overlap_limit[s.cavity[i]];
    for (int k = 0; k < s.nbr_count[i]; ++k) {
      const int j = s.nbr[k * s.n + i];
      const V3<T> d = xi - s.x[j];
      const T rj = s.radius[j];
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
      const ContactResult<T> r = evaluate_contact(s.config, law, g, m, slot, dt);
      f += r.force;
      tq += r.torque;
      book(r, slot, 0.5);
    }
  }

  // A contact that opened since the last step takes its spring's energy with it (booked as
  // sliding friction; half here for a particle pair, the partner books the other half).
  __device__ void released_springs() {
    const int base = i * kHistory;
    for (int k = 0; k < s.contacts[cur][i]; ++k) {
      const int partner = s.partner[cur][base + k];
      bool kept = false;
      for (int q = 0; q < count && !kept; ++q) kept = s.partner[nxt][base + q] == partner;
      if (!kept) acc[2] += (partner >= 0 ? 0.5 : 1.0) * static_cast<double>(s.spring_energy[cur][base + k]);
    }
    s.contacts[nxt][i] = count;
  }

  __device__ void accelerations() {
    const FrameAcceleration<T>& fr = s.frames[s.ctl->frame * s.bodies + s.cav_body[s.cavity[i]]].accel;
    s.a[i] = f * s.inv_mass[i] + frame_acceleration(fr, s.x[i], s.v_pred[i]);
    if (s.rotation) s.wdot[i] = tq * s.inv_inertia[i] + frame_spin_acceleration(fr, s.w_pred[i]);
  }
};

// Sums `value` over the block in a fixed tree (warp shuffles, then the warps in order).
__device__ double block_sum(double value, double* warp_sums) {
  for (int off = 16; off > 0; off /= 2) value += __shfl_down_sync(0xffffffffu, value, off);
  const int warp = threadIdx.x / 32, lane = threadIdx.x % 32;
  __syncthreads();
  if (lane == 0) warp_sums[warp] = value;
  __syncthreads();
  double total = 0;
  for (int w = 0; w < kBlock / 32; ++w) total += warp_sums[w];
  return total;
}

template <class T>
__global__ void __launch_bounds__(kBlock) forces_kernel(DeviceState<T> s, T dt) {
  __shared__ double warp_sums[kBlock / 32];
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  const unsigned long long seq = sequence(s.ctl, kPhaseForces);
  if (stopped(s.ctl, seq)) return;  // uniform: earlier kernels wrote the key
  const int parity = s.ctl->evaluations & 1;
  ParticleWork<T> p{s, i, parity, 1 - parity, 0, seq};
  int body = -1;
  if (i < s.n && s.cavity[i] >= 0) {
    p.walls(dt);
    p.particles(dt);
    if (s.history) p.released_springs();
    p.accelerations();
    body = s.cav_local_body[s.cavity[i]];
  }
  const SceneRecord& rec = s.scenes_rec[s.block_scene[blockIdx.x]];
  const int fields = kSceneFields + 6 * rec.body_count;
  double* out = s.block_sums + static_cast<size_t>(blockIdx.x) * s.stride;
  for (int field = 0; field < fields; ++field) {
    double v = 0;
    if (field < kSceneFields) v = p.acc[field];
    else if ((field - kSceneFields) / 6 == body) v = p.acc[kSceneFields + (field - kSceneFields) % 6];
    const double total = block_sum(v, warp_sums);
    if (threadIdx.x == 0) out[field] = total;
  }
}

template <class T>
__device__ void book_scene(const DeviceState<T>& s, SceneRecord& rec, const double* total, double dt) {
  double power = 0;
  for (int b = 0; b < rec.body_count; ++b) {
    const int body = rec.first_body + b;
    const StepFrame<T>& fr = s.frames[s.ctl->frame * s.bodies + body];
    const double* w = total + kSceneFields + 6 * b;
    const V3d force = fr.rotation.apply(V3d{w[0], w[1], w[2]});
    const V3d moment = fr.rotation.apply(V3d{w[3], w[4], w[5]});
    // The walls push the particles with -w; they move with V and spin with omega.
    power -= dot(force, fr.velocity) + dot(moment, fr.omega);
    const double now[6] = {force.x, force.y, force.z, moment.x, moment.y, moment.z};
    for (int q = 0; q < 6; ++q) {
      double& end = s.body_end[body * 6 + q];
      s.body_impulse[body * 6 + q] += 0.5 * dt * (end + now[q]);
      end = now[q];
    }
  }
  rec.wall_work += 0.5 * dt * (rec.wall_power + power);
  rec.wall_power = power;
  for (int k = 0; k < kLosses; ++k) rec.losses[k] += total[k];
  rec.elastic = total[kLosses];
}

template <class T>
__global__ void __launch_bounds__(kBlock) book_kernel(DeviceState<T> s, double dt, bool advance) {
  __shared__ double warp_sums[kBlock / 32];
  __shared__ double total[kSceneFields + 6 * kMaxBodiesPerScene];
  SceneRecord& rec = s.scenes_rec[blockIdx.x];
  const bool halt = stopped(s.ctl, sequence(s.ctl, kPhaseBook));
  if (!halt) {
    const int fields = kSceneFields + 6 * rec.body_count;
    for (int field = 0; field < fields; ++field) {
      double v = 0;
      for (int b = static_cast<int>(threadIdx.x); b < rec.block_count; b += kBlock)
        v += s.block_sums[static_cast<size_t>(rec.first_block + b) * s.stride + field];
      const double sum = block_sum(v, warp_sums);
      if (threadIdx.x == 0) total[field] = sum;
    }
    if (threadIdx.x == 0) book_scene(s, rec, total, dt);
  }
  if (threadIdx.x != 0) return;
  __threadfence();
  if (atomicAdd(&s.ctl->books_done, 1u) != gridDim.x - 1) return;
  // The last scene's block: every block has read the clock, so it may move. It moves even
  // after a guard tripped (nothing was booked): the phase sequence must keep growing, or the
  // closing half-kick would rank before the guard and run on the offending forces.
  s.ctl->books_done = 0;
  s.ctl->rebuild = 0;
  if (advance) ++s.ctl->steps;
  ++s.ctl->frame;
  ++s.ctl->evaluations;
}

int grid_of(int n) { return (n + kBlock - 1) / kBlock; }

}  // namespace

template <class T>
void launch_forces(const DeviceState<T>& s, T dt, cudaStream_t st) {
  forces_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s, dt);
}

template <class T>
void launch_book(const DeviceState<T>& s, double dt, bool advance, cudaStream_t st) {
  book_kernel<T><<<s.scenes, kBlock, 0, st>>>(s, dt, advance);
}

template void launch_forces<float>(const DeviceState<float>&, float, cudaStream_t);
template void launch_forces<double>(const DeviceState<double>&, double, cudaStream_t);
template void launch_book<float>(const DeviceState<float>&, double, bool, cudaStream_t);
template void launch_book<double>(const DeviceState<double>&, double, bool, cudaStream_t);

}  // namespace pdsim::cuda
