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

// resort_every: steps between re-sorts by cell (SolverOptions), 0 for the backend's own. A test
// whose run must cross re-sorts asks for kTestResortEvery: the CUDA backend's own 1000 would
// not re-sort in a few hundred steps.
inline SolverOptions test_options(bool force_double = false, int resort_every = 0) {
  SolverOptions o;
  o.backend = test_backend();
  o.force_double = force_double;
  o.resort_every = resort_every;
  return o;
}
constexpr int kTestResortEvery = 100;

inline std::unique_ptr<ParticleSolver> make_solver(const Scene& scene, int resort_every = 0) {
  return ParticleSolver::create(scene, test_options(false, resort_every));
}

}  // namespace pdsim::test
