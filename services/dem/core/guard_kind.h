// The guards a backend can trip (light header: the CUDA kernels include it).
#pragma once

namespace pdsim {

enum class GuardKind : int {
  kNone = 0,
  kOverlap = 1,    // value: overlap / radius; partner: particle id, or -1 - wall surface
  kEscape = 2,     // value: signed distance (< 0); partner: wall surface
  kContacts = 3,   // value: contact count
  kNan = 4,
  kSpeed = 5,      // value: speed, m/s
  kNeighbors = 6,  // value: neighbour count (CUDA list capacity)
  kCellFull = 7,   // value: particles in the cell (CUDA cell capacity)
};

struct GuardHit {
  GuardKind kind = GuardKind::kNone;
  double value = 0;
  int partner = 0;
};

}  // namespace pdsim
