// Velocity Verlet on the device, the same arithmetic as the CPU backend: half-kick, drift,
// predicted end-of-step velocities; the second half-kick is fused into the next step's drift.
#include "dem/cuda/step_guards.cuh"
#include "dem/cuda/step_kernels.cuh"

namespace pdsim::cuda {
namespace {

template <class T>
__global__ void drift_kernel(DeviceState<T> s, T dt, bool complete_kick) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= s.n || s.cavity[i] < 0) return;
  const unsigned long long seq = sequence(s.ctl, kPhaseDrift);
  if (stopped(s.ctl, seq)) return;
  const T half = T(0.5) * dt;
  const V3<T> a = s.a[i];
  V3<T> v = s.v[i], x = s.x[i];
  if (complete_kick) {
    v += a * half;
    if (motion_guard(s, i, x, v, seq)) {
      s.v[i] = v;
      return;
    }
  }
  v += a * half;
  x += v * dt;
  s.v[i] = v;
  s.x[i] = x;
  s.v_pred[i] = v + a * half;
  if (s.rotation) {
    const V3<T> wd = s.wdot[i];
    V3<T> w = s.w[i];
    if (complete_kick) w += wd * half;
    w += wd * half;
    s.w[i] = w;
    s.w_pred[i] = w + wd * half;
  }
  if (s.grids[s.cavity[i]].active && norm2(V3d(x) - s.x_ref[i]) > s.half_skin2) s.ctl->rebuild = 1;
}

template <class T>
__global__ void kick_kernel(DeviceState<T> s, T half) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= s.n || s.cavity[i] < 0) return;
  const unsigned long long seq = sequence(s.ctl, kPhaseKick);
  if (stopped(s.ctl, seq)) return;
  const V3<T> v = s.v[i] + s.a[i] * half;
  s.v[i] = v;
  if (s.rotation) s.w[i] = s.w[i] + s.wdot[i] * half;
  motion_guard(s, i, s.x[i], v, seq);
}

int grid_of(int n) { return (n + kBlock - 1) / kBlock; }

}  // namespace

template <class T>
void launch_drift(const DeviceState<T>& s, T dt, bool complete_kick, cudaStream_t st) {
  drift_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s, dt, complete_kick);
}

template <class T>
void launch_kick(const DeviceState<T>& s, T half_dt, cudaStream_t st) {
  kick_kernel<T><<<grid_of(s.n), kBlock, 0, st>>>(s, half_dt);
}

template void launch_drift<float>(const DeviceState<float>&, float, bool, cudaStream_t);
template void launch_drift<double>(const DeviceState<double>&, double, bool, cudaStream_t);
template void launch_kick<float>(const DeviceState<float>&, float, cudaStream_t);
template void launch_kick<double>(const DeviceState<double>&, double, cudaStream_t);

}  // namespace pdsim::cuda
