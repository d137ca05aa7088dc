#include "dem/cuda/cuda_engine.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dem/core/format.h"
#include "dem/core/guard_report.h"
#include "dem/cpu/cell_grid.h"
#include "dem/scene/scene_io.h"
#include "dem/cuda/phase_clock.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

constexpr double kSkin = 0.2;              // neighbour-list skin, in largest radii (as the CPU)
constexpr int kPieceSteps = 1024;          // steps whose frames go up in one copy

// Threads per particle in the force kernel. A small scene is a few blocks of serial neighbour
// walks, so splitting each list over lanes shortens the chain; a large one already fills the
// card. Mindlin history fills its slots in contact order, so it keeps one lane.
// PDSIM_CUDA_LANES (1, 2, 4 or 8) overrides the choice for benchmarks.
int force_lanes(int n, bool history) {
  if (history) return 1;
  if (const char* env = std::getenv("PDSIM_CUDA_LANES")) {
    const int lanes = std::atoi(env);
    if (lanes == 1 || lanes == 2 || lanes == 4 || lanes == 8) return lanes;
    throw SceneError(strf("PDSIM_CUDA_LANES=%s: threads per particle must be 1, 2, 4 or 8; unset it "
                          "to let the backend choose", env));
  }
  // Measured on an H100 (docs/PERFORMANCE.md): 8 lanes best at 10^3, 2 at 10^4, 1 from 10^5.
  return n <= 4096 ? 8 : n <= 32768 ? 2 : 1;
}

// A benchmark switch PDSIM_CUDA_...: 0 or 1, or unset for `unset`; any other value is refused
// with what each setting does.
bool env_switch(const char* name, bool unset, const char* off, const char* on) {
  const char* env = std::getenv(name);
  if (!env) return unset;
  if (std::string(env) == "0" || std::string(env) == "1") return std::string(env) == "1";
  throw SceneError(strf("%s=%s: must be 0 (%s) or 1 (%s); unset it to let the backend choose", name, env,
                        off, on));
}

// Small scenes run as one cooperative kernel per piece when their force blocks fit on the card
// at once (docs/PERFORMANCE.md); PDSIM_CUDA_PERSISTENT=0 keeps them on graphs, for benchmarks.
bool use_persistent() {
  return env_switch("PDSIM_CUDA_PERSISTENT", true, "CUDA graphs only", "a persistent kernel where the scene fits");
}

int padded(int count) { return std::max(1, (count + kBlock - 1) / kBlock) * kBlock; }

template <class T>
WallSurface<T> to_precision(const WallSurface<double>& s) {
  return {s.kind, V3<T>(s.origin), V3<T>(s.direction), static_cast<T>(s.radius)};
}

// Centres at least one (slightly overlapped) smallest diameter apart: along each axis of a
// cell at most floor(cell / spacing) + 1 of them (a cell of 1.1 diameters holds 8, at corners).
int cell_capacity(double cell, double r_min) {
  const int per_axis = static_cast<int>(std::floor(cell / (2 * r_min * 0.8))) + 1;
  return std::max(8, per_axis * per_axis * per_axis);
}

// Grains of the smallest radius packed at 74% in the ball a neighbour's centre can reach.
int neighbour_capacity(double r_max, double r_min, double skin) {
  const double reach = r_max + 2 * r_min + skin;
  const double bound = 0.74 * std::pow(reach / r_min, 3.0);
  return std::max(16, (static_cast<int>(std::ceil(bound)) + 5) / 4 * 4);
}

// PDSIM_CUDA_GENERIC_LAWS=1 runs the one force kernel that reads the contact laws at run time
// instead of the kernel compiled for the scene's laws (contact_laws.cuh), for benchmarks.
bool generic_laws_wanted() {
  return env_switch("PDSIM_CUDA_GENERIC_LAWS", false, "kernels compiled for the scene's contact laws",
                    "one kernel for all laws");
}

// PDSIM_CUDA_BOOK_ASIDE=0 books a one-scene persistent step in its last force block, on the
// critical path, instead of in a block of its own during the next step (benchmarks).
bool book_aside_wanted() {
  return env_switch("PDSIM_CUDA_BOOK_ASIDE", true, "the last force block books each step",
                    "a block of its own books each step during the next");
}

