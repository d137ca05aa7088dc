// The CUDA engine's stepping: frames per piece, graphs of steps or one persistent kernel per
// piece, re-sorting, guards, results.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "dem/core/body_frame.h"
#include "dem/core/format.h"
#include "dem/core/guard_report.h"
#include "dem/cuda/cuda_engine.h"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

// The longest graph: a piece (up to the re-sort interval, or kPieceSteps) runs as graphs of at
// most this many steps, each with its own closing kick and opening drift.
constexpr int kGraphSteps = 100;

template <class T>
StepFrame<T> frame_of(const BodyKinematics& k, const V3d& gravity) {
  StepFrame<T> f;
  f.accel = body_frame<T>(k, gravity);
  f.rotation = k.rotation;
  f.velocity = k.velocity;
  f.omega = k.omega;
  return f;
}

}  // namespace

template <class T>
Control CudaEngine<T>::read_control() const {
  Control c{};
  check(cudaMemcpyAsync(&c, control_.get(), sizeof c, cudaMemcpyDeviceToHost, stream_), "reading the clock");
  check(cudaStreamSynchronize(stream_), "running the steps");
  return c;
}

namespace {
// The sources of set_control_word: static, so each is still there whenever its copy reads it.
// (The API promises that a pageable source has been taken on return only for the synchronous
// copy.)
constexpr int kControlWords[2] = {0, 1};
}  // namespace

// Sets the int field at `offset` of the clock to 0 or 1, in stream order and without a wait
// (a wait here cost a host round trip per re-sort).
template <class T>
void CudaEngine<T>::set_control_word(size_t offset, bool value) {
  check(cudaMemcpyAsync(reinterpret_cast<char*>(control_.get()) + offset, &kControlWords[value ? 1 : 0],
                        sizeof(int), cudaMemcpyHostToDevice, stream_), "setting the clock");
}

// The flag is kept per evaluation parity (Control::rebuild); the host's count of evaluations
// is the device's between pieces.
template <class T>
void CudaEngine<T>::set_rebuild(bool value) {
  set_control_word(offsetof(Control, rebuild) + sizeof(int) * static_cast<size_t>(evaluations_ & 1), value);
  // Every scene's own flag of that evaluation with it (a byte pattern of 1s reads as true).
  const size_t scenes = slots_.size();
  check(cudaMemsetAsync(scene_rebuild_.get() + static_cast<size_t>(evaluations_ & 1) * scenes, value ? 1 : 0,
                        scenes * sizeof(int), stream_), "setting the scenes' rebuild flags");
}

// Frames for `count` instants: the clock at t0 (priming) or t0 + dt, t0 + 2 dt, ... (stepping,
// accumulated as the CPU backend does, so both see the same instants). Not waited for: the
// piece that reads frames_ now comes before the copy in the stream, and host_frames_ is next
// rewritten after check_guards has waited for the stream.
template <class T>
void CudaEngine<T>::fill_frames(int count, double t0, bool stepping,
                                const std::vector<const KinematicsSource*>& kinematics) {
  host_frames_.resize(static_cast<size_t>(count) * state_.bodies);
  double t = t0;
  for (int q = 0; q < count; ++q) {
    if (stepping) t = t + dt_double_;
    for (size_t k = 0; k < slots_.size(); ++k) {
      const SceneSetup& s = *slots_[k].setup;
      for (int b = 0; b < s.body_count; ++b)
        host_frames_[static_cast<size_t>(q) * state_.bodies + slots_[k].first_body + b] =
            frame_of<T>(kinematics[k]->at(b, t), s.gravity);
    }
  }
  check(cudaMemcpyAsync(frames_.get(), host_frames_.data(), host_frames_.size() * sizeof(StepFrame<T>),
                        cudaMemcpyHostToDevice, stream_), "uploading the frames");
  set_control_word(offsetof(Control, frame), false);
}

template <class T>
void CudaEngine<T>::enqueue_steps(int steps) {
  const bool fused = state_.drift_in_forces;  // step q reads motion buffer q & 1, drifts into the other
  for (int q = 0; q < steps; ++q) {
    if (q == 0 || !fused) launch_drift(state_, dt_, q > 0, stream_);
    const int buffer = fused ? q & 1 : 0;
    launch_rebuild(state_, buffer, stream_);
    launch_forces(state_, dt_, dt_double_, true, buffer, fused && q + 1 < steps, stream_);
  }
  launch_kick(state_, T(0.5) * dt_, steps, stream_);
}

