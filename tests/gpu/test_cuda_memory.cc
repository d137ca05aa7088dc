// The CUDA backend refuses a scene that does not fit in the card's free memory before it
// allocates anything, naming the particles, the memory they need, the card's free memory and
// the fix; the same scene is taken once the memory is free again. The test fills the card with
// an allocation of its own first, so it runs alone (RUN_SERIAL; run_prebuilt.sh's serial.tsv).
#include <cuda_runtime_api.h>
#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "bench/pmb_cylinder_scaled.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"

namespace pdsim {
namespace {

constexpr size_t kMiB = size_t{1} << 20;

// Holds all of the card's free memory but about `leave` bytes until it goes out of scope.
class CardFiller {
 public:
  explicit CardFiller(size_t leave) {
    size_t free_bytes = 0, total = 0;
    if (cudaMemGetInfo(&free_bytes, &total) != cudaSuccess || free_bytes <= leave) return;
    // One block as large as the card gives, shrinking by 64 MiB where it is refused.
    for (size_t want = free_bytes - leave; want > 64 * kMiB; want -= 64 * kMiB) {
      if (cudaMalloc(&block_, want) == cudaSuccess) return;
      cudaGetLastError();  // clear the refusal
      block_ = nullptr;
    }
  }
  ~CardFiller() {
    if (block_) cudaFree(block_);
  }
  CardFiller(const CardFiller&) = delete;
  CardFiller& operator=(const CardFiller&) = delete;

 private:
  void* block_ = nullptr;
};

size_t card_free() {
  size_t free_bytes = 0, total = 0;
  return cudaMemGetInfo(&free_bytes, &total) == cudaSuccess ? free_bytes : 0;
}

// 20 000 grains in double need about 12 MiB, plus the 64 MiB the engine keeps for the kernels,
// graphs and CUB: refused with 32 MiB free, taken with the card's memory back.
TEST(CudaMemory, ASceneThatDoesNotFitIsRefusedWithWhatItNeeds) {
  std::string why;
  if (!cuda_device_present(&why)) GTEST_SKIP() << "CUDA memory refusal skipped: " << why;
  const Scene scene = bench::pmb_cylinder_unsettled(bench::CylinderCase{20000});
  SolverOptions o;
  o.backend = Backend::kCuda;
  o.force_double = true;
  {
    const CardFiller filler(32 * kMiB);
    ASSERT_LT(card_free(), 64 * kMiB) << "the test could not fill the card";
    try {
      ParticleSolver::create(scene, o);
      ADD_FAILURE() << "a scene needing more than the card's free memory was taken";
    } catch (const SceneError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("particles: 20000 particles need about 0.0"), std::string::npos) << m;
      EXPECT_NE(m.find(" GiB of device memory ("), std::string::npos) << m;
      EXPECT_NE(m.find(" B per particle), the card has 0.0"), std::string::npos) << m;
      EXPECT_NE(m.find("GiB free; use fewer particles, float precision, or --backend cpu"), std::string::npos) << m;
    }
  }
  EXPECT_NO_THROW(ParticleSolver::create(scene, o));
}

}  // namespace
}  // namespace pdsim
