// The CUDA backend's engine: one or several independent scenes (a batch) advanced together, one
// launch per kernel for all of them. Steps run as one CUDA graph per piece (up to 100 steps, the
// re-sorts' interval), or, for a state that fits on the card at once, as one persistent kernel
// per piece; the host only prepares each piece's frame motion, waits at the end of a piece and
// reads the guard word.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "dem/core/solver.h"
#include "dem/cpu/particle_arrays.h"
#include "dem/cuda/device_buffer.h"
#include "dem/cuda/device_state.h"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {

// One scene's place in the batch and its host-side bookkeeping.
struct SceneSlot {
  std::shared_ptr<const SceneSetup> setup;
  int first = 0, count = 0, padded = 0;  // particle range [first, first + count), padded to blocks
  int first_cavity = 0, first_material = 0, first_body = 0, first_surface = 0;
  double initial_total = 0;              // J, the ledger's total at the clock start
};

template <class T>
class CudaEngine {
 public:
  // resort_every: steps between re-sorts of the storage by cell (resort_interval, solver.h).
  CudaEngine(std::vector<std::shared_ptr<const SceneSetup>> setups, uint64_t resort_every);
  ~CudaEngine();
  CudaEngine(const CudaEngine&) = delete;
  CudaEngine& operator=(const CudaEngine&) = delete;

  size_t scenes() const { return slots_.size(); }
  const SceneSlot& slot(size_t k) const { return slots_[k]; }
  // Advances every scene by `interval` (whole steps); kinematics[k] drives scene k.
  std::vector<IntervalResult> advance(double interval, const std::vector<const KinematicsSource*>& kinematics);
  void reset_clock(const std::vector<const KinematicsSource*>& kinematics);
  EnergyLedger ledger(size_t k, const KinematicsSource& kinematics) const;
  ParticleSnapshot snapshot(size_t k) const;
  void checkpoint(size_t k, std::ostream& out) const;
  void restore(size_t k, std::istream& in);

  double time() const { return time_; }
  uint64_t steps() const { return steps_; }
  // Device memory the state takes, bytes (docs/PERFORMANCE.md gives it per particle).
  size_t device_bytes() const { return device_bytes_; }

 private:
  void build_layout();
  void allocate();
  template <class Take>
  void take_state_buffers(Take take);  // take(buffer, count) for each per-particle or per-cell buffer
  void check_fits(size_t bytes) const;
  void upload_initial();
  void prime(const std::vector<const KinematicsSource*>& kinematics);
  void run_piece(int steps, double t0, const std::vector<const KinematicsSource*>& kinematics);
  void fill_frames(int count, double t0, bool stepping, const std::vector<const KinematicsSource*>& kinematics);
  template <class Enqueue>
  cudaGraphExec_t captured(const char* what, Enqueue enqueue);
  cudaGraphExec_t graph_for(int steps);
  void enqueue_steps(int steps);
  void reorder();
  void enqueue_reorder(int cur);
  void rebuild_from(const std::vector<V3d>& reference, size_t k);
  void check_guards(uint64_t piece_start_step, double piece_start_time);
  Control read_control() const;
  void set_control_word(size_t offset, bool value);  // an int field of the clock, 0 or 1
  void set_rebuild(bool value);  // the staleness flag of the coming evaluation
  void download(size_t k, ParticleArrays<T>* p, std::vector<V3d>* reference) const;
  void upload(size_t k, const ParticleArrays<T>& p);
  EnergyLedger accumulated(size_t k) const;

  std::vector<SceneSlot> slots_;
  DeviceState<T> state_{};
  T dt_ = 0;
  double dt_double_ = 0;
  int n_ = 0, cells_ = 0, frames_capacity_ = 0;
  double time_ = 0;
  uint64_t steps_ = 0;
  uint64_t resort_every_ = 1000;
  int evaluations_ = 0;
  bool primed_ = false;
  size_t device_bytes_ = 0;
  cudaStream_t stream_ = nullptr;
  PersistentLaunch persistent_;  // grid 0: the scene runs on graphs
  std::map<int, cudaGraphExec_t> graphs_;
  cudaGraphExec_t reorder_graphs_[2] = {};  // by the history half current at the re-sort

  // Host copies of the fixed tables, kept for the layout and the checkpoints.
  std::vector<PairLaw<T>> laws_;
  std::vector<WallSurface<T>> surfaces_;
  std::vector<int> cav_first_surface_, cav_surface_count_, cav_body_, cav_local_body_, cav_wall_material_;
  std::vector<T> cav_overlap_limit_, cav_speed_limit2_;
  std::vector<CavityGrid> grids_;
  std::vector<int> block_scene_;
  ParticleArrays<T> initial_;  // the whole batch, storage order, padding included

  // Device buffers.
  DeviceBuffer<Ball<T>> balls_;  // motion buffer 0 (Motion): the state between pieces
  DeviceBuffer<V3<T>> v_, w_, a_, wdot_, v_pred_, w_pred_;
  DeviceBuffer<Ball<T>> next_balls_;  // motion buffer 1, for the drift in the forces (else empty)
  DeviceBuffer<V3<T>> next_v_, next_w_, next_v_pred_, next_w_pred_;  // w's: with rotation only
  DeviceBuffer<V3<T>> next_x_low_;  // float: motion buffer 1's low parts
  DeviceBuffer<T> mass_, inv_mass_, inv_inertia_;
  DeviceBuffer<int> material_, cavity_, id_;
  DeviceBuffer<int> partner_[2], contacts_[2];
  DeviceBuffer<V3<T>> spring_[2];
  DeviceBuffer<T> spring_energy_[2];
  DeviceBuffer<PairLaw<T>> d_laws_;
  DeviceBuffer<WallSurface<T>> d_surfaces_;
  DeviceBuffer<int> d_cav_first_surface_, d_cav_surface_count_, d_cav_body_, d_cav_local_body_,
      d_cav_wall_material_;
  DeviceBuffer<T> d_cav_overlap_limit_, d_cav_speed_limit2_;
  DeviceBuffer<CavityGrid> d_grids_;
  DeviceBuffer<int> cell_count_, cell_slots_, nbr_, nbr_count_;
  DeviceBuffer<V3d> x_ref_;
  DeviceBuffer<V3<T>> x_low_;  // float: the positions' low parts (compensated.h); double: empty
  DeviceBuffer<StepFrame<T>> frames_;
  DeviceBuffer<double> block_sums_, body_end_, body_impulse_;
  DeviceBuffer<int> d_block_scene_;
  DeviceBuffer<SceneRecord> scenes_rec_;
  DeviceBuffer<unsigned> scene_blocks_done_, group_done_;
  DeviceBuffer<int> scene_rebuild_;  // [parity * scenes + scene] (DeviceState::scene_rebuild)
  DeviceBuffer<double> group_sums_;
  DeviceBuffer<GuardRecord> guard_;
  DeviceBuffer<Control> control_;
  DeviceBuffer<unsigned long long> phase_clock_;  // empty unless PDSIM_CUDA_PHASE_CLOCK=1
  DeviceBuffer<DeviceState<T>> d_state_;  // state_ itself, for kernels that take it by pointer
  DeviceBuffer<unsigned long long> sort_keys_[2];
  DeviceBuffer<int> sort_order_[2];
  DeviceBuffer<unsigned char> sort_temp_, scratch_;
  std::vector<StepFrame<T>> host_frames_;
};

}  // namespace pdsim::cuda