// PDSIM_CUDA_PHASE_CLOCK=1: the persistent kernel stamps its phases and the engine prints their
// split per step when it closes (benchmarks; docs/PERFORMANCE.md).
bool phase_clock_wanted() {
  return env_switch("PDSIM_CUDA_PHASE_CLOCK", false, "unclocked", "print the persistent kernel's split of a step by phase");
}

// The clock's sums per step, one line on stderr, with the launch they came from.
void print_phase_clock(const std::vector<unsigned long long>& c, const PersistentLaunch& launch) {
  const double steps = static_cast<double>(std::max<unsigned long long>(1, c[kClockSteps]));
  const auto us = [&](int slot) { return 1e-3 * static_cast<double>(c[static_cast<size_t>(slot)]) / steps; };
  const double rebuilds = static_cast<double>(c[kClockRebuilds]);
  std::fprintf(stderr,
               "pdsim cuda phase clock: %llu steps in %llu launches; us per step: drift %.2f, rebuild "
               "%.2f (%.1f%% of steps), forces %.2f, handoff %.2f, booking %.2f, tail %.2f; in kernels "
               "%.2f; booked aside %.2f; grid %d blocks, %d per SM\n",
               c[kClockSteps], c[kClockLaunches], us(kClockDrift), us(kClockRebuild), 100 * rebuilds / steps,
               us(kClockForces), us(kClockHandoff), us(kClockBooking), us(kClockTail), us(kClockKernel),
               us(kClockAside), launch.grid, launch.blocks_per_sm);
}

template <class T>
size_t phase_clock_warp_slots(const DeviceState<T>& s) {
  return static_cast<size_t>(s.blocks) * s.lanes * kClockWarpsPerBlock * kWarpSlots;
}

// The force warps' split of the forces phase (WarpClock), per step: the mean over the warps and
// the slowest warp's, one line on stderr.
void print_warp_clock(const std::vector<unsigned long long>& c) {
  const size_t warps = (c.size() - kClockSlots) / kWarpSlots;
  if (warps == 0) return;
  const double count = static_cast<double>(warps);
  const double steps = static_cast<double>(c[kClockSteps]);
  static const char* const names[] = {"start", "walls", "list", "settle", "finish", "sums"};
  std::string line = "pdsim cuda warp clock: us per step, mean / slowest of " + std::to_string(warps) + " warps:";
  double total_mean = 0, total_max = 0;
  std::vector<double> total(warps, 0);
  for (int k = kWarpStart; k <= kWarpSums; ++k) {
    double sum = 0, most = 0;
    for (size_t w = 0; w < warps; ++w) {
      const double us = 1e-3 * static_cast<double>(c[kClockSlots + w * kWarpSlots + k]) / steps;
      sum += us;
      most = std::max(most, us);
      total[w] += us;
    }
    char part[64];
    std::snprintf(part, sizeof part, " %s %.2f / %.2f,", names[k], sum / count, most);
    line += part;
  }
  for (double t : total) total_mean += t / count, total_max = std::max(total_max, t);
  char end[64];
  std::snprintf(end, sizeof end, " all %.2f / %.2f\n", total_mean, total_max);
  std::fputs((line + end).c_str(), stderr);
}

// PDSIM_CUDA_DRIFT_IN_FORCES=1 (the default) drifts each step after a piece's first in the forces
// phase before it, through two motion buffers (Motion). It gives the same bits as 0, which drifts
// every step in a phase of its own, in 5-15% less time a step on an H200 (docs/PERFORMANCE.md,
// Design of the CUDA kernels), for 64 B a grain more in float. 0 stays as the reference the bit
// tests use.
bool drift_in_forces_wanted() {
  return env_switch("PDSIM_CUDA_DRIFT_IN_FORCES", true, "each step drifts in a phase of its own",
                    "each step after a piece's first drifts in the forces before it");
}

}  // namespace

template <class T>
CudaEngine<T>::CudaEngine(std::vector<std::shared_ptr<const SceneSetup>> setups, uint64_t resort_every)
    : resort_every_(resort_every) {
  for (auto& s : setups) slots_.push_back(SceneSlot{std::move(s)});
  build_layout();
  allocate();  // refuses a scene too large for the card before anything is allocated
  check(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking), "creating a stream");
  upload_initial();
  if (use_persistent()) persistent_ = persistent_launch(state_);
}