// What `enqueue` puts on the stream, as one graph to launch (`what` names it in errors).
template <class T>
template <class Enqueue>
cudaGraphExec_t CudaEngine<T>::captured(const char* what, Enqueue enqueue) {
  cudaGraph_t graph = nullptr;
  check(cudaStreamBeginCapture(stream_, cudaStreamCaptureModeThreadLocal), what);
  enqueue();
  check(cudaStreamEndCapture(stream_, &graph), what);
  cudaGraphExec_t exec = nullptr;
  check(cudaGraphInstantiate(&exec, graph, 0), what);
  cudaGraphDestroy(graph);
  return exec;
}

template <class T>
cudaGraphExec_t CudaEngine<T>::graph_for(int steps) {
  auto it = graphs_.find(steps);
  if (it != graphs_.end()) return it->second;
  return graphs_[steps] = captured("capturing the steps", [&] { enqueue_steps(steps); });
}

template <class T>
void CudaEngine<T>::prime(const std::vector<const KinematicsSource*>& kinematics) {
  fill_frames(1, time_, false, kinematics);
  const size_t n = static_cast<size_t>(n_);
  check(cudaMemcpyAsync(v_pred_.get(), v_.get(), n * sizeof(V3<T>), cudaMemcpyDeviceToDevice, stream_), "priming");
  check(cudaMemcpyAsync(w_pred_.get(), w_.get(), n * sizeof(V3<T>), cudaMemcpyDeviceToDevice, stream_), "priming");
  set_rebuild(true);
  launch_rebuild(state_, 0, stream_);
  launch_forces(state_, T(0), 0.0, false, 0, false, stream_);
  ++evaluations_;
  check_guards(steps_, time_);
  primed_ = true;
  for (size_t k = 0; k < slots_.size(); ++k) {
    slots_[k].initial_total = 0;
    const EnergyLedger l = ledger(k, *kinematics[k]);
    slots_[k].initial_total = l.kinetic_translation() + l.kinetic_rotation() +
                              l.potential_gravity() + l.elastic();
  }
}

template <class T>
void CudaEngine<T>::run_piece(int steps, double t0, const std::vector<const KinematicsSource*>& kinematics) {
  fill_frames(steps, t0, true, kinematics);
  if (persistent_.grid > 0) {
    launch_persistent_steps(state_, dt_, dt_double_, steps, persistent_, stream_);
    evaluations_ += steps;
    return;
  }
  // Graphs of kGraphSteps, then one of the rest: one graph per length, at most kGraphSteps of them
  // (a graph's closing kick and opening drift cost about 1.2 us a step each at 10^6 grains, so
  // not shorter; docs/PERFORMANCE.md, Design of the CUDA kernels).
  for (int done = 0; done < steps; done += kGraphSteps)
    check(cudaGraphLaunch(graph_for(std::min(kGraphSteps, steps - done)), stream_), "launching the steps");
  evaluations_ += steps;
}

