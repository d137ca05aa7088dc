// The particle solver's half of the step handshake: "kinematics of steps k (and k+1)" in,
// "wrench of step k+1" (interval mean, end value, losses) out. A DDS particle-solver process
// calls exactly these functions; the in-process CoupledRun does too.
#pragma once

#include <iosfwd>
#include <memory>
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
  std::vector<BodyWrench> settle(const Scene& scene);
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

  ParticleSolver& solver_;
  double interval_;
  IntervalKinematics current_;  // the motion of the last interval (or step 0, frozen)
  uint64_t next_ = 0;
  std::unique_ptr<PrescribedMotion> exact_;  // follow_scene_motion, else null
};

}  // namespace pdsim
