// The gear pair's part of the scene, generated from structure.gear: one body per gear (origin on
// its axis, frame turning with it), one closed cylinder per hole through the face width, one
// poured particle set per filled hole. The gear description is the one source of truth; a
// scene that declares these bodies or sets itself must declare exactly what is generated.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "adapters/gear/gear_geometry.h"
#include "dem/scene/scene_validate.h"
#include "scenario.pb.h"

namespace pdsim {

// "pinion.hole3": the cavity (and particle set) of a gear's k-th hole, counted over its entries.
std::string hole_cavity_name(const std::string& wheel, size_t k);
// How many grains of the fill's radius a hole of the entry holds as a poured bed (poured under
// the centrifugal field until no grain finds a place; its fill's seed), cached per geometry.
uint32_t hole_capacity(const GearHoles& holes, double face_width);
// Grains per hole: count; or round(bulk fraction x capacity), the poured bed's own density in
// that hole (walls included); or, with a solid fraction given, round(bulk x solid fraction x
// hole volume / grain volume).
uint32_t hole_particle_count(const GearHoles& holes, double face_width);
// The scenario's scene without any earlier generated gear content, plus the generated bodies,
// cavities and particle sets (needs teeth, module and face width that validate).
Scene gear_pair_scene(const Scenario& scenario);
// The scene's own bodies and sets that clash with the generated ones (field paths from the root).
std::vector<SceneProblem> gear_scene_problems(const Scenario& scenario);

}  // namespace pdsim
