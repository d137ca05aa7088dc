// Marks the physics functions that compile for both the CPU backend and (with nvcc) the GPU.
#pragma once

#if defined(__CUDACC__)
#define PDSIM_HD __host__ __device__ __forceinline__
#else
#define PDSIM_HD inline
#endif

// After a switch over every registered law (physics/law_list.h): the set-up refuses a law that
// is not registered (contact_config), so no other value reaches the physics.
#define PDSIM_NO_OTHER_LAW() __builtin_unreachable()
