// Everything a backend needs from a scene, derived once: contact table, cavities, initial
// particles, time step, and which parts of the physics the scene actually uses.
#pragma once

#include <memory>
#include <vector>

#include "dem/core/cavity_model.h"
#include "dem/core/contact_table.h"
#include "dem/core/motion.h"
#include "dem/core/particle_init.h"
#include "dem/core/time_step.h"

namespace pdsim {

struct GuardLimits {
  double max_overlap_fraction = 0.1;  // of the smaller radius
  double max_speed = 100;             // m/s relative to the body
};

struct SceneSetup {
  explicit SceneSetup(const Scene& scene);  // throws SceneError

  Scene scene;
  ContactTable table;
  CavitySet cavities;
  std::vector<ParticleInit> particles;
  TimeStepChoice time_step;
  GuardLimits guards;
  V3d gravity;
  int body_count = 0;
  bool needs_rotation = false;  // friction or rolling resistance somewhere
  bool needs_history = false;   // Mindlin
  uint64_t scene_hash = 0;
};

}  // namespace pdsim
