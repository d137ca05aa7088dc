// Contact forces per reduction block, and the booking that closes a step: `lanes` threads per
// particle (one with Mindlin history) walk its walls and its full neighbour list and call the
// same evaluate_contact as the CPU backend. Each pair is evaluated from both sides (no atomics,
// no reaction pass); each side books half of the pair's energies. A particle's lanes split its
// walls and list as one sequence (walls, then entries; lane q takes items q, q + lanes, ...) and
// sum their forces in a fixed butterfly, so small scenes are not one long serial chain. The
// scene's blocks are then summed in a fixed order and booked (losses, wall work, wrench;
// scene_booking.cuh); the last scene to be booked moves the clock. Device functions shared by the graph path's force kernel and the
// persistent kernel.
#pragma once

#include <climits>
#include <type_traits>

#include "dem/cuda/ball.cuh"
#include "dem/cuda/block_sums.cuh"
#include "dem/cuda/contact_laws.cuh"
#include "dem/cuda/fixed_load.cuh"
#include "dem/cuda/integrate_phases.cuh"
#include "dem/cuda/scene_booking.cuh"
#include "dem/cuda/scene_tables.cuh"
#include "dem/cuda/step_guards.cuh"

namespace pdsim::cuda {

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

// What a contact needs of a listed neighbour besides its ball, loaded ahead by a ListReader
// with kEager.
template <class T>
struct PartnerMotion {
  V3<T> v_pred, w_pred, v, w;
  T mass;
  int material;
};

// A grain's list count and its first kAhead + 1 slots (from `first`, by `lanes`), as a ListReader
// starts from them. The persistent kernel at one block per SM keeps them in registers while the
// list stands, so a step's first list loads are the partners' balls. Without the grain (padding),
// a count of 0.
template <int kAhead>
struct ListHead {
  int count = 0;
  int j[kAhead + 1] = {};
};

template <int kAhead, class T>
__device__ __forceinline__ ListHead<kAhead> list_head(const DeviceState<T>& s, int i, int first, int lanes, bool live) {
  ListHead<kAhead> h;
  h.count = live ? s.nbr_count[i] : 0;
#pragma unroll
  for (int q = 0; q <= kAhead; ++q) h.j[q] = s.nbr[min(first + q * lanes, s.nbr_cap - 1) * s.n + i];
  return h;
}

// Entry k of particle i's neighbour list (k = first, first + lanes, ...): its index and ball.
// Most entries are not in contact, so an entry is two dependent loads and a compare. Running
// kAhead entries ahead, the loads are issued before they are needed (the balls of the next kAhead
// entries, the indices of one more), at the cost of 5 registers an entry (float) held across the
// loop. kEager: the rest of what a contact reads of the next entry (PartnerMotion) is in flight
// as well (14 registers more), and the first loads do not wait for the list's count: every slot
// of the list holds some grain's index (zeroed when allocated, then written by build_list only),
// so a slot past the count costs a wasted load, not a wrong one.
template <class T, int kAhead, bool kEager = false>
struct ListReader {
  static constexpr bool kMotion = kEager;
  const DeviceState<T>& s;
  const Motion<T>& motion;
  int i, lanes, listed;
  int j_next[kAhead + 1] = {};  // entries k, k + lanes, ..., k + kAhead lanes (k: the next read)
  Ball<T> b_next[kAhead] = {};
  PartnerMotion<T> m_next{};    // entry k's, with kEager
  // `head`: the count and first slots held by the caller (kEager), or null to load them.
  __device__ ListReader(const DeviceState<T>& state, const Motion<T>& m, int particle, int first, int lane_count,
                        int count, const ListHead<kAhead>* head)
      : s(state), motion(m), i(particle), lanes(lane_count), listed(count) {
#pragma unroll
    for (int q = 0; q <= kAhead; ++q) {
      if constexpr (kEager) j_next[q] = head ? head->j[q] : s.nbr[min(first + q * lanes, s.nbr_cap - 1) * s.n + i];
      else if (first + q * lanes < listed) j_next[q] = s.nbr[(first + q * lanes) * s.n + i];
    }
#pragma unroll
    for (int q = 0; q < kAhead; ++q)
      if (kEager || first + q * lanes < listed) b_next[q] = load_ball(&motion.ball[j_next[q]]);
    if constexpr (kEager) m_next = partner_motion(j_next[0]);
  }
  __device__ __forceinline__ PartnerMotion<T> partner_motion(int j) const {
    return PartnerMotion<T>{motion.v_pred[j], motion.w_pred[j], motion.v[j], motion.w[j], fixed(&s.mass[j]),
                            fixed(&s.material[j])};
  }
  __device__ __forceinline__ void next(int k, int& j, Ball<T>& b, PartnerMotion<T>& pm) {
    j = j_next[0];
    b = b_next[0];
    if constexpr (kEager) pm = m_next;
#pragma unroll
    for (int q = 0; q < kAhead; ++q) j_next[q] = j_next[q + 1];
#pragma unroll
    for (int q = 0; q + 1 < kAhead; ++q) b_next[q] = b_next[q + 1];
    if (k + kAhead * lanes < listed) b_next[kAhead - 1] = load_ball(&motion.ball[j_next[kAhead - 1]]);
    if (k + (kAhead + 1) * lanes < listed) j_next[kAhead] = s.nbr[(k + (kAhead + 1) * lanes) * s.n + i];
    if constexpr (kEager)
      if (k + lanes < listed) m_next = partner_motion(j_next[0]);
  }
};

// Not running ahead: each entry's loads as it is read.
template <class T>
struct ListReader<T, 0, false> {
  static constexpr bool kMotion = false;
  const DeviceState<T>& s;
  const Motion<T>& motion;
  int i;
  __device__ ListReader(const DeviceState<T>& state, const Motion<T>& m, int particle, int, int, int,
                        const ListHead<0>*)
      : s(state), motion(m), i(particle) {}
  __device__ __forceinline__ void next(int k, int& j, Ball<T>& b, PartnerMotion<T>&) {
    j = s.nbr[k * s.n + i];
    b = load_ball(&motion.ball[j]);
  }
};

// What a grain's step reads of the grain itself, loaded together at the step's start (kEager of
// ParticleWork): loaded where each is used, they were chains of round trips behind the grid
// barrier (the cavity, then its body's frame; the forces, then the drift's inputs).
template <class T>
struct GrainAtStart {
  PartnerMotion<T> m;  // its v_pred, w_pred, v, w, mass and material
  T inv_mass, inv_inertia;
  FrameAcceleration<T> frame;
  DriftInputs<T> drift;  // its ball too
};

// kEarlyLoads: what no kernel writes (fixed_load.cuh) on the read-only path, and the list's first
// loads before the walls (10^4: 13.45 -> 12.5 us a step on an H100). Off where registers are too
// tight: the persistent kernel at 3 blocks per SM spilled more with them (10^5: 33.9 -> 37.6 us).
// docs/PERFORMANCE.md, Design of the CUDA kernels; both runs of 4000 steps.
// kEager: the grain's cavity held by the caller, and its own data loaded at the start
// (GrainAtStart, load_own), where registers allow.
template <class T, class Laws, bool kEarlyLoads, class Tables, bool kEager = false>
struct ParticleWork {
  const DeviceState<T>& s;
  const Motion<T>& motion;  // the buffer this step's forces read
  int i, lane, lanes, cur, nxt, count = 0;
  unsigned long long seq;
  // This particle's share of the sums, in the step's precision (a few terms each; the block sums
  // are double): float fields take half the registers of double ones.
  T acc[kOwnFields] = {};
  V3<T> f{}, tq{};
  V3<T> damping{};  // the normal damping part of f (ContactResult::damping_force), for finish
  // The first guard this lane hit, in the CPU's order (walls, then list entries); the group's
  // earliest is recorded, so the report does not depend on how the list was split.
  int order = 0, guard_order = INT_MAX, guard_partner = 0;
  GuardKind guard_kind{};
  double guard_value = 0;
  bool guarded = false;  // a lane of the group hit a guard (settle_group)
  int c = -1;            // kEager: the grain's cavity, from the caller
  GrainAtStart<T> me{};  // kEager: after load_own

