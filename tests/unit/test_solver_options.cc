// SolverOptions::resort_every: the backends' own intervals, one asked for, and a negative one
// refused with the field, the value and the fix.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "dem/core/solver.h"
#include "colliding_scene.h"

namespace pdsim {
namespace {

TEST(SolverOptions, ResortIntervalIsTheBackendsOwnUnlessAskedFor) {
  SolverOptions o;
  EXPECT_EQ(resort_interval(o, Backend::kCpu), 100u);
  EXPECT_EQ(resort_interval(o, Backend::kCuda), 1000u);
  o.resort_every = 37;
  EXPECT_EQ(resort_interval(o, Backend::kCpu), 37u);
  EXPECT_EQ(resort_interval(o, Backend::kCuda), 37u);
}

TEST(SolverOptions, NegativeResortIntervalIsRefusedWithTheFix) {
  SolverOptions o;
  o.resort_every = -5;
  const Scene scene = test::checked_scene(test::colliding_scene("options", 3, 3, 3, "DOUBLE"));
  try {
    ParticleSolver::create(scene, o);
    ADD_FAILURE() << "resort_every = -5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "SolverOptions.resort_every = -5: steps between re-sorts cannot be negative; give 0 for "
              "the backend's own (CPU 100, CUDA 1000) or a positive number of steps");
  }
}

}  // namespace
}  // namespace pdsim
