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

std::vector<Scene> scenes(const char* precision) {
  std::vector<Scene> out{checked_scene(colliding_scene("batch-a", 10, 10, 6, precision)),
                         checked_scene(colliding_scene("batch-b", 7, 7, 6, precision, 0.2)),
                         checked_scene(colliding_scene("batch-c", 5, 5, 5, precision, 0.6))};
  // Scene b shaken twice as hard, scene c half as hard: each needs its own frames.
  out[1].mutable_body(0)->mutable_motion()->mutable_translation(0)->set_amplitude(1e-3);
  out[2].mutable_body(0)->mutable_motion()->mutable_translation(0)->set_amplitude(2.5e-4);
  return out;
}

RunResult alone(const Scene& scene) {
  const PrescribedMotion motion(scene);
  auto solver = test::make_solver(scene, test::kTestResortEvery);
  RunResult r;
  r.particles = solver->particle_count();
  for (int i = 0; i < kIntervals; ++i)
    r.intervals.push_back(solver->advance(kStepsPerInterval * solver->dt(), motion));
  r.end = solver->snapshot();
  r.ledger = solver->ledger(motion).SerializeAsString();
  return r;
}

std::vector<RunResult> together(const std::vector<Scene>& list) {
  std::vector<PrescribedMotion> motions;
  for (const Scene& s : list) motions.emplace_back(s);
  std::vector<const KinematicsSource*> kinematics;
  for (const PrescribedMotion& m : motions) kinematics.push_back(&m);
  const double dt = test::make_solver(list.front())->dt();  // the batch's one step
  auto batch = SolverBatch::create(list, test::test_options(false, test::kTestResortEvery));
  std::vector<RunResult> out(list.size());
  for (int i = 0; i < kIntervals; ++i) {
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
  const std::vector<Scene> list = scenes(GetParam());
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
  std::vector<PrescribedMotion> motions;
  for (const Scene& s : list) motions.emplace_back(s);
  auto batch = SolverBatch::create(list, test::test_options(false, kLongResort));
  const double dt = test::make_solver(list.front())->dt();
  std::vector<std::vector<IntervalResult>> got(list.size());
  for (int i = 0; i < kTen; ++i) {
    const std::vector<IntervalResult> step = batch->advance(kStepsPerInterval * dt, {&motions[0], &motions[1]});
    for (size_t k = 0; k < list.size(); ++k) got[k].push_back(step[k]);
  }
  for (size_t k = 0; k < list.size(); ++k) {
    auto solver = test::make_solver(list[k], kLongResort);
    RunResult solo, batched;
    for (int i = 0; i < kTen; ++i) solo.intervals.push_back(solver->advance(kStepsPerInterval * dt, motions[k]));
    solo.end = solver->snapshot();
    solo.ledger = solver->ledger(motions[k]).SerializeAsString();
    solo.particles = solo.end.position.size();
    batched.intervals = got[k];
    batched.end = batch->snapshot(k);
    batched.ledger = batch->ledger(k, motions[k]).SerializeAsString();
    batched.particles = batched.end.position.size();
    expect_identical(batched, solo, list[k].name() + " in the batch vs alone");
  }
}

}  // namespace
}  // namespace pdsim