template <class T>
CudaEngine<T>::~CudaEngine() {
  std::vector<unsigned long long> clock(phase_clock_.size());
  // After the work still queued (the stream is non-blocking; see DeviceBuffer::download).
  if (phase_clock_.size() > 0 && cudaStreamSynchronize(stream_) == cudaSuccess &&
      cudaMemcpy(clock.data(), phase_clock_.get(), phase_clock_.bytes(), cudaMemcpyDeviceToHost) == cudaSuccess &&
      clock[kClockSteps] > 0) {
    print_phase_clock(clock, persistent_);
    print_warp_clock(clock);
  }
  for (auto& g : graphs_) cudaGraphExecDestroy(g.second);
  for (cudaGraphExec_t g : reorder_graphs_)
    if (g) cudaGraphExecDestroy(g);
  if (stream_) cudaStreamDestroy(stream_);
}

template <class T>
void CudaEngine<T>::build_layout() {
  const SceneSetup& s0 = *slots_[0].setup;
  dt_double_ = s0.time_step.dt;
  dt_ = static_cast<T>(dt_double_);
  CavitySet merged;
  std::vector<ParticleInit> particles;
  int materials = 0, bodies = 0;
  for (const SceneSlot& slot : slots_) materials += slot.setup->table.size();
  laws_.assign(static_cast<size_t>(materials) * materials, PairLaw<T>{});
  for (size_t k = 0; k < slots_.size(); ++k) {
    SceneSlot& slot = slots_[k];
    const SceneSetup& s = *slot.setup;
    const auto same = [&](bool ok, const char* what) {
      if (!ok) throw SceneError(strf("batch: scene %zu (`%s`) differs from scene 0 in %s; a CUDA "
                                     "batch advances its scenes with one kernel: give them the same %s",
                                     k, s.scene.name().c_str(), what, what));
    };
    same(s.time_step.dt == dt_double_, "time step");
    same(s.table.config().normal == s0.table.config().normal &&
             s.table.config().tangential == s0.table.config().tangential &&
             s.table.config().rolling == s0.table.config().rolling, "contact model");
    same(s.needs_rotation == s0.needs_rotation && s.needs_history == s0.needs_history, "friction model");
    if (s.body_count > kMaxBodiesPerScene)
      throw SceneError(strf("bodies: %d bodies, the CUDA backend takes at most %d per scene; split "
                            "the scene or run it on --backend cpu", s.body_count, kMaxBodiesPerScene));
    slot.first = n_;
    slot.count = static_cast<int>(s.particles.size());
    slot.padded = padded(slot.count);
    slot.first_cavity = static_cast<int>(merged.cavities.size());
    slot.first_material = k == 0 ? 0 : slots_[k - 1].first_material + slots_[k - 1].setup->table.size();
    slot.first_body = bodies;
    const int m = s.table.size();
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        laws_[static_cast<size_t>(slot.first_material + a) * materials + slot.first_material + b] =
            PairLaw<T>(s.table.law(a, b));
    const int first_surface = static_cast<int>(surfaces_.size());
    slot.first_surface = first_surface;
    for (const WallSurface<double>& w : s.cavities.surfaces) {
      surfaces_.push_back(to_precision<T>(w));
      merged.surfaces.push_back(w);
    }
    for (const CavityModel& c : s.cavities.cavities) {
      CavityModel g = c;
      g.first_surface += first_surface;
      g.body += bodies;
      merged.cavities.push_back(g);
      cav_first_surface_.push_back(g.first_surface);
      cav_surface_count_.push_back(c.surface_count);
      cav_body_.push_back(g.body);
      cav_local_body_.push_back(c.body);
      cav_wall_material_.push_back(slot.first_material + c.wall_material);
      cav_overlap_limit_.push_back(static_cast<T>(s.guards.max_overlap_fraction));
      cav_speed_limit2_.push_back(static_cast<T>(s.guards.max_speed * s.guards.max_speed));
    }
    for (int blk = 0; blk < slot.padded / kBlock; ++blk) block_scene_.push_back(static_cast<int>(k));
    for (const ParticleInit& q : s.particles) {
      ParticleInit p = q;
      p.cavity += slot.first_cavity;
      particles.push_back(p);
    }
    bodies += s.body_count;
    n_ += slot.padded;
  }
  state_.n = n_;
  state_.blocks = n_ / kBlock;
  state_.scenes = static_cast<int>(slots_.size());
  state_.bodies = bodies;
  state_.n_materials = materials;
  state_.n_surfaces = static_cast<int>(surfaces_.size());
  state_.n_cavities = static_cast<int>(cav_body_.size());
  state_.config = s0.table.config();
  state_.generic_laws = generic_laws_wanted();
  state_.book_aside = book_aside_wanted();
  state_.drift_in_forces = drift_in_forces_wanted();
  state_.rotation = s0.needs_rotation;
  state_.history = s0.needs_history;
  state_.lanes = force_lanes(n_, state_.history);
  double r_max = 0, r_min = 1e300;
  for (const ParticleInit& q : particles) { r_max = std::max(r_max, q.radius); r_min = std::min(r_min, q.radius); }
  if (particles.empty()) r_max = r_min = 1;
  state_.skin = kSkin * r_max;
  state_.half_skin2 = 0.25 * state_.skin * state_.skin;
  CellGrid grid;
  grid.configure(merged, particles, state_.skin);
  grids_ = grid.grids();
  cells_ = std::max(1, grid.cell_count());
  double widest = 0;
  for (const CavityGrid& g : grids_) if (g.active) widest = std::max(widest, g.cell);
  state_.cells = cells_;
  state_.cell_cap = cell_capacity(std::max(widest, 2 * r_min), r_min);
  state_.nbr_cap = neighbour_capacity(r_max, r_min, state_.skin);
  state_.stride = kSceneFields + 6 * kMaxBodiesPerScene;
  int device = 0, sms = 0;
  check(cudaGetDevice(&device), "finding the device");
  check(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device), "counting the SMs");
  state_.rebuild_blocks = 4 * std::max(1, sms);
  // Host image of the whole batch, padding (cavity -1) after each scene's particles.
  ParticleArrays<T>& p = initial_;
  for (const SceneSlot& slot : slots_) {
    const SceneSetup& s = *slot.setup;
    for (int i = 0; i < slot.padded; ++i) {
      const bool real = i < slot.count;
      const ParticleInit q = real ? s.particles[static_cast<size_t>(i)] : ParticleInit{};
      const double r = real ? q.radius : 1.0;
      const double m = real ? s.table.material(q.material).density() * 4.0 / 3.0 * M_PI * r * r * r : 1.0;
      p.x.push_back(V3<T>(q.position));
      if (kCarriesLowPart<T>) p.x_low.push_back(V3<T>(q.position - V3d(p.x.back())));
      p.v.push_back(V3<T>(q.velocity));
      p.w.push_back(s.needs_rotation ? V3<T>(q.spin) : V3<T>{});
      p.radius.push_back(static_cast<T>(r));
      p.mass.push_back(static_cast<T>(m));
      p.inv_mass.push_back(static_cast<T>(1 / m));
      p.inv_inertia.push_back(static_cast<T>(1 / (0.4 * m * r * r)));
      p.material.push_back(real ? slot.first_material + q.material : 0);
      p.cavity.push_back(real ? slot.first_cavity + q.cavity : -1);
      p.id.push_back(i);
      p.probe.push_back(real && q.probe ? 1 : 0);
    }
  }
}

