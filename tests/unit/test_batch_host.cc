// BatchHost: cases of one process, each driving its particle solver from its own thread, meet
// at every advance and clock reset; each gets the bits its scene gets alone (the scenes of
// test_batch, exact comparisons on purpose). A member that ends early does not hold the others;
// members that disagree on the interval fail with a message naming both; a case with no
// lockstep, or one that withdrew, leaves the others batched.
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "colliding_scene.h"
#include "dem/core/batch_host.h"
#include "dem/core/motion.h"
#include "test_backend.h"

namespace pdsim {
namespace {

using test::expect_identical;
using test::RunResult;

constexpr int kSteps = 100;

// What a case's service does with its solver: a clock reset, `intervals` exchanges, the end.
RunResult drive(ParticleSolver& solver, const Scene& scene, int intervals, double interval) {
  const PrescribedMotion motion(scene);
  solver.reset_clock(motion);
  RunResult r;
  r.particles = solver.particle_count();
  for (int i = 0; i < intervals; ++i) r.intervals.push_back(solver.advance(interval, motion));
  r.end = solver.snapshot();
  r.ledger = solver.ledger(motion).SerializeAsString();
  return r;
}

RunResult alone(const Scene& scene, int intervals, double interval) {
  auto solver = test::make_solver(scene, test::kTestResortEvery);
  return drive(*solver, scene, intervals, interval);
}

double common_dt(const std::vector<Scene>& list) { return test::make_solver(list.front())->dt(); }

// Every case in a thread of its own, as pdsim-dem-serve hosts them.
std::vector<RunResult> hosted(const std::vector<Scene>& list, const std::vector<int>& intervals,
                              const std::vector<double>& interval, const std::vector<std::string>& lockstep,
                              BatchHost* host, std::vector<std::string>* errors) {
  std::vector<RunResult> out(list.size());
  errors->assign(list.size(), "");
  std::vector<std::thread> threads;
  for (size_t k = 0; k < list.size(); ++k)
    threads.emplace_back([&, k] {
      try {
        auto solver = host->join(static_cast<uint32_t>(k), std::make_shared<const SceneSetup>(list[k]), lockstep[k]);
        out[k] = drive(*solver, list[k], intervals[k], interval[k]);
      } catch (const std::exception& e) {
        (*errors)[k] = e.what();
      }
    });
  for (std::thread& t : threads) t.join();
  return out;
}

BatchHost host_of(size_t n) {
  std::vector<uint32_t> cases;
  for (size_t k = 0; k < n; ++k) cases.push_back(static_cast<uint32_t>(k));
  return BatchHost(cases, test::test_options(false, test::kTestResortEvery));
}

TEST(BatchHost, EachCaseGetsTheBitsItGetsAloneAndAShortCaseHoldsNoOne) {
  const std::vector<Scene> list = test::batch_scenes("DOUBLE");
  const double interval = kSteps * common_dt(list);
  // Case 1 ends after one exchange: the others go on without it.
  const std::vector<int> intervals{3, 1, 3};
  BatchHost host = host_of(list.size());
  std::vector<std::string> errors;
  const std::vector<RunResult> got =
      hosted(list, intervals, {interval, interval, interval}, {"same", "same", "same"}, &host, &errors);
  for (size_t k = 0; k < list.size(); ++k) {
    ASSERT_EQ(errors[k], "") << list[k].name();
    expect_identical(got[k], alone(list[k], intervals[k], interval), list[k].name() + " hosted vs alone");
  }
  EXPECT_EQ(host.describe(0).rfind("batched with cases 1, 2 (", 0), 0u) << host.describe(0);
}

TEST(BatchHost, CasesThatDisagreeOnTheIntervalFailNamingBoth) {
  const std::vector<Scene> list = test::batch_scenes("DOUBLE");
  const double interval = kSteps * common_dt(list);
  BatchHost host = host_of(2);
  std::vector<std::string> errors;
  hosted({list[0], list[1]}, {2, 2}, {interval, 2 * interval}, {"same", "same"}, &host, &errors);
  for (const std::string& e : errors) {
    EXPECT_NE(e.find("batched particle solvers: case "), std::string::npos) << e;
    EXPECT_NE(e.find("the cases of a batch must advance in step"), std::string::npos) << e;
    EXPECT_NE(e.find("run them unbatched (pdsim run --batch 1)"), std::string::npos) << e;
  }
}

TEST(BatchHost, ACaseWithoutLockstepRunsAloneAndAWithdrawnOneIsNotAwaited) {
  const std::vector<Scene> list = test::batch_scenes("DOUBLE");
  const double interval = kSteps * common_dt(list);
  std::vector<uint32_t> cases{0, 1, 2, 3};
  BatchHost host(cases, test::test_options(false, test::kTestResortEvery));
  host.withdraw(3);  // failed before its solver
  std::vector<std::string> errors;
  const std::vector<RunResult> got =
      hosted(list, {2, 2, 2}, {interval, interval, interval}, {"same", "", "same"}, &host, &errors);
  for (size_t k = 0; k < list.size(); ++k) {
    ASSERT_EQ(errors[k], "") << list[k].name();
    expect_identical(got[k], alone(list[k], 2, interval), list[k].name() + " hosted vs alone");
  }
  EXPECT_EQ(host.describe(1), "alone: it cannot advance in step with others");
  EXPECT_EQ(host.describe(2).rfind("batched with case 0 (", 0), 0u) << host.describe(2);
}

}  // namespace
}  // namespace pdsim
