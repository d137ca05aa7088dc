// One cavity's uniform grid: its box, cell size and place in the shared cell arrays. The CPU
// grid and the CUDA grid bin particles with the same function, so both see the same cells.
#pragma once

#include <cmath>

#include "dem/physics/vec3.h"

namespace pdsim {

struct CavityGrid {
  V3d lo;
  double cell = 1;
  int n[3] = {1, 1, 1};
  int offset = 0;         // first cell of this cavity in the shared cell arrays
  bool active = false;    // false for a cavity holding fewer than two particles: no search at all
};

PDSIM_HD int clamp_cell(int c, int n) { return c < 0 ? 0 : (c >= n ? n - 1 : c); }

// Clamping keeps close particles in the same or adjacent cells, so strays stay correct.
template <class T>
PDSIM_HD void grid_coords(const CavityGrid& g, const V3<T>& p, int c[3]) {
  const double rel[3] = {static_cast<double>(p.x) - g.lo.x, static_cast<double>(p.y) - g.lo.y,
                         static_cast<double>(p.z) - g.lo.z};
  for (int a = 0; a < 3; ++a) c[a] = clamp_cell(static_cast<int>(std::floor(rel[a] / g.cell)), g.n[a]);
}

PDSIM_HD int grid_cell_index(const CavityGrid& g, const int c[3]) {
  return g.offset + c[0] + g.n[0] * (c[1] + g.n[1] * c[2]);
}

}  // namespace pdsim
