#include "dem/core/scene_setup.h"

#include "dem/physics/contact.h"

#include <algorithm>
#include <functional>

namespace pdsim {
namespace {

bool any_pair(const ContactTable& t, double PairLaw<double>::*field) {
  for (int a = 0; a < t.size(); ++a)
    for (int b = 0; b < t.size(); ++b)
      if (t.law(a, b).*field > 0) return true;
  return false;
}

}  // namespace

SceneSetup::SceneSetup(const Scene& s)
    : scene(s),
      table(s),
      cavities(build_cavities(s, [this](const std::string& name) {
        return name.empty() ? table.rigid_wall() : table.index(name);
      })),
      particles(place_particles(s, cavities, table)),
      time_step(choose_time_step(s, table, cavities, particles, PrescribedMotion(s))),
      gravity(to_v3(s.gravity())),
      body_count(s.body_size()) {
  // Relax in a tenth of the shortest contact, but never faster than a quarter step: a grain in a
  // dense bed feels the viscous branch of up to ~8 contacts at once, and explicit integration of
  // their sum is stable only while dt * sum(gamma)/m < 2 (at 22 steps per contact the default
  // rate made beds chatter and the ledger residual jump from 7e-4 to 3e-2).
  table.set_relax_rate(std::min(10.0 / time_step.contact_duration, 0.25 / time_step.dt));
  if (s.guards().max_overlap_fraction() > 0) guards.max_overlap_fraction = s.guards().max_overlap_fraction();
  if (s.guards().max_speed() > 0) guards.max_speed = s.guards().max_speed();
  needs_rotation = any_pair(table, &PairLaw<double>::mu) || any_pair(table, &PairLaw<double>::mu_roll);
  needs_history = needs_rotation && keeps_history(table.config().tangential);
  // A restart may run longer (under another step limit) or write other outputs: the hash covers
  // only the physics.
  Scene physics = s;
  physics.clear_duration();
  physics.clear_outputs();
  if (physics.has_time_step()) physics.mutable_time_step()->clear_max_steps();
  scene_hash = std::hash<std::string>{}(physics.SerializeAsString());
}

}  // namespace pdsim