// Every buffer whose size grows with the scene, in one list: counted first (check_fits), then
// allocated, so that the figure a refusal names is the allocation's own.
template <class T>
template <class Take>
void CudaEngine<T>::take_state_buffers(Take take) {
  const size_t n = static_cast<size_t>(n_);
  take(balls_, n);
  for (auto* b : {&v_, &w_, &a_, &wdot_, &v_pred_, &w_pred_}) take(*b, n);
  if (state_.drift_in_forces) {
    take(next_balls_, n);
    for (auto* b : {&next_v_, &next_v_pred_}) take(*b, n);
    if (kCarriesLowPart<T>) take(next_x_low_, n);
    if (state_.rotation)
      for (auto* b : {&next_w_, &next_w_pred_}) take(*b, n);
  }
  for (auto* b : {&mass_, &inv_mass_, &inv_inertia_}) take(*b, n);
  for (auto* b : {&material_, &cavity_, &id_}) take(*b, n);
  if (state_.history)
    for (int q = 0; q < 2; ++q) {
      take(partner_[q], n * kHistory);
      take(contacts_[q], n);
      take(spring_[q], n * kHistory);
      take(spring_energy_[q], n * kHistory);
    }
  take(cell_count_, static_cast<size_t>(cells_));
  take(cell_slots_, static_cast<size_t>(cells_) * state_.cell_cap);
  take(nbr_, n * state_.nbr_cap);
  take(nbr_count_, n);
  take(x_ref_, n);
  if (kCarriesLowPart<T>) take(x_low_, n);
  take(guard_, n);
  frames_capacity_ = kPieceSteps;
  take(frames_, static_cast<size_t>(frames_capacity_) * state_.bodies);
  take(block_sums_, 2 * static_cast<size_t>(state_.blocks) * state_.lanes * state_.stride);  // two halves
  take(body_end_, static_cast<size_t>(state_.bodies) * 6);
  take(body_impulse_, static_cast<size_t>(state_.bodies) * 6);
  take(scenes_rec_, slots_.size());
  take(scene_blocks_done_, slots_.size());
  take(scene_rebuild_, 2 * slots_.size());
  take(group_done_, static_cast<size_t>(state_.blocks) * state_.lanes);
  take(group_sums_, static_cast<size_t>(state_.blocks) * state_.lanes * state_.stride);
  take(control_, 1);
  if (phase_clock_wanted()) take(phase_clock_, kClockSlots + phase_clock_warp_slots(state_));
  for (int q = 0; q < 2; ++q) { take(sort_keys_[q], n); take(sort_order_[q], n); }
  take(sort_temp_, cell_sort_temp_bytes(n_));
  // The widest array permuted by a re-sort: the history's slots, or a ball, or the double reference.
  const size_t widest = std::max({state_.history ? kHistory * sizeof(V3<T>) : 0, sizeof(Ball<T>), sizeof(V3d)});
  take(scratch_, n * widest);
}

