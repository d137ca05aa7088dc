// The rules of structure.gear (scenario.proto GearModel): its own fields (field path, value,
// fix) and, once those hold, what only the generated scene shows: grains that do not fit their
// hole as a poured bed, and an operating speed at which the particle time step does not resolve
// the contacts the centrifugal field makes.
#pragma once

#include <vector>

#include "dem/scene/scene_validate.h"
#include "scenario.pb.h"

namespace pdsim {

// The fields alone (and the scene's materials the fills name).
std::vector<SceneProblem> gear_field_problems(const Scenario& scenario);
// The holes' packings and the speed against the time step, on the generated scene; call only
// when gear_field_problems and gear_scene_problems are empty.
std::vector<SceneProblem> gear_feasibility_problems(const Scenario& scenario);

}  // namespace pdsim
