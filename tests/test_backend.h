// The backend the physics tests run on: PDSIM_TEST_BACKEND=cpu (default) or cuda. CTest
// registers each physics program once per backend; the CUDA copies (label gpu) skip, saying
// why, where no card is found.
#pragma once

#include <cstdlib>
#include <memory>
#include <string>

#include "dem/core/solver.h"

namespace pdsim::test {

inline Backend test_backend() {
  const char* name = std::getenv("PDSIM_TEST_BACKEND");
  return name && std::string(name) == "cuda" ? Backend::kCuda : Backend::kCpu;
}

inline SolverOptions test_options(bool force_double = false) {
  SolverOptions o;
  o.backend = test_backend();
  o.force_double = force_double;
  return o;
}

inline std::unique_ptr<ParticleSolver> make_solver(const Scene& scene) {
  return ParticleSolver::create(scene, test_options());
}

}  // namespace pdsim::test
