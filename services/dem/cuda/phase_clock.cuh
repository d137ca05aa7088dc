// The persistent kernel's phase clock, for benchmarks (PDSIM_CUDA_PHASE_CLOCK=1): %globaltimer
// stamps at the phase boundaries of each step, summed on the device, so the split of a small
// scene's step is measured as it runs (Nsight Compute's cache flushes and clock locks distort
// kernels this small, and it cannot split a persistent kernel by phase).
#pragma once

#include "dem/cuda/device_state.h"  // kBlock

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
  kClockStampListed,           // when block 0 began the step's forces (the warps' start skew)
  kClockSlots = 16
};

// Per warp of each force block, after the kClockSlots: its forces phase split in ns summed over
// the clocked steps, stamped by the warp's lane 0 (so a split is the warp's own: its slowest
// lane's list, then the block's barriers of the sums). Says where the forces phase of a small
// scene goes, which the phase clock alone gives as one figure.
enum WarpClockSlot : int {
  kWarpStart = 0,  // block 0's kClockStampListed -> this warp began its forces
  kWarpWalls,      // its lanes' walls
  kWarpList,       // its lanes' list entries
  kWarpSettle,     // the lanes' forces summed (shuffles), guards settled
  kWarpFinish,     // released springs, the accelerations or the next step's drift
  kWarpSums,       // the block's sums written (its barriers wait for the block's slowest warp)
  kWarpSlots = 8
};
constexpr int kClockWarpsPerBlock = kBlock / 32;

#ifdef __CUDACC__
__device__ __forceinline__ unsigned long long global_ns() {
  unsigned long long t;
  asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
  return t;
}

// The stamps of one force block's warps, in shared memory (no register held across the forces).
class WarpClock {
 public:
  __device__ WarpClock(unsigned long long* clock, int force_block) : clock_(clock), block_(force_block) {
    mark(kWarpStart);
  }
  // The warp's lanes meet first, so a mark is the warp's time, not its lane 0's.
  __device__ __forceinline__ void mark(int k) const {
    if (!clock_) return;  // uniform
    __syncwarp();
    if (threadIdx.x % 32 == 0) stamps()[threadIdx.x / 32][k] = global_ns();
  }
  // After the last mark: each warp adds its durations to its slots (kWarpStart's from block 0's
  // stamp, which block 0 wrote as it left the barrier; a warp done before that, some 10 us later,
  // would read the last step's and count a step too much).
  __device__ __forceinline__ void add() const {
    if (!clock_ || threadIdx.x % 32 != 0) return;
    const int w = threadIdx.x / 32;
    const unsigned long long* t = stamps()[w];
    unsigned long long* out = clock_ + kClockSlots + (static_cast<size_t>(block_) * kClockWarpsPerBlock + w) * kWarpSlots;
    const unsigned long long listed = *static_cast<volatile unsigned long long*>(&clock_[kClockStampListed]);
    out[kWarpStart] += t[kWarpStart] > listed ? t[kWarpStart] - listed : 0;
    for (int k = kWarpWalls; k <= kWarpFinish; ++k) out[k] += t[k] - t[k - 1];
    out[kWarpSums] += global_ns() - t[kWarpFinish];
  }

 private:
  __device__ static unsigned long long (&stamps())[kClockWarpsPerBlock][kWarpSlots] {
    __shared__ unsigned long long s[kClockWarpsPerBlock][kWarpSlots];
    return s;
  }
  unsigned long long* clock_;  // DeviceState::phase_clock, or null
  int block_;
};
#endif

}  // namespace pdsim::cuda
