// The CUDA backend behind the library API: one scene (ParticleSolver) or a batch (SolverBatch),
// both over the same engine.
#pragma once

#include <memory>
#include <vector>

#include "dem/core/solver.h"

namespace pdsim {

std::unique_ptr<ParticleSolver> make_cuda_solver(std::shared_ptr<const SceneSetup> setup, bool dbl);
std::unique_ptr<SolverBatch> make_cuda_batch(const std::vector<std::shared_ptr<const SceneSetup>>& setups,
                                             bool dbl);

}  // namespace pdsim
