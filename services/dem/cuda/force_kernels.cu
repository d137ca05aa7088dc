// The force kernel of the graph path: one block per force block (force_phases.cuh), compiled
// once per set of contact laws (contact_laws.cuh).
#include "dem/cuda/force_phases.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

template <class T, class Laws>
__global__ void __launch_bounds__(kBlock) forces_kernel(const DeviceState<T>* __restrict__ s, T dt,
                                                        double book_dt, bool advance) {
  forces_block<T, Laws>(*s, static_cast<int>(blockIdx.x), dt, book_dt, advance);
}

}  // namespace

template <class T>
void launch_forces(const DeviceState<T>& s, T dt, double book_dt, bool advance, cudaStream_t st) {
  with_laws(s.config, s.generic_laws, [&](auto laws) {
    forces_kernel<T, decltype(laws)><<<s.blocks * s.lanes, kBlock, 0, st>>>(s.self, dt, book_dt, advance);
  });
}

template void launch_forces<float>(const DeviceState<float>&, float, double, bool, cudaStream_t);
template void launch_forces<double>(const DeviceState<double>&, double, double, bool, cudaStream_t);

}  // namespace pdsim::cuda