  // What no kernel writes, on the read-only path with kEarlyLoads (fixed_load.cuh).
  template <class S>
  __device__ static __forceinline__ decltype(auto) held(const S* p) { return fixed<kEarlyLoads>(p); }

  // The grain's own data: from `me` with kEager, else loaded where used.
  __device__ __forceinline__ int cavity() const { if constexpr (kEager) return c; else return held(&s.cavity[i]); }
  __device__ __forceinline__ Ball<T> own_ball() const { if constexpr (kEager) return me.drift.ball; else return load_ball(&motion.ball[i]); }
  __device__ __forceinline__ V3<T> own_x() const { if constexpr (kEager) return me.drift.ball.x; else return motion.ball[i].x; }
  __device__ __forceinline__ V3<T> own_low() const { return motion.low[i]; }  // float only
  __device__ __forceinline__ V3<T> own_v_pred() const { if constexpr (kEager) return me.m.v_pred; else return motion.v_pred[i]; }
  __device__ __forceinline__ V3<T> own_w_pred() const { if constexpr (kEager) return me.m.w_pred; else return motion.w_pred[i]; }
  __device__ __forceinline__ V3<T> own_v() const { if constexpr (kEager) return me.m.v; else return motion.v[i]; }
  __device__ __forceinline__ V3<T> own_w() const { if constexpr (kEager) return me.m.w; else return motion.w[i]; }
  __device__ __forceinline__ T own_mass() const { if constexpr (kEager) return me.m.mass; else return held(&s.mass[i]); }
  __device__ __forceinline__ int own_material() const { if constexpr (kEager) return me.m.material; else return held(&s.material[i]); }
  __device__ __forceinline__ T own_inv_mass() const { if constexpr (kEager) return me.inv_mass; else return held(&s.inv_mass[i]); }
  __device__ __forceinline__ T own_inv_inertia() const { if constexpr (kEager) return me.inv_inertia; else return held(&s.inv_inertia[i]); }
  __device__ __forceinline__ decltype(auto) frame(const StepCount& k) const {
    if constexpr (kEager) return (me.frame);
    else return held(&s.frames[k.frame * s.bodies + Tables::body(s, cavity())].accel);
  }

