#include "dem/core/settling.h"

#include <algorithm>
#include <cmath>

#include "dem/core/motion.h"

namespace pdsim {

namespace {

constexpr double kLongestAutomaticSettling = 2;  // s, without a settle_time

// The longest settle_time given (0: none), and whether any set settles.
double longest_settle_time(const Scene& scene, bool* wanted) {
  double settle_time = 0;
  *wanted = false;
  for (const ParticleSet& s : scene.particles())
    if (s.packing().settle()) {
      *wanted = true;
      settle_time = std::max(settle_time, s.packing().settle_time());
    }
  return settle_time;
}

}  // namespace

double settling_time_limit(const Scene& scene) {
  bool wanted = false;
  const double settle_time = longest_settle_time(scene, &wanted);
  return !wanted ? 0 : settle_time > 0 ? settle_time : kLongestAutomaticSettling;
}

double settle_packing(ParticleSolver& solver, const Scene& scene, std::vector<BodyWrench>* end_wrench,
                      const std::function<void()>& between_chunks) {
  bool wanted = false;
  const double settle_time = longest_settle_time(scene, &wanted);
  if (!wanted) return 0;
  const AtRest rest;
  const double chunk = std::max(1.0, std::round(0.01 / solver.dt())) * solver.dt();
  const double limit = settling_time_limit(scene);
  double t = 0;
  while (t < limit - 0.5 * solver.dt()) {
    const double span = std::min(chunk, std::max(solver.dt(), std::round((limit - t) / solver.dt()) * solver.dt()));
    IntervalResult r = solver.advance(span, rest);
    if (end_wrench != nullptr) *end_wrench = std::move(r.end);
    t += span;
    if (between_chunks) between_chunks();
    const EnergyLedger l = solver.ledger(rest);
    // Without a given time: still means kinetic energy below 1e-6 of the potential in play.
    if (settle_time <= 0 && l.kinetic_translation() < 1e-6 * std::fabs(l.potential_gravity()) + 1e-15) break;
  }
  solver.reset_clock(PrescribedMotion(scene));
  return t;
}

}  // namespace pdsim
