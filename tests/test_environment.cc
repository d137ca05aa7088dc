// Linked into every test program, in this order (one file, so the order is defined):
// * under PDSIM_TEST_BACKEND=cuda with no card, the program says why and exits with 77, which
//   CTest reports as skipped (not as passed);
// * the files a test writes (scenes, sockets, run folders) go to a folder of this process's own,
//   made under TMPDIR at the start and removed at the end when every test passed (kept, and
//   named, when one failed). TMPDIR and TEST_TMPDIR point at it, so
//   std::filesystem::temp_directory_path(), ::testing::TempDir() and the processes a test starts
//   all write there, not into /tmp for good.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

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

namespace fs = std::filesystem;

class ScratchDirEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "pdsim-test-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) {
      std::fprintf(stderr, "scratch folder: cannot make %s under TMPDIR; set TMPDIR to a writable folder\n",
                   pattern.c_str());
      std::_Exit(1);
    }
    dir_ = pattern;
    ::setenv("TMPDIR", dir_.c_str(), 1);
    ::setenv("TEST_TMPDIR", dir_.c_str(), 1);
  }
  void TearDown() override {
    if (dir_.empty()) return;
    if (::testing::UnitTest::GetInstance()->Passed()) {
      std::error_code ignored;  // a folder left behind is harmless; the verdict is the tests'
      fs::remove_all(dir_, ignored);
    } else {
      std::printf("scratch folder kept for the failed test(s): %s\n", dir_.c_str());
    }
  }

 private:
  std::string dir_;
};

const ::testing::Environment* const kScratch =
    ::testing::AddGlobalTestEnvironment(new ScratchDirEnvironment);

}  // namespace