  // kEager, a live grain: its own data at clock k, all loads at once (its cavity is known).
  __device__ __forceinline__ void load_own(const StepCount& k) {
    me.m = PartnerMotion<T>{motion.v_pred[i], motion.w_pred[i], motion.v[i], motion.w[i], held(&s.mass[i]),
                            held(&s.material[i])};
    me.inv_mass = held(&s.inv_mass[i]);
    me.inv_inertia = held(&s.inv_inertia[i]);
    me.frame = held(&s.frames[k.frame * s.bodies + Tables::body(s, c)].accel);
    me.drift = DriftInputs<T>{load_ball(&motion.ball[i]), me.m.v, me.m.w, Tables::speed_limit2(s, c),
                              Tables::searched(s, c), s.x_ref[i]};
  }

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
    damping = group_sum(damping, lanes);
    int first = guard_order;
    for (int off = lanes / 2; off > 0; off /= 2) first = min(first, __shfl_xor_sync(0xffffffffu, first, off, lanes));
    guarded = first != INT_MAX;
    if (guarded && guard_order == first) record_guard(s, i, seq, guard_kind, guard_value, guard_partner);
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

  __device__ __forceinline__ int wall_count() const { return Tables::surface_count(s, cavity()); }

  // This lane's walls (lane, lane + lanes, ...).
  __device__ __forceinline__ void walls(T dt) {
    const int c = cavity();
    const Ball<T> bi = own_ball();
    const V3<T> xi = bi.x;
    const T ri = bi.r;
    V3<T> low{};
    if constexpr (kCarriesLowPart<T>) low = own_low();
    V3<T> fw{}, tw{};
    const int count = Tables::surface_count(s, c), first = Tables::first_surface(s, c);
    for (int w = first + lane; w < first + count; w += lanes) {
      order = w - first;
      ContactGeometry<T> g;
      T d;
      if constexpr (kCarriesLowPart<T>) d = surface_distance(Tables::surface(s, w), xi, low, &g.n);
      else d = surface_distance(Tables::surface(s, w), xi, &g.n);
      if (d >= ri) continue;
      if (d < T(0)) guard(GuardKind::kEscape, d, w);
      g.delta = ri - d;
      if (g.delta > Tables::overlap_limit(s, c) * ri) guard(GuardKind::kOverlap, g.delta / ri, -1 - w);
      g.arm_i = d > T(0) ? d : T(0);
      g.r_eff = ri;
      g.m_eff = own_mass();
      const ContactMotion<T> m{own_v_pred(), own_w_pred(), V3<T>{}, own_v(), own_w(), V3<T>{}};
      const PairLaw<T>& law = Tables::law(s, own_material() * s.n_materials + Tables::wall_material(s, c));
      V3<T>* slot = history_slot(-1 - w);
      const ContactResult<T> r = evaluate_contact(Laws::config(s.config), law, g, m, slot, dt);
      fw += r.force;
      tw += r.torque;
      damping += r.damping_force;
      book(r, slot, T(1));
    }
    f += fw;
    tq += tw;
    // The walls get the opposite force and angular impulse about the body origin.
    const V3<T> moment = cross(xi, fw) + tw;
    acc[6] -= fw.x; acc[7] -= fw.y; acc[8] -= fw.z;
    acc[9] -= moment.x; acc[10] -= moment.y; acc[11] -= moment.z;
  }

