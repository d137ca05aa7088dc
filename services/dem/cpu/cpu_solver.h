// The CPU reference backend (OpenMP). Each contact is evaluated once, by the particle that owns
// the pair, which writes only itself and the pair's reaction slot; a second pass gathers the
// reactions. Sums over particles run in fixed blocks in a fixed order, so a run is reproducible
// bit for bit whatever the thread count.
#pragma once

#include <memory>
#include <optional>

#include "dem/core/guard_report.h"
#include "dem/core/scene_setup.h"
#include "dem/core/solver.h"
#include "dem/cpu/cell_grid.h"
#include "dem/cpu/neighbor_list.h"
#include "dem/cpu/particle_arrays.h"
#include "dem/physics/contact.h"
#include "dem/physics/frame.h"

namespace pdsim {

template <class T>
class CpuSolver : public ParticleSolver {
 public:
  // resort_every: steps between re-sorts of the storage by cell (resort_interval, solver.h).
  CpuSolver(std::shared_ptr<const SceneSetup> setup, uint64_t resort_every);

  IntervalResult advance(double interval, const KinematicsSource& kinematics) override;
  EnergyLedger ledger(const KinematicsSource& kinematics) const override;
  void reset_clock(const KinematicsSource& kinematics) override;
  void checkpoint(std::ostream& out) const override;
  void restore(std::istream& in) override;
  ParticleSnapshot snapshot() const override;
  double time() const override { return time_; }
  uint64_t steps() const override { return step_; }
  size_t particle_count() const override { return p_.size(); }
  std::string backend_name() const override { return "cpu"; }
  std::string precision_name() const override;

 private:
  // Per-step sums, reduced in a fixed order. Layout: losses, elastic, then per body F and M.
  static constexpr size_t kLosses = 5;  // normal, tangential damping, sliding, rolling, stiffness
  static constexpr size_t kBodyBase = kLosses + 1;
  struct StepTotals {
    double loss[kLosses] = {0, 0, 0, 0, 0};
    double elastic = 0;
    std::vector<BodyWrench> wall;   // body frame: what the particles push on the walls
  };
  struct GrainSums {  // what a grain's own contacts push on it
    V3<T> force, torque;
    V3<T> damping;    // the normal damping part of `force` (ContactResult::damping_force)
  };
  struct BlockHit {  // the first guard hit of a reduction block
    int particle = -1;
    int kind = 0;  // a GuardKind
    double value = 0;
    int partner = 0;
  };

  void prime(const KinematicsSource& kinematics);
  void step(const KinematicsSource& kinematics);
  void update_frames(const KinematicsSource& kinematics, double t);
  StepTotals compute_forces(T dt);
  void particle_forces(size_t i, T dt, double* acc, BlockHit* hit);
  T gather_reactions(size_t i, T dt);
  void wall_contacts(size_t i, T dt, GrainSums* sums, double* acc, BlockHit* hit);
  void particle_contacts(size_t i, T dt, GrainSums* sums, double* acc, BlockHit* hit);
  V3<T>* history_slot(size_t i, int partner, BlockHit* hit);
  void book_contact(const ContactResult<T>& r, const V3<T>* slot, double share, double* acc);
  void book_released_springs(size_t i, double* acc);
  void kick(T half_dt);
  void kick_drift_predict(T dt);
  void refresh_neighbors();
  void build_neighbors(const std::vector<V3<T>>& x);
  void find_near_walls(const std::vector<V3<T>>& x);
  void check_motion_guards();
  void book_step(const StepTotals& totals, double dt);
  [[noreturn]] void trip(GuardKind kind, size_t i, double value = 0, int partner = 0);

  ContactConfig config_;
  int n_materials_ = 0;
  std::vector<PairLaw<T>> laws_;
  std::vector<WallSurface<T>> surfaces_;
  std::vector<int> cavity_first_surface_, cavity_surface_count_, cavity_body_;
  ParticleArrays<T> p_;
  std::vector<int> new_partner_, new_contacts_;
  std::vector<V3<T>> new_spring_;
  std::vector<T> new_spring_energy_;
  std::vector<GrainSums> own_;                    // per particle, between the two passes
  std::vector<V3<T>> pair_force_, pair_torque_;   // per owned pair: on the owner, on the partner
  std::vector<V3<T>> pair_damping_;               // per owned pair: damping_force on the owner
  std::vector<uint8_t> pair_touching_;            // per owned pair: its reaction was written this step
  // Per particle, bit s: surface s of its cavity was within r + skin at the neighbour list's
  // build. The list is rebuilt before any particle moves skin/2, and a surface's distance changes
  // no faster than the particle moves, so the others are out of reach and their checks are
  // skipped (most grains of a bed in flight touch no wall: the checks were a third of its step).
  std::vector<uint32_t> near_walls_;
  CellGrid grid_;
  NeighborList neighbors_;

  std::vector<BodyKinematics> kin_;
  std::vector<FrameAcceleration<T>> frame_;

  double time_ = 0;
  uint64_t step_ = 0;
  uint64_t resort_every_ = 100;
  bool primed_ = false;
  // The guard that stopped the run: later advances throw it again, as the CUDA backend's do
  // (its guard word stays set), until a restore puts a sound state back.
  std::optional<GuardEvent> stopped_;
  EnergyLedger accumulated_;           // wall work and losses since the clock started
  double elastic_ = 0;
  double wall_power_ = 0;              // W, at the last force evaluation
  std::vector<BodyWrench> wrench_;     // world frame, at the last force evaluation
  std::vector<double> block_acc_;
  std::vector<BlockHit> block_hit_;
};

}  // namespace pdsim
