// What the host reads of a CUDA run is the state its steps left, however soon after them it
// reads. The engine's stream is non-blocking, so no copy on the legacy stream waits for it: every
// transfer goes in the stream's order (DeviceBuffer). The sharpest case is a snapshot taken right
// after an advance that ended on a re-sort, while its gathers may still be moving the storage:
// read then, a grain's position could come with another grain's id (which is how
// Parity.DoubleTrajectoriesAgreeOverThousandSteps failed twice, under a full suite's load).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "bench/pmb_cylinder_scaled.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"

namespace pdsim {
namespace {

bool same(const V3d& a, const V3d& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

// A snapshot's positions and velocities, grain by grain, bit for bit.
::testing::AssertionResult SameGrains(const ParticleSnapshot& a, const ParticleSnapshot& b) {
  if (a.position.size() != b.position.size()) return ::testing::AssertionFailure() << "sizes differ";
  int differ = 0, first = -1;
  for (size_t k = 0; k < a.position.size(); ++k)
    if (!same(a.position[k], b.position[k]) || !same(a.velocity[k], b.velocity[k])) {
      if (first < 0) first = static_cast<int>(k);
      ++differ;
    }
  if (differ == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << differ << " of " << a.position.size()
                                       << " grains differ between the two reads, the first grain " << first;
}

// 2x10^5 grains, so that a re-sort's gathers take long enough for an unordered read to land
// among them. Re-sorted every 50 steps; each advance ends on a re-sort.
TEST(CudaHostReads, ASnapshotRightAfterAResortIsTheResortedState) {
  std::string why;
  if (!cuda_device_present(&why)) GTEST_SKIP() << "CUDA host reads skipped: " << why;
  Scene scene = bench::pmb_cylinder_unsettled(bench::CylinderCase{200000});
  scene.set_precision(FLOAT);
  SolverOptions o;
  o.backend = Backend::kCuda;
  o.resort_every = 50;
  const std::unique_ptr<ParticleSolver> solver = ParticleSolver::create(scene, o);
  const PrescribedMotion motion(scene);
  for (int interval = 0; interval < 4; ++interval) {
    solver->advance(50 * solver->dt(), motion);
    const ParticleSnapshot right_after = solver->snapshot();
    const ParticleSnapshot later = solver->snapshot();  // the re-sort long done
    EXPECT_TRUE(SameGrains(right_after, later)) << "after interval " << interval;
  }
}

}  // namespace
}  // namespace pdsim