  // This lane's `listed` list entries: first, first + lanes, ..., from `list`, whose first loads
  // the caller issued before the walls.
  template <class Reader>
  __device__ __forceinline__ void particles(T dt, int first, int listed, Reader& list) {
    static_assert(Reader::kMotion == kEager, "kEager: the partners' motion comes with the list");
    const Ball<T> bi = own_ball();
    const V3<T> xi = bi.x;
    const T ri = bi.r;
    const T overlap_limit = Tables::overlap_limit(s, cavity());
    V3<T> low{};
    if constexpr (kCarriesLowPart<T>) low = own_low();
    for (int e = first; e < listed; e += lanes) {
      order = kNeighbourOrder + e;
      int j;
      Ball<T> bj;
      PartnerMotion<T> pm;
      list.next(e, j, bj, pm);
      V3<T> d = xi - bj.x;
      const T rj = bj.r;
      const T reach = ri + rj;
      T dist2 = norm2(d);
      if constexpr (kCarriesLowPart<T>) {  // as the CPU backend: the low parts near contact only
        if (dist2 >= reach * reach * T(kLowPartGate)) continue;
        d = compensated_offset(xi, low, bj.x, motion.low[j]);
        dist2 = norm2(d);
      }
      if (dist2 >= reach * reach || dist2 <= T(0)) continue;
      const T dist = sqrt(dist2);
      if (dist >= reach) continue;  // the root rounded to reach: no overlap (as the CPU backend)
      ContactGeometry<T> g;
      g.n = d * (T(1) / dist);
      g.delta = reach - dist;
      const T r_small = ri < rj ? ri : rj;
      // Raised by the pair's owner only (the smaller id), the grain the CPU's half list names.
      if (g.delta > overlap_limit * r_small && held(&s.id[i]) < held(&s.id[j]))
        guard(GuardKind::kOverlap, g.delta / r_small, held(&s.id[j]));
      g.arm_i = ri - T(0.5) * g.delta;
      g.arm_j = rj - T(0.5) * g.delta;
      g.r_eff = ri * rj / reach;
      int law_index;
      ContactMotion<T> m;
      if constexpr (kEager) {
        const PartnerMotion<T>& own = me.m;
        g.m_eff = own.mass * pm.mass / (own.mass + pm.mass);
        m = ContactMotion<T>{own.v_pred - pm.v_pred, own.w_pred, pm.w_pred, own.v - pm.v, own.w, pm.w};
        law_index = own.material * s.n_materials + pm.material;
      } else {
        const T mi = held(&s.mass[i]), mj = held(&s.mass[j]);
        g.m_eff = mi * mj / (mi + mj);
        m = ContactMotion<T>{motion.v_pred[i] - motion.v_pred[j], motion.w_pred[i], motion.w_pred[j],
                             motion.v[i] - motion.v[j], motion.w[i], motion.w[j]};
        law_index = held(&s.material[i]) * s.n_materials + held(&s.material[j]);
      }
      const PairLaw<T>& law = Tables::law(s, law_index);
      V3<T>* slot = history_slot(held(&s.id[j]));
      const ContactResult<T> r = evaluate_contact(Laws::config(s.config), law, g, m, slot, dt);
      f += r.force;
      tq += r.torque;
      damping += r.damping_force;  // whole: the partner settles its own side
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

  // The accelerations, stored (a piece's last step, or the priming evaluation), or, with
  // `drift_next`, taken straight into the next step's drift, into the other buffer. The caller
  // passes drift_next false once a guard of this step is known (of its rebuild, say), and a
  // particle that hit one in these forces does not drift either: a drift's guard must not
  // overwrite the record the winning key points to. A guard of these forces raised in another
  // block may not be visible yet; that does no harm, as the state then stays in this step's
  // buffer (piece_end_buffer). A guard of the next step's drift does not stop the other grains'
  // drifts, as it does not in the drift phase: the state stays in the buffer drifted into, so
  // every grain must get there.
  __device__ __forceinline__ void finish(const StepCount& k, T dt, bool drift_next, int buffer) {
    const FrameAcceleration<T>& fr = frame(k);
    const V3<T> a = f * own_inv_mass() + frame_acceleration(fr, own_x(), own_v_pred());
    const V3<T> wd = s.rotation ? tq * own_inv_inertia() + frame_spin_acceleration(fr, own_w_pred()) : V3<T>{};
    acc[0] += normal_damping_settlement(damping, a, own_v(), own_v_pred(), dt);  // v: v(t + dt/2)
    if (!drift_next || guarded) {
      s.a[i] = a;
      if (s.rotation) s.wdot[i] = wd;
      return;
    }
    if constexpr (kEager) drift_motion(s, i, dt, true, a, wd, motion, s.motion[1 - buffer], k.after(1), me.drift);
    else drift_motion(s, i, dt, true, a, wd, motion, s.motion[1 - buffer], k.after(1));
  }
};

// The grain whose forces thread threadIdx.x of force block `force_block` evaluates (with its
// lanes: blocks * lanes force blocks, each a slice of a particle block).
template <class T>
__device__ __forceinline__ int force_particle(const DeviceState<T>& s, int force_block) {
  const int lanes = s.lanes, particle_block = force_block / lanes;
  return particle_block * kBlock + (force_block % lanes) * (kBlock / lanes) + threadIdx.x / lanes;
}

// Force block `force_block` (blocks * lanes of them) at clock k: its particles' forces from
// motion buffer `buffer`, their accelerations or next drift (ParticleWork::finish) and sums
// (into half `half` of the block sums), then what `close` asks of the scene's last block (the
// booking, the clock's move). Every thread of the block calls it. kListAhead: how far the
// neighbour list is read ahead (ListReader), as registers allow. kWarpClock: the warps' stamps
// (WarpClock), for the persistent kernel only, the one that stamps the list's end for them.
// kStagedTables: the laws, walls and cavities from the block's copy in shared memory
// (scene_tables.cuh), which the persistent kernel makes before its first step. kEager: the
// grain's own data and its list's first entries loaded at once at the start (GrainAtStart,
// ListReader), its cavity `held_cavity`, which the caller loaded (the persistent kernel at one
// block per SM: once a launch); with `head`, its list's count and first slots too, which the
// caller keeps while the list stands (ListHead).
template <class T, class Laws, int kListAhead, bool kWarpClock = false, bool kEarlyLoads = true,
          bool kStagedTables = false, bool kEager = false>
__device__ __forceinline__ void forces_block(const DeviceState<T>& s, const StepCount& k, int force_block, T dt,
                                             double book_dt, bool advance, int half, StepClose close, int buffer,
                                             bool drift_next, int held_cavity = -1,
                                             const ListHead<kListAhead>* head = nullptr) {
  const unsigned long long seq = sequence(k, kPhaseForces);
  if (!stopped(s.ctl, seq)) {  // uniform: earlier phases wrote the key
    const int lanes = s.lanes, particle_block = force_block / lanes;
    const int i = force_particle(s, force_block);
    const int parity = k.evaluations & 1;
    const bool drift = drift_next && !stopped(s.ctl, sequence(k.after(1), kPhaseDrift));  // see finish
    using Tables = std::conditional_t<kStagedTables, StagedTables, GlobalTables<kEarlyLoads>>;
    ParticleWork<T, Laws, kEarlyLoads, Tables, kEager> p{s, s.motion[buffer], i, static_cast<int>(threadIdx.x) % lanes, lanes, parity, 1 - parity, 0, seq};
    const WarpClock clock(kWarpClock ? s.phase_clock : nullptr, force_block);
    if constexpr (kEager) p.c = held_cavity;
    const bool live = p.cavity() >= 0;  // i < n: the grid covers the padded storage exactly
    int early_body_count = 0;  // kEager: the scene's bodies, loaded with the grain's own data
    if constexpr (kEager) {
      if (live) p.load_own(k);
      early_body_count = p.held(&s.scenes_rec[p.held(&s.block_scene[particle_block])].body_count);
    }
    // Item walls + e is entry e: this lane's first is the one at its place in the sequence. With
    // kEarlyLoads the list's count and first entries (read ahead, ListReader) are loaded before
    // the walls, so that the two chains of loads overlap.
    if (kEarlyLoads) {
      const int first = (p.lane - (live ? p.wall_count() : 0)) & (lanes - 1);
      const int listed = head ? head->count : live ? s.nbr_count[i] : 0;
      ListReader<T, kListAhead, kEager> list(s, p.motion, i, first, lanes, listed, head);
      if (live) p.walls(dt);
      clock.mark(kWarpWalls);
      if (live) p.particles(dt, first, listed, list);
    } else {
      if (live) p.walls(dt);
      clock.mark(kWarpWalls);
      const int first = (p.lane - (live ? p.wall_count() : 0)) & (lanes - 1);
      const int listed = live ? s.nbr_count[i] : 0;
      ListReader<T, kListAhead, kEager> list(s, p.motion, i, first, lanes, listed, nullptr);
      if (live) p.particles(dt, first, listed, list);
    }
    clock.mark(kWarpList);
    p.settle_group();
    clock.mark(kWarpSettle);
    int body = -1;
    if (live && p.lane == 0) {
      if (s.history) p.released_springs();
      p.finish(k, dt, drift, buffer);
    }
    clock.mark(kWarpFinish);
    if (live) body = Tables::local_body(s, p.cavity());
    const SceneRecord& rec = s.scenes_rec[p.held(&s.block_scene[particle_block])];
    double* out = block_sums_half(s, half) + static_cast<size_t>(force_block) * s.stride;  // here: no register held across the forces
    if ((kEager ? early_body_count : p.held(&rec.body_count)) == 1) {  // uniform: a block belongs to one scene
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
    clock.add();
  }
  close_step(s, k, force_block, seq, book_dt, advance, half, close);
}

}  // namespace pdsim::cuda
