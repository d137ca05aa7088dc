// Uniform-grid broadphase, one grid per cavity over its fixed bounding box (the walls do not move
// in the body frame). Cells are at least one largest diameter wide, so every contact partner of
// a particle lies in its own or one of the 26 neighbouring cells. A stable counting sort keeps
// the neighbour order, and so the results, reproducible.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "dem/core/grid_geometry.h"
#include "dem/core/particle_init.h"

namespace pdsim {

class CellGrid {
 public:
  // Cells at least one largest diameter plus `skin` wide.
  void configure(const CavitySet& cavities, const std::vector<ParticleInit>& particles, double skin);

  template <class T>
  void build(const std::vector<V3<T>>& x, const std::vector<int>& cavity);

  bool active(int cavity) const { return grids_[cavity].active; }
  // Calls fn(j) for every particle j in the 27 cells around p (j may equal the caller).
  template <class T, class Fn>
  void for_each_near(int cavity, const V3<T>& p, Fn&& fn) const;

  // The cavities' grids (the CUDA backend bins with the very same cells).
  const std::vector<CavityGrid>& grids() const { return grids_; }
  int cell_count() const { return static_cast<int>(cell_start_.size()) - 1; }

  // Particles in cell order (for reordering storage by locality).
  const std::vector<int>& order() const { return order_; }

 private:
  template <class T>
  void cell_coords(const CavityGrid& g, const V3<T>& p, int c[3]) const { grid_coords(g, p, c); }
  int cell_index(const CavityGrid& g, const int c[3]) const { return grid_cell_index(g, c); }

  std::vector<CavityGrid> grids_;
  std::vector<int> cell_start_;  // size cells + 1
  std::vector<int> cell_of_;     // per particle; -1 when not gridded
  std::vector<int> order_;
  std::vector<int> cursor_;
};

template <class T>
void CellGrid::build(const std::vector<V3<T>>& x, const std::vector<int>& cavity) {
  const size_t n = x.size();
  cell_of_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0);
  for (size_t i = 0; i < n; ++i) {
    const CavityGrid& g = grids_[cavity[i]];
    if (!g.active) { cell_of_[i] = -1; continue; }
    int c[3];
    cell_coords(g, x[i], c);
    cell_of_[i] = cell_index(g, c);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  order_.resize(static_cast<size_t>(cell_start_.back()));
  for (size_t i = 0; i < n; ++i)
    if (cell_of_[i] >= 0) order_[cursor_[cell_of_[i]]++] = static_cast<int>(i);
}

template <class T, class Fn>
void CellGrid::for_each_near(int cavity, const V3<T>& p, Fn&& fn) const {
  const CavityGrid& g = grids_[cavity];
  int c[3];
  cell_coords(g, p, c);
  const int z0 = std::max(c[2] - 1, 0), z1 = std::min(c[2] + 1, g.n[2] - 1);
  const int y0 = std::max(c[1] - 1, 0), y1 = std::min(c[1] + 1, g.n[1] - 1);
  const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, g.n[0] - 1);
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y) {
      const int row = g.offset + g.n[0] * (y + g.n[1] * z);
      for (int k = cell_start_[row + x0]; k < cell_start_[row + x1 + 1]; ++k) fn(order_[k]);
    }
}

}  // namespace pdsim