template <class T>
std::vector<IntervalResult> CudaEngine<T>::advance(double interval,
                                                   const std::vector<const KinematicsSource*>& kinematics) {
  const double count = std::round(interval / dt_double_);
  if (count < 1 || std::fabs(count * dt_double_ - interval) > 1e-6 * dt_double_)
    throw std::invalid_argument(strf("advance: interval %.9g s is not a whole number of time steps "
                                     "(dt = %.9g s); choose the coupling interval as n * dt",
                                     interval, dt_double_));
  if (!primed_) prime(kinematics);
  std::vector<EnergyLedger> before;
  for (size_t k = 0; k < slots_.size(); ++k) before.push_back(accumulated(k));
  check(cudaMemsetAsync(body_impulse_.get(), 0, body_impulse_.bytes(), stream_), "clearing impulses");
  for (uint64_t left = static_cast<uint64_t>(count); left > 0;) {
    const uint64_t to_reorder = resort_every_ - steps_ % resort_every_;
    const int piece = static_cast<int>(std::min<uint64_t>({left, to_reorder, static_cast<uint64_t>(frames_capacity_)}));
    const uint64_t start_step = steps_;
    const double start_time = time_;
    run_piece(piece, time_, kinematics);
    for (int q = 0; q < piece; ++q) time_ = time_ + dt_double_;
    steps_ += static_cast<uint64_t>(piece);
    left -= static_cast<uint64_t>(piece);
    check_guards(start_step, start_time);
    if (steps_ % resort_every_ == 0) reorder();
  }
  std::vector<double> impulse, end;
  body_impulse_.download(stream_, &impulse, 0, body_impulse_.size());
  body_end_.download(stream_, &end, 0, body_end_.size());
  std::vector<IntervalResult> out(slots_.size());
  for (size_t k = 0; k < slots_.size(); ++k) {
    IntervalResult& r = out[k];
    r.steps = static_cast<uint64_t>(count);
    for (int b = 0; b < slots_[k].setup->body_count; ++b) {
      const double* i6 = &impulse[static_cast<size_t>(slots_[k].first_body + b) * 6];
      const double* e6 = &end[static_cast<size_t>(slots_[k].first_body + b) * 6];
      r.mean.push_back({V3d{i6[0], i6[1], i6[2]} * (1 / interval), V3d{i6[3], i6[4], i6[5]} * (1 / interval)});
      r.end.push_back({V3d{e6[0], e6[1], e6[2]}, V3d{e6[3], e6[4], e6[5]}});
    }
    const EnergyLedger now = accumulated(k);
    r.losses.set_wall_work(now.wall_work() - before[k].wall_work());
    r.losses.set_normal_damping(now.normal_damping() - before[k].normal_damping());
    r.losses.set_tangential_damping(now.tangential_damping() - before[k].tangential_damping());
    r.losses.set_sliding_friction(now.sliding_friction() - before[k].sliding_friction());
    r.losses.set_rolling(now.rolling() - before[k].rolling());
    r.losses.set_tangential_stiffness(now.tangential_stiffness() - before[k].tangential_stiffness());
  }
  return out;
}

// Storage re-sorted by cell for locality; the history moves with its particles (keyed by id),
// the neighbour list is rebuilt at the next step. About 40 small kernels and copies, launched as
// one graph per history half: one by one they kept a small scene's card idle for ~100 us
// every 100 steps (docs/PERFORMANCE.md, Design of the CUDA kernels).
template <class T>
void CudaEngine<T>::reorder() {
  const int cur = state_.history ? evaluations_ & 1 : 0;
  cudaGraphExec_t& graph = reorder_graphs_[cur];
  if (!graph) graph = captured("capturing the re-sort", [&] { enqueue_reorder(cur); });
  check(cudaGraphLaunch(graph, stream_), "re-sorting");
  set_rebuild(true);
}

template <class T>
void CudaEngine<T>::enqueue_reorder(int cur) {
  launch_sort_keys(state_, sort_keys_[0].get(), sort_order_[0].get(), stream_);
  int end_bit = 33;
  while ((1ull << (end_bit - 32)) < slots_.size()) ++end_bit;
  launch_cell_sort(sort_keys_[0].get(), sort_keys_[1].get(), sort_order_[0].get(), sort_order_[1].get(),
                   n_, end_bit, sort_temp_.get(), sort_temp_.size(), stream_);
  const int* order = sort_order_[1].get();
  const auto permute = [&](void* data, int stride, int bytes) {
    launch_gather(data, scratch_.get(), order, n_, stride, bytes, stream_);
    check(cudaMemcpyAsync(data, scratch_.get(), static_cast<size_t>(n_) * stride * bytes,
                          cudaMemcpyDeviceToDevice, stream_), "re-sorting");
  };
  permute(balls_.get(), 1, sizeof(Ball<T>));
  if (kCarriesLowPart<T>) permute(x_low_.get(), 1, sizeof(V3<T>));
  for (auto* b : {&v_, &w_, &a_, &wdot_, &v_pred_, &w_pred_}) permute(b->get(), 1, sizeof(V3<T>));
  for (auto* b : {&mass_, &inv_mass_, &inv_inertia_}) permute(b->get(), 1, sizeof(T));
  for (auto* b : {&material_, &cavity_, &id_}) permute(b->get(), 1, sizeof(int));
  if (state_.history) {
    permute(partner_[cur].get(), kHistory, sizeof(int));
    permute(contacts_[cur].get(), 1, sizeof(int));
    permute(spring_[cur].get(), kHistory, sizeof(V3<T>));
    permute(spring_energy_[cur].get(), kHistory, sizeof(T));
  }
}

