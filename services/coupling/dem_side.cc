#include "coupling/dem_side.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dem/core/settling.h"

namespace pdsim {

DemSide::DemSide(ParticleSolver& solver, double interval)
    : solver_(solver), interval_(interval), current_(IntervalKinematics::frozen({})) {}

std::vector<BodyWrench> DemSide::settle(const Scene& scene) {
  settle_packing(solver_, scene);
  // One step at rest measures the settled bed's wrench (the solver reports wrenches only from
  // advance); reset_clock in start() then discards its clock and ledger.
  return solver_.advance(solver_.dt(), AtRest()).end;
}

void DemSide::start(const KinematicsSample& k0) {
  current_ = IntervalKinematics::frozen(k0);
  solver_.reset_clock(current_);
  next_ = k0.step;
}

WrenchSample DemSide::step(uint64_t k, const KinematicsSample& kin_k, const KinematicsSample* kin_k1) {
  if (k != next_ || kin_k.step != k || (kin_k1 != nullptr && kin_k1->step != k + 1))
    throw std::logic_error("particle solver: got kinematics of step " + std::to_string(kin_k.step) +
                           (kin_k1 != nullptr ? " and " + std::to_string(kin_k1->step) : "") +
                           " while waiting for step " + std::to_string(next_));
  const double t1 = kin_k.time + interval_;
  current_ = kin_k1 != nullptr ? IntervalKinematics::interpolated(kin_k, *kin_k1)
                               : IntervalKinematics::extrapolated(kin_k, t1);
  const IntervalResult r = solver_.advance(interval_, current_);
  ++next_;
  WrenchSample w;
  w.step = next_;
  w.time = solver_.time();
  w.mean = r.mean;
  w.end = r.end;
  w.losses = r.losses;
  w.dem_steps = r.steps;
  return w;
}

}  // namespace pdsim
