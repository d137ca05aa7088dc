// The batch API (SolverBatch): scenes advanced together give each scene the same bits as the
// scene run alone. On CUDA they share every launch, so this checks that nothing leaks between
// them: not the padding between scenes' blocks, not the merged material and cavity tables, not
// the booking or the re-sort by cell. On the CPU a batch runs its solvers in turn.
//
// Three scenes of different size (600, 294 and 125 grains: padded to 3, 2 and 1 blocks of 256),
// friction (another pair law each) and motion (each its own kinematics), four intervals of 100
// steps with a re-sort by cell after each. Exact comparisons on purpose. About 5 s in Release.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_backend.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"
#include "colliding_scene.h"

namespace pdsim {
namespace {

using test::checked_scene;
using test::colliding_scene;
using test::expect_identical;
using test::RunResult;

constexpr int kIntervals = 4, kStepsPerInterval = 100;

RunResult alone(const Scene& scene, int intervals = kIntervals, int resort_every = test::kTestResortEvery) {
  const PrescribedMotion motion(scene);
  auto solver = test::make_solver(scene, resort_every);
  RunResult r;
  r.particles = solver->particle_count();
  for (int i = 0; i < intervals; ++i)
    r.intervals.push_back(solver->advance(kStepsPerInterval * solver->dt(), motion));
  r.end = solver->snapshot();
  r.ledger = solver->ledger(motion).SerializeAsString();
  return r;
}

std::vector<RunResult> together(const std::vector<Scene>& list, int intervals = kIntervals,
                                int resort_every = test::kTestResortEvery) {
  std::vector<PrescribedMotion> motions;
  for (const Scene& s : list) motions.emplace_back(s);
  std::vector<const KinematicsSource*> kinematics;
  for (const PrescribedMotion& m : motions) kinematics.push_back(&m);
  const double dt = test::make_solver(list.front())->dt();  // the batch's one step
  auto batch = SolverBatch::create(list, test::test_options(false, resort_every));
  std::vector<RunResult> out(list.size());
  for (int i = 0; i < intervals; ++i) {
    const std::vector<IntervalResult> step = batch->advance(kStepsPerInterval * dt, kinematics);
    for (size_t k = 0; k < list.size(); ++k) out[k].intervals.push_back(step[k]);
  }
  for (size_t k = 0; k < list.size(); ++k) {
    out[k].end = batch->snapshot(k);
    out[k].ledger = batch->ledger(k, motions[k]).SerializeAsString();
    out[k].particles = out[k].end.position.size();
  }
  return out;
}

class Batch : public ::testing::TestWithParam<const char*> {};

TEST_P(Batch, EachSceneGetsTheBitsItGetsAlone) {
  const std::vector<Scene> list = test::batch_scenes(GetParam());
  const std::vector<RunResult> batch = together(list);
  for (size_t k = 0; k < list.size(); ++k) {
    const RunResult solo = alone(list[k]);
    ASSERT_EQ(batch[k].particles, solo.particles) << list[k].name();
    expect_identical(batch[k], solo, list[k].name() + " in the batch vs alone");
  }
}

INSTANTIATE_TEST_SUITE_P(Precision, Batch, ::testing::Values("DOUBLE", "FLOAT"));

// Between re-sorts a scene's neighbour list is rebuilt when its own grains have moved half a
// skin: in a batch, when another scene's have, a scene's list must not be rebuilt with it (its
// contacts would be summed in another order: other last bits). Scene a's grains start at
// 0.5 m/s and drift past half a skin within tens of steps; scene c's start at rest in their
// lattice. Ten intervals of 100 steps, no re-sort among them; exact comparisons.
TEST(BatchRebuilds, EachSceneRebuildsItsListAtTheStepsItWouldAlone) {
  Scene quiet = checked_scene(colliding_scene("batch-quiet", 5, 5, 5, "DOUBLE", 0.6));
  for (ParticleSet& set : *quiet.mutable_particles())
    for (ExplicitParticle& p : *set.mutable_explicit_())
      p.clear_velocity();
  const std::vector<Scene> list{checked_scene(colliding_scene("batch-lively", 10, 10, 6, "DOUBLE")), quiet};
  constexpr int kLongResort = 100000, kTen = 10;
  const std::vector<RunResult> batched = together(list, kTen, kLongResort);
  for (size_t k = 0; k < list.size(); ++k)
    expect_identical(batched[k], alone(list[k], kTen, kLongResort), list[k].name() + " in the batch vs alone");
}

}  // namespace
}  // namespace pdsim
