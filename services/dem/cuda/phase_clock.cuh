// The persistent kernel's phase clock, for benchmarks (PDSIM_CUDA_PHASE_CLOCK=1): %globaltimer
// stamps at the phase boundaries of each step, summed on the device, so the split of a small
// scene's step is measured as it runs (Nsight Compute's cache flushes and clock locks distort
// kernels this small, and it cannot split a persistent kernel by phase).
#pragma once

namespace pdsim::cuda {

// Slots of DeviceState::phase_clock: sums in ns over the clocked steps, then the stamps the
// force blocks leave for block 0 to read after the step's last barrier.
enum PhaseClockSlot : int {
  kClockSteps = 0,     // steps clocked
  kClockDrift,         // step start -> after the drift's barrier (a piece's first step: later
                       // steps drift in the forces before them)
  kClockRebuild,       // the rebuild's four phases (steps that rebuild)
  kClockRebuilds,      // how many steps rebuilt
  kClockForces,        // -> the last force block done with its particles
  kClockHandoff,       // -> the scene's last block knows it is last (fence, atomic)
  kClockBooking,       // -> the booking and the clock's move done (booked aside: the move only)
  kClockTail,          // -> after the step's closing barrier
  kClockKernel,        // first stamp -> last stamp of each launch (whole pieces)
  kClockLaunches,      // launches clocked
  kClockAside,         // the booking block's bookings, off the critical path (persistent_kernel.cu)
  kClockStampForcesDone = 12,  // max over force blocks of their finishing time
  kClockStampBookStart,        // when the last block began the booking
  kClockStampBookEnd,          // when it had moved the clock
  kClockSlots = 16
};

#ifdef __CUDACC__
__device__ __forceinline__ unsigned long long global_ns() {
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
}
#endif

}  // namespace pdsim::cuda
