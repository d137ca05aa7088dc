// The CUDA backend's tuning variables (PDSIM_CUDA_LANES, PDSIM_CUDA_PERSISTENT,
// PDSIM_CUDA_GENERIC_LAWS, PDSIM_CUDA_PHASE_CLOCK): a bad value is refused with the variable, the value and the fix; the
// phase clock, when on, prints one split line covering exactly the steps the persistent kernel ran.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "dem/core/motion.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"

namespace pdsim {
namespace {

// Whether `text` holds `part`, with the text in the failure message.
::testing::AssertionResult Holds(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" lacks \"" << part << "\"";
}

class TuningEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!cuda_device_present(&why)) GTEST_SKIP() << "CUDA tuning variables skipped: " << why;
    scene_ = load_scene_file(PDSIM_SOURCE_DIR "/scenarios/pmb-cylinder.pbtxt");
  }
  void TearDown() override {
    for (const char* v : {"PDSIM_CUDA_LANES", "PDSIM_CUDA_PERSISTENT", "PDSIM_CUDA_GENERIC_LAWS", "PDSIM_CUDA_PHASE_CLOCK"}) unsetenv(v);
  }
  // The message creating a CUDA solver fails with, or "" when it is created.
  std::string refusal() {
    SolverOptions o;
    o.backend = Backend::kCuda;
    try {
      ParticleSolver::create(scene_, o);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  Scene scene_;
};

TEST_F(TuningEnv, BadValuesNameTheVariableTheValueAndTheFix) {
  setenv("PDSIM_CUDA_LANES", "3", 1);
  EXPECT_TRUE(Holds(refusal(), "PDSIM_CUDA_LANES=3: threads per particle must be 1, 2, 4 or 8; unset it"));
  unsetenv("PDSIM_CUDA_LANES");
  setenv("PDSIM_CUDA_PERSISTENT", "yes", 1);
  EXPECT_TRUE(Holds(refusal(), "PDSIM_CUDA_PERSISTENT=yes: must be 0 (CUDA graphs only) or 1 (a persistent kernel where the scene fits); unset it to let the backend choose"));
  unsetenv("PDSIM_CUDA_PERSISTENT");
  setenv("PDSIM_CUDA_GENERIC_LAWS", "2", 1);
  EXPECT_TRUE(Holds(refusal(), "PDSIM_CUDA_GENERIC_LAWS=2: must be 0 (kernels compiled for the scene's contact laws) or 1"));
  unsetenv("PDSIM_CUDA_GENERIC_LAWS");
  setenv("PDSIM_CUDA_PHASE_CLOCK", "on", 1);
  EXPECT_TRUE(Holds(refusal(), "PDSIM_CUDA_PHASE_CLOCK=on: must be 0 (unclocked) or 1 (print the persistent kernel's split"));
}

TEST_F(TuningEnv, PhaseClockCoversTheStepsRun) {
  setenv("PDSIM_CUDA_PHASE_CLOCK", "1", 1);
  SolverOptions o;
  o.backend = Backend::kCuda;
  ::testing::internal::CaptureStderr();
  {
    auto solver = ParticleSolver::create(scene_, o);
    const PrescribedMotion motion(scene_);
    solver->advance(250 * solver->dt(), motion);  // 3 pieces: re-sorts every 100 steps
  }
  const std::string log = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(Holds(log, "pdsim cuda phase clock: 250 steps in 3 launches; us per step: drift "));
}

}  // namespace
}  // namespace pdsim
