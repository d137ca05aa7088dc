// Vector loads and stores of a Ball (device_state.h): the compiler does not always merge the
// four fields of an aligned struct into one access, so they are spelt out.
#pragma once

#include "dem/cuda/device_state.h"

namespace pdsim::cuda {

__device__ __forceinline__ Ball<float> load_ball(const Ball<float>* b) {
  const float4 q = *reinterpret_cast<const float4*>(b);
  return Ball<float>{V3<float>{q.x, q.y, q.z}, q.w};
}

__device__ __forceinline__ Ball<double> load_ball(const Ball<double>* b) {
  const double2 p = reinterpret_cast<const double2*>(b)[0], q = reinterpret_cast<const double2*>(b)[1];
  return Ball<double>{V3<double>{p.x, p.y, q.x}, q.y};
}

__device__ __forceinline__ void store_ball(Ball<float>* b, const V3<float>& x, float r) {
  *reinterpret_cast<float4*>(b) = make_float4(x.x, x.y, x.z, r);
}

__device__ __forceinline__ void store_ball(Ball<double>* b, const V3<double>& x, double r) {
  reinterpret_cast<double2*>(b)[0] = make_double2(x.x, x.y);
  reinterpret_cast<double2*>(b)[1] = make_double2(x.z, r);
}

}  // namespace pdsim::cuda