// A scene that does not fit on the card is refused before anything is allocated, with the
// figure it needed (the allocation's, neighbour capacity and cell bins included).
template <class T>
void CudaEngine<T>::check_fits(size_t bytes) const {
  size_t free_bytes = 0, total_bytes = 0;
  check(cudaMemGetInfo(&free_bytes, &total_bytes), "querying device memory");
  size_t particles = 0;
  for (const SceneSlot& slot : slots_) particles += static_cast<size_t>(slot.count);
  const size_t need = bytes + (64u << 20);  // the kernels' own, the graphs, CUB's launch state
  if (need <= free_bytes) return;
  throw SceneError(strf("particles: %zu particles need about %.2f GiB of device memory (%zu B per particle), "
                        "the card has %.2f GiB free; use fewer particles, float precision, or --backend cpu",
                        particles, static_cast<double>(need) / 1073741824.0, bytes / std::max<size_t>(1, particles),
                        static_cast<double>(free_bytes) / 1073741824.0));
}

template <class T>
void CudaEngine<T>::allocate() {
  size_t need = 0;
  take_state_buffers([&](auto& buffer, size_t count) {
    need += count * sizeof(typename std::decay_t<decltype(buffer)>::value_type);
  });
  check_fits(need);
  take_state_buffers([](auto& buffer, size_t count) { buffer.resize(count); });
  device_bytes_ = need;
  d_laws_.resize(laws_.size());
  d_surfaces_.resize(std::max<size_t>(1, surfaces_.size()));
  for (auto* b : {&d_cav_first_surface_, &d_cav_surface_count_, &d_cav_body_, &d_cav_local_body_,
                  &d_cav_wall_material_}) b->resize(cav_body_.size());
  d_cav_overlap_limit_.resize(cav_body_.size());
  d_cav_speed_limit2_.resize(cav_body_.size());
  d_grids_.resize(grids_.size());
  d_block_scene_.resize(block_scene_.size());
}

