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
  std::string reason;
};

// 64 steps per contact: elastic energy error < 1e-4 per impact (7.5e-5 at 50 steps) and the
// ledger residual of a shaken, damped, frictional box < 1e-3 of the energy put in (1.2e-3 at 50).
constexpr double kDefaultFractionOfContact = 1.0 / 64;
constexpr double kDefaultMinStepsPerContact = 10;

// Throws SceneError if the step is unsafe and the scene does not allow it.
TimeStepChoice choose_time_step(const Scene& scene, const ContactTable& table,
                                const CavitySet& cavities, const std::vector<ParticleInit>& particles,
                                const PrescribedMotion& motion);

// Contact duration of one pair (LSD: pi/omega_d; Hertz: elastic, at impact speed v).
double contact_duration(const ContactTable& table, int a, int b, double r_eff, double m_eff,
                        double v);

}  // namespace pdsim
