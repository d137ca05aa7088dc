// Settling of a fresh packing under gravity before the excitation starts.
#pragma once

#include <functional>
#include <vector>

#include "dem/core/solver.h"

namespace pdsim {

// If any particle set asks for it (packing.settle), advance with every body at rest for the
// longest settle_time given (or until the grains are still, at most 2 s), then restart the
// clock and the ledger under the scene's motion. Returns the settling time (0: none).
// `end_wrench` (when settling ran): the wrench per body at the settling's last step, so that a
// caller needing the settled load does not have to advance the settled bed once more.
// `between_chunks` is called after every 0.01 s of settling (a service checks that its
// orchestrator still runs); it may throw to stop the settling.
double settle_packing(ParticleSolver& solver, const Scene& scene,
                      std::vector<BodyWrench>* end_wrench = nullptr,
                      const std::function<void()>& between_chunks = {});

// The longest the settling may take: the longest settle_time asked for, 2 s when a set settles
// without one (it may stop sooner), 0 when none settles. Counts the steps of a run before it.
double settling_time_limit(const Scene& scene);

}  // namespace pdsim
