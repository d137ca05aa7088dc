// The precision a kernel file instantiates its launchers in, `Real`. Each kernel file is compiled
// once per precision (services/dem/CMakeLists.txt says with which flags), so that the two may
// round differently: double keeps the CPU backend's roundings op for op, float may fuse.
#pragma once

#ifndef PDSIM_CUDA_REAL
#error "a kernel file is compiled once per precision, with PDSIM_CUDA_REAL set: build it through services/dem/CMakeLists.txt"
#endif

#define PDSIM_CUDA_PRECISION_UNIT 1  // the wrapper CMake generates checks that its file included this

namespace pdsim::cuda {
using Real = PDSIM_CUDA_REAL;
}  // namespace pdsim::cuda
