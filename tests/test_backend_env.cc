// Linked into every test program: under PDSIM_TEST_BACKEND=cuda with no card, every test of
// the program is skipped with the reason.
#include <gtest/gtest.h>

#include "test_backend.h"

namespace {

class BackendEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    std::string why;
    if (pdsim::test::test_backend() == pdsim::Backend::kCuda && !pdsim::cuda_device_present(&why))
      GTEST_SKIP() << "CUDA backend tests skipped: " << why;
  }
};

const ::testing::Environment* const kBackend =
    ::testing::AddGlobalTestEnvironment(new BackendEnvironment);

}  // namespace
