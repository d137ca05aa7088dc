// What the services of a case check when they start, run by `pdsim run` before it launches
// them, so that a case they would refuse is refused with exit 2 before anything starts: the
// particle solver's set-up (the SceneSetup that ParticleSolver::create builds: restitution
// calibration, packing, the time step and its guard), the structural model and what it needs
// of this host (MBDyn's executable), and the coupling plan (its length in steps).
#pragma once

#include <string>

#include "scenario.pb.h"

namespace pdsim {

// Throws (SceneError, std::runtime_error) with the message the service would have stopped with.
void check_case_can_start(const Scenario& case_scenario);

}  // namespace pdsim
