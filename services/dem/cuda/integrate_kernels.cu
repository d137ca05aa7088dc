// The integrator's kernels of the graph path: one thread per particle.
#include "dem/cuda/grid_stride.cuh"
#include "dem/cuda/integrate_phases.cuh"
#include "dem/cuda/precision_unit.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

template <class T>
__global__ void drift_kernel(DeviceState<T> s, T dt, bool complete_kick) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < s.n) drift_particle(s, step_count(s.ctl), i, dt, complete_kick);
}

template <class T>
__global__ void kick_kernel(DeviceState<T> s, T half, int steps) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < s.n) kick_particle(s, step_count(s.ctl), i, half, steps);
}

}  // namespace

template <class T>
void launch_drift(const DeviceState<T>& s, T dt, bool complete_kick, cudaStream_t st) {
  drift_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s, dt, complete_kick);
}

template <class T>
void launch_kick(const DeviceState<T>& s, T half_dt, int steps, cudaStream_t st) {
  kick_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s, half_dt, steps);
}

template void launch_drift<Real>(const DeviceState<Real>&, Real, bool, cudaStream_t);
template void launch_kick<Real>(const DeviceState<Real>&, Real, int, cudaStream_t);

}  // namespace pdsim::cuda