template <class T>
void CudaEngine<T>::check_guards(uint64_t piece_start_step, double piece_start_time) {
  const Control c = read_control();
  if (c.guard_key == kNoGuard) return;
  const unsigned long long seq = c.guard_key >> 24;
  const int index = static_cast<int>(c.guard_key & 0xffffff);
  const uint64_t counter = seq / 8;
  // A guard of a step's forces names the step they follow; one of the priming evaluation (before
  // primed_) names the state as it is: no step was taken (the CPU backend reports it so).
  const uint64_t step = (seq % 8) >= kPhaseForces && primed_ ? counter + 1 : counter;
  double t = piece_start_time;
  for (uint64_t q = piece_start_step; q < step; ++q) t = t + dt_double_;
  steps_ = step;
  time_ = t;
  std::vector<GuardRecord> rec;
  guard_.download(stream_, &rec, static_cast<size_t>(index), 1);
  std::vector<int> id, cavity;
  id_.download(stream_, &id, static_cast<size_t>(index), 1);
  cavity_.download(stream_, &cavity, static_cast<size_t>(index), 1);
  size_t k = 0;
  while (k + 1 < slots_.size() && slots_[k + 1].first <= index) ++k;
  GuardHit hit{static_cast<GuardKind>(rec[0].kind), rec[0].value, rec[0].partner};
  // A wall is recorded by its index in the batch; the report names it in its scene, as alone.
  if (hit.kind == GuardKind::kEscape) hit.partner -= slots_[k].first_surface;
  if (hit.kind == GuardKind::kOverlap && hit.partner < 0) hit.partner += slots_[k].first_surface;
  throw GuardError(guard_event(*slots_[k].setup, hit, id[0], cavity[0] - slots_[k].first_cavity, step, t));
}

template <class T>
void CudaEngine<T>::reset_clock(const std::vector<const KinematicsSource*>& kinematics) {
  // A stopped run is not restarted as it is: the guard is thrown again, nothing touched (as on the CPU).
  if (read_control().guard_key != kNoGuard) check_guards(steps_, time_);
  time_ = 0;
  steps_ = 0;
  primed_ = false;
  std::vector<SceneRecord> rec;
  scenes_rec_.download(stream_, &rec, 0, scenes_rec_.size());
  for (SceneRecord& r : rec) {
    for (double& l : r.losses) l = 0;
    r.wall_work = r.elastic = r.wall_power = 0;
  }
  scenes_rec_.upload(stream_, rec);
  Control c = read_control();
  c.steps = 0;
  control_.upload(stream_, std::vector<Control>{c});
  prime(kinematics);
}

#define PDSIM_CUDA_ENGINE_RUN(T)                                                               \
  template Control CudaEngine<T>::read_control() const;                                        \
  template void CudaEngine<T>::set_control_word(size_t, bool);                                 \
  template void CudaEngine<T>::set_rebuild(bool);                                              \
  template void CudaEngine<T>::fill_frames(int, double, bool, const std::vector<const KinematicsSource*>&); \
  template void CudaEngine<T>::enqueue_steps(int);                  \
  template cudaGraphExec_t CudaEngine<T>::graph_for(int);                                      \
  template void CudaEngine<T>::prime(const std::vector<const KinematicsSource*>&);             \
  template void CudaEngine<T>::run_piece(int, double, const std::vector<const KinematicsSource*>&); \
  template std::vector<IntervalResult> CudaEngine<T>::advance(double, const std::vector<const KinematicsSource*>&); \
  template void CudaEngine<T>::reorder();                                                      \
  template void CudaEngine<T>::enqueue_reorder(int);                                           \
  template void CudaEngine<T>::check_guards(uint64_t, double);                                 \
  template void CudaEngine<T>::reset_clock(const std::vector<const KinematicsSource*>&);
PDSIM_CUDA_ENGINE_RUN(float)
PDSIM_CUDA_ENGINE_RUN(double)

}  // namespace pdsim::cuda
