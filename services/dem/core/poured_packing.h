// A poured, settled bed by sequential deposition (Visscher & Bolsterli, Nature 239, 1972): each
// grain starts at the top of the cavity (the far side of the field) at a random place, falls
// along the field and rolls down over the grains already there and the walls, without inertia
// or friction, until it rests on three supports (a wall counts as one). Away from the walls the
// bed reaches a solid fraction of 0.58; next to a wall it is looser, as in poured beds.
// The field is uniform (gravity) or points away from an axis (the centrifugal field of a spin).
#pragma once

#include <cstdint>
#include <vector>

#include "dem/core/particle_init.h"

namespace pdsim {

struct PourField {
  bool radial = false;  // false: along `direction`; true: away from `axis` through the origin
  V3d direction{0, 0, -1};
  V3d axis{0, 0, 1};
  V3d descent(const V3d& p) const;    // unit direction a grain at p falls along
  double height(const V3d& p) const;  // decreases along the fall (the potential per unit field)
};

struct PourResult {
  std::vector<V3d> centres;  // in pouring order
  size_t requested = 0;
};

// Pours grains of the given radii into `cavity` (bounded), among `existing` grains (those of
// the same cavity are obstacles). Stops early when no start place is free any more: then
// centres.size() < requested. The same seed gives the same bed.
PourResult pour_grains(const CavitySet& cavities, int cavity, const std::vector<double>& radii,
                       const PourField& field, uint64_t seed,
                       const std::vector<ParticleInit>& existing);

// The field of a set's packing.poured (scene gravity when it names none).
PourField pour_field(const Scene& scene, const RandomPacking& packing);

// packing.cc's hook: places scene.particles(set_index) as a poured bed; throws SceneError naming
// the set's count (or fill fraction) when they do not all fit.
void place_poured(const Scene& scene, int set_index, const CavitySet& cavities, int cavity,
                  int material, uint32_t count, std::vector<ParticleInit>* out);

}  // namespace pdsim
