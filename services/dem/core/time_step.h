// The time step: given directly or as a fraction of the shortest contact duration, refused when
// a contact would get fewer steps than the guard allows.
#pragma once

#include <string>
#include <vector>

#include "dem/core/motion.h"
#include "dem/core/particle_init.h"

namespace pdsim {

struct TimeStepChoice {
  double dt = 0;
  double contact_duration = 0;      // s, shortest over the pairs that can meet
  double rayleigh_time = 0;         // s, Hertz only
  double steps_per_contact = 0;
  double characteristic_speed = 0;  // m/s
  std::string shortest_pair;        // which contact gives contact_duration
  // s, the shortest damping time m/c over the pairs that can meet (normal, and MINDLIN's
  // tangential damping with m_t = 2/7 m*), at the overlap of an elastic impact at the
  // characteristic speed; 0 when nothing is damped.
  double damping_time = 0;
  std::string damped_pair;          // which damping of which contact gives it
  std::string reason;
};

// 64 steps per contact: elastic energy error < 1e-4 per impact (7.5e-5 at 50 steps) and the
// ledger residual of a shaken, damped, frictional box < 1e-3 of the energy put in (1.2e-3 at 50).
constexpr double kDefaultFractionOfContact = 1.0 / 64;
constexpr double kDefaultMinStepsPerContact = 10;
// Damping evaluated at the predicted velocity is stable only while c dt/m < 1 (the update's
// amplification factors reach -1 there; measured on a shaken box, Hertz: the sliding and
// tangential losses ran away past c_t dt/m_t = 1.0-1.2 of the estimate below, the normal ones
// past c dt/m* = 0.8-1.3). A chosen step is kept to half of that, a given one refused past it.
constexpr double kDampingStepFraction = 0.5;

// A run of more steps is refused before it starts unless time_step.max_steps raises the limit:
// 10^9 steps are hours of a core even for a single grain, and a typing slip (duration: 1e308)
// would otherwise run for ever.
constexpr double kDefaultMaxSteps = 1e9;

// Refuses (SceneError) a run of `steps` steps of `dt`: none at all, or more than the scene's
// limit. `field` = `value` is what set the length ("duration" = "1e-07"); `made_of` says how the
// count was made ("0.1 s of settling and 0.5 s of motion").
void check_step_count(double steps, double dt, const Scene& scene, const std::string& field,
                      const std::string& value, const std::string& made_of);

// Throws SceneError if the step is unsafe and the scene does not allow it.
TimeStepChoice choose_time_step(const Scene& scene, const ContactTable& table,
                                const CavitySet& cavities, const std::vector<ParticleInit>& particles,
                                const PrescribedMotion& motion);

// Contact duration of one pair (LSD: pi/omega_d; Hertz: elastic, at impact speed v).
double contact_duration(const ContactTable& table, int a, int b, double r_eff, double m_eff,
                        double v);

// Damping time m/c of one pair: the shorter of the normal (m*) and, with MINDLIN, the tangential
// (m_t = 2/7 m*, solid spheres) one; Hertz at the overlap of an elastic impact at speed v.
// *which names the shorter ("normal" or "tangential"); infinity when nothing is damped.
double damping_time(const ContactTable& table, int a, int b, double r_eff, double m_eff, double v,
                    std::string* which);

}  // namespace pdsim
