// Marks the physics functions that compile for both the CPU backend and (with nvcc) the GPU.
#pragma once

#if defined(__CUDACC__)
#define PDSIM_HD __host__ __device__ __forceinline__
#else
#define PDSIM_HD inline
#endif
