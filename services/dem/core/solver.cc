#include "dem/core/solver.h"

#include "dem/cpu/cpu_solver.h"

namespace pdsim {

std::unique_ptr<ParticleSolver> ParticleSolver::create(const Scene& scene, const SolverOptions& options) {
  auto setup = std::make_shared<const SceneSetup>(scene);
  if (scene.precision() == FLOAT && !options.force_double)
    return std::make_unique<CpuSolver<float>>(setup);
  return std::make_unique<CpuSolver<double>>(setup);
}

}  // namespace pdsim
