// Linked into every test program: under PDSIM_TEST_BACKEND=cuda with no card, the program
// says why and exits with 77, which CTest reports as skipped (not as passed).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "test_backend.h"

namespace {

class BackendEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    std::string why;
    if (pdsim::test::test_backend() != pdsim::Backend::kCuda || pdsim::cuda_device_present(&why))
      return;
    std::printf("CUDA backend tests skipped: %s\n", why.c_str());
    std::fflush(stdout);
    std::_Exit(77);
  }
};

const ::testing::Environment* const kBackend =
    ::testing::AddGlobalTestEnvironment(new BackendEnvironment);

}  // namespace
