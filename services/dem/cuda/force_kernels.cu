// The force kernel of the graph path: one block per force block (force_phases.cuh), compiled
// once per set of contact laws (contact_laws.cuh).
#include "dem/cuda/force_phases.cuh"
#include "dem/cuda/precision_unit.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

// Force blocks per SM that ptxas must leave registers for (65536 / (256 b) each). Float: 3, so
// 80 registers. ncu at 10^6 grains (LSD + Coulomb) found the kernel at 108 registers, 2 blocks
// (25% occupancy), its warps waiting on L1/L2 loads; at 3 blocks (12 B of spills) it took 161 us,
// not 197 (H100, docs/PERFORMANCE.md). Mindlin's float kernels spill 100-136 B at 3: not timed.
// Double is left to ptxas (125-186 registers; not timed).
template <class T>
constexpr int kForceBlocksPerSm = 1;
template <>
constexpr int kForceBlocksPerSm<float> = 3;

template <class T, class Laws>
__global__ void __launch_bounds__(kBlock, kForceBlocksPerSm<T>) forces_kernel(const DeviceState<T>* __restrict__ s, T dt,
                                                        double book_dt, bool advance, int buffer, bool drift_next) {
  forces_block<T, Laws, 0>(*s, step_count(s->ctl), static_cast<int>(blockIdx.x), dt, book_dt, advance, 0,
                               StepClose::kBookAndMoveClock, buffer, drift_next);
}

}  // namespace

template <class T>
void launch_forces(const DeviceState<T>& s, T dt, double book_dt, bool advance, int buffer, bool drift_next,
                   cudaStream_t st) {
  with_laws(s.config, s.generic_laws, [&](auto laws) {
    forces_kernel<T, decltype(laws)><<<s.blocks * s.lanes, kBlock, 0, st>>>(s.self, dt, book_dt, advance, buffer,
                                                                                 drift_next);
  });
}

template void launch_forces<Real>(const DeviceState<Real>&, Real, double, bool, int, bool, cudaStream_t);

}  // namespace pdsim::cuda
