// Initial particles of a scene: explicit lists and random non-overlapping packings.
#pragma once

#include <vector>

#include "dem/core/cavity_model.h"
#include "dem/core/contact_table.h"

namespace pdsim {

struct ParticleInit {
  V3d position;  // m, body frame
  V3d velocity;  // m/s, relative to the body
  V3d spin;      // rad/s, relative to the body
  double radius = 0;
  int material = 0;
  int cavity = 0;
  int set = 0;
  bool probe = false;
};

// Throws SceneError when a packing cannot place every particle (saying how many fitted).
std::vector<ParticleInit> place_particles(const Scene& scene, const CavitySet& cavities,
                                          const ContactTable& table);

}  // namespace pdsim
