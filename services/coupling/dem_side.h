// The particle solver's half of the step handshake: "kinematics of steps k (and k+1)" in,
// "wrench of step k+1" (interval mean, end value, losses) out. The step handshake
// (step_handshake.h) calls these functions for the DDS particle-solver process and
// CoupledRun alike.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <sstream>
#include <vector>

#include "coupling/exchange.h"
#include "coupling/interval_kinematics.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"

namespace pdsim {

class DemSide {
 public:
  // `interval` must be a whole number of the solver's time steps.
  DemSide(ParticleSolver& solver, double interval);

  // Settles the packing at rest (scene's packing.settle) and returns the wrench per scene body
  // at the settling's last step: the load the structure starts in equilibrium with.
  // `between_chunks` (settle_packing's): called every 0.01 s of settling; may throw to stop.
  std::vector<BodyWrench> settle(const Scene& scene, const std::function<void()>& between_chunks = {});
  // Structure `prescribed`: the body motion is imposed, so the particle solver may follow the
  // scene's own PrescribedMotion exactly instead of the Hermite interpolation between exchanges
  // (its acceleration is off by ~(omega dt_c)^2 / 8, which the bed amplifies chaotically); the
  // numbers then equal the standalone `pdsim-dem run`.
  // step() checks that the structure's kinematics still are that motion.
  void follow_scene_motion(const Scene& scene);
  // Restarts the solver's clock and ledger at the structure's state of step 0.
  void start(const KinematicsSample& k0);
  // Advance [t_k, t_k+1]. `kin_k1` given: SERIAL (interpolate between k and k+1); nullptr:
  // PARALLEL (extrapolate from k). Throws std::logic_error when kin_k is not the solver's step.
  WrenchSample step(uint64_t k, const KinematicsSample& kin_k, const KinematicsSample* kin_k1);

  // A structure that iterates each step with the particles (MBDyn TIGHT): step() then keeps an
  // in-memory copy of the solver's state at t_k (a checkpoint in a string buffer, contact
  // history included), so that repeat() can run the same interval again. Off by default: the
  // copy costs a pass over the particle state per exchange.
  void keep_step_start(bool on) { keep_start_ = on; }
  // [t_k, t_k+1] again from the state kept at t_k, on a new end state kin_k1 (SERIAL only):
  // the solver, its clock and its ledger then hold this run's result, not the earlier one's.
  // The same kinematics give the same wrench bit for bit. Throws std::logic_error unless the
  // last call was step(k) (or repeat(k)) with keep_step_start on.
  WrenchSample repeat(uint64_t k, const KinematicsSample& kin_k, const KinematicsSample& kin_k1);
  uint64_t repeats() const { return repeats_; }  // intervals run again so far

  // The solver's whole state and the step it is at (`pdsim run --resume`). After restore,
  // resume(k) with the structure's kinematics of that step takes the place of start().
  void checkpoint(std::ostream& out) const;
  void restore(std::istream& in);
  void resume(const KinematicsSample& k);
  uint64_t next_step() const { return next_; }

  // The ledger now (kinetic and potential energy need the body's current motion).
  EnergyLedger ledger() const { return solver_.ledger(motion()); }
  double interval() const { return interval_; }
  ParticleSolver& solver() { return solver_; }

 private:
  const KinematicsSource& motion() const {
    return exact_ ? static_cast<const KinematicsSource&>(*exact_) : current_;
  }
  void check_exact(const KinematicsSample& k) const;
  WrenchSample run_interval(const KinematicsSample& kin_k, const KinematicsSample* kin_k1);

  ParticleSolver& solver_;
  double interval_;
  IntervalKinematics current_;  // the motion of the last interval (or step 0, frozen)
  uint64_t next_ = 0;
  std::unique_ptr<PrescribedMotion> exact_;  // follow_scene_motion, else null
  bool keep_start_ = false;
  std::stringstream start_state_;   // keep_step_start: the solver at t_k of the last step
  uint64_t start_step_ = 0;
  bool have_start_ = false;
  uint64_t repeats_ = 0;
};

}  // namespace pdsim
