// Settling of a fresh packing under gravity before the excitation starts.
#pragma once

#include "dem/core/solver.h"

namespace pdsim {

// If any particle set asks for it (packing.settle), advance with every body at rest for the
// longest settle_time given (or until the grains are still, at most 2 s), then restart the
// clock and the ledger under the scene's motion. Returns the settling time (0: none).
double settle_packing(ParticleSolver& solver, const Scene& scene);

}  // namespace pdsim