template <class T>
void CudaEngine<T>::upload_initial() {
  d_laws_.upload(stream_, laws_);
  d_surfaces_.upload(stream_, surfaces_);
  d_cav_first_surface_.upload(stream_, cav_first_surface_);
  d_cav_surface_count_.upload(stream_, cav_surface_count_);
  d_cav_body_.upload(stream_, cav_body_);
  d_cav_local_body_.upload(stream_, cav_local_body_);
  d_cav_wall_material_.upload(stream_, cav_wall_material_);
  d_cav_overlap_limit_.upload(stream_, cav_overlap_limit_);
  d_cav_speed_limit2_.upload(stream_, cav_speed_limit2_);
  d_grids_.upload(stream_, grids_);
  d_block_scene_.upload(stream_, block_scene_);
  const ParticleArrays<T>& p = initial_;
  balls_.upload(stream_, to_balls(p.x, p.radius)); v_.upload(stream_, p.v); w_.upload(stream_, p.w);
  if (kCarriesLowPart<T>) x_low_.upload(stream_, p.x_low);
  mass_.upload(stream_, p.mass); inv_mass_.upload(stream_, p.inv_mass);
  inv_inertia_.upload(stream_, p.inv_inertia);
  material_.upload(stream_, p.material); cavity_.upload(stream_, p.cavity); id_.upload(stream_, p.id);
  std::vector<SceneRecord> rec(slots_.size(), SceneRecord{});
  for (size_t k = 0; k < slots_.size(); ++k) {
    rec[k].first_body = slots_[k].first_body;
    rec[k].body_count = slots_[k].setup->body_count;
    rec[k].first_block = slots_[k].first / kBlock;
    rec[k].block_count = slots_[k].padded / kBlock;
  }
  scenes_rec_.upload(stream_, rec);
  Control c{};
  c.guard_key = kNoGuard;
  c.rebuild[0] = 1;  // the priming evaluation's
  control_.upload(stream_, std::vector<Control>{c});

  DeviceState<T>& s = state_;
  s.motion[0] = Motion<T>{balls_.get(), v_.get(), w_.get(), v_pred_.get(), w_pred_.get(),
                          kCarriesLowPart<T> ? x_low_.get() : nullptr};
  s.motion[1] = s.motion[0];  // without drift_in_forces, never read
  if (state_.drift_in_forces)
    s.motion[1] = Motion<T>{next_balls_.get(), next_v_.get(), state_.rotation ? next_w_.get() : w_.get(),
                            next_v_pred_.get(), state_.rotation ? next_w_pred_.get() : w_pred_.get(),
                            kCarriesLowPart<T> ? next_x_low_.get() : nullptr};
  s.a = a_.get(); s.wdot = wdot_.get();
  s.mass = mass_.get(); s.inv_mass = inv_mass_.get();
  s.inv_inertia = inv_inertia_.get();
  s.material = material_.get(); s.cavity = cavity_.get(); s.id = id_.get();
  for (int q = 0; q < 2; ++q) {
    s.partner[q] = partner_[q].get(); s.contacts[q] = contacts_[q].get();
    s.spring[q] = spring_[q].get(); s.spring_energy[q] = spring_energy_[q].get();
  }
  s.laws = d_laws_.get(); s.surfaces = d_surfaces_.get();
  s.cav_first_surface = d_cav_first_surface_.get(); s.cav_surface_count = d_cav_surface_count_.get();
  s.cav_body = d_cav_body_.get(); s.cav_local_body = d_cav_local_body_.get();
  s.cav_wall_material = d_cav_wall_material_.get();
  s.cav_overlap_limit = d_cav_overlap_limit_.get(); s.cav_speed_limit2 = d_cav_speed_limit2_.get();
  s.grids = d_grids_.get();
  s.cell_count = cell_count_.get(); s.cell_slots = cell_slots_.get();
  s.nbr = nbr_.get(); s.nbr_count = nbr_count_.get(); s.x_ref = x_ref_.get();
  s.frames = frames_.get();
  s.block_sums = block_sums_.get(); s.block_scene = d_block_scene_.get();
  s.scenes_rec = scenes_rec_.get(); s.scene_blocks_done = scene_blocks_done_.get();
  s.group_done = group_done_.get(); s.group_sums = group_sums_.get();
  s.body_end = body_end_.get(); s.body_impulse = body_impulse_.get();
  s.guard = guard_.get(); s.ctl = control_.get();
  s.scene_rebuild = scene_rebuild_.get();
  std::vector<int> stale(scene_rebuild_.size(), 0);  // every scene's, as c.rebuild[0] above
  std::fill(stale.begin(), stale.begin() + static_cast<std::ptrdiff_t>(slots_.size()), 1);
  scene_rebuild_.upload(stream_, stale);
  if (phase_clock_.size() > 0) {
    phase_clock_.upload(stream_, std::vector<unsigned long long>(phase_clock_.size(), 0));
    s.phase_clock = phase_clock_.get();
  }
  d_state_.resize(1);
  s.self = d_state_.get();
  d_state_.upload(stream_, std::vector<DeviceState<T>>{s});
}

template class CudaEngine<float>;
template class CudaEngine<double>;

}  // namespace pdsim::cuda
