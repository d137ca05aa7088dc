#include "dem/core/scene_setup.h"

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
  table.set_relax_rate(10.0 / time_step.contact_duration);
  if (s.guards().max_overlap_fraction() > 0) guards.max_overlap_fraction = s.guards().max_overlap_fraction();
  if (s.guards().max_speed() > 0) guards.max_speed = s.guards().max_speed();
  needs_rotation = any_pair(table, &PairLaw<double>::mu) || any_pair(table, &PairLaw<double>::mu_roll);
  needs_history = needs_rotation && table.config().tangential == TangentialLaw::kMindlin;
  scene_hash = std::hash<std::string>{}(s.SerializeAsString());
}

}  // namespace pdsim
