// The CUDA backend behind the library API: one scene (ParticleSolver) or a batch (SolverBatch),
// both over the same engine.
#pragma once

#include <memory>
#include <vector>

#include "dem/core/solver.h"

namespace pdsim {

// resort_every: steps between re-sorts of the storage by cell (resort_interval, solver.h).
std::unique_ptr<ParticleSolver> make_cuda_solver(std::shared_ptr<const SceneSetup> setup, bool dbl,
                                                 uint64_t resort_every);
std::unique_ptr<SolverBatch> make_cuda_batch(const std::vector<std::shared_ptr<const SceneSetup>>& setups,
                                             bool dbl, uint64_t resort_every);

}  // namespace pdsim
