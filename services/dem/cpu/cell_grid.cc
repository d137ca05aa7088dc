#include "dem/cpu/cell_grid.h"

namespace pdsim {

void CellGrid::configure(const CavitySet& cavities, const std::vector<ParticleInit>& particles,
                         double skin) {
  const size_t nc = cavities.cavities.size();
  grids_.assign(nc, CavityGrid{});
  std::vector<int> count(nc, 0);
  std::vector<double> max_radius(nc, 0);
  std::vector<V3d> lo(nc, V3d{1e300, 1e300, 1e300}), hi(nc, V3d{-1e300, -1e300, -1e300});
  for (const ParticleInit& p : particles) {
    ++count[p.cavity];
    max_radius[p.cavity] = std::max(max_radius[p.cavity], p.radius);
    lo[p.cavity] = {std::min(lo[p.cavity].x, p.position.x), std::min(lo[p.cavity].y, p.position.y),
                    std::min(lo[p.cavity].z, p.position.z)};
    hi[p.cavity] = {std::max(hi[p.cavity].x, p.position.x), std::max(hi[p.cavity].y, p.position.y),
                    std::max(hi[p.cavity].z, p.position.z)};
  }
  int offset = 0;
  for (size_t c = 0; c < nc; ++c) {
    CavityGrid& g = grids_[c];
    g.offset = offset;
    g.active = count[c] >= 2;
    if (!g.active) continue;
    const CavityModel& cav = cavities.cavities[c];
    // A half-space has no box of its own: grid the particles' initial extent, generously padded.
    const double pad = 8 * max_radius[c];
    V3d box_lo = cav.bounded ? cav.lo : lo[c] - V3d{pad, pad, pad};
    V3d box_hi = cav.bounded ? cav.hi : hi[c] + V3d{pad, pad, pad};
    const V3d size = box_hi - box_lo;
    g.lo = box_lo;
    g.cell = 2 * max_radius[c] + skin;
    // Keep the cell count near the particle count: an empty grid costs memory and scan time.
    const double cells = (size.x / g.cell + 1) * (size.y / g.cell + 1) * (size.z / g.cell + 1);
    const double budget = 8.0 * count[c] + 64;
    if (cells > budget) g.cell *= std::cbrt(cells / budget);
    const double extent[3] = {size.x, size.y, size.z};
    for (int a = 0; a < 3; ++a) g.n[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / g.cell)));
    offset += g.n[0] * g.n[1] * g.n[2];
  }
  cell_start_.assign(static_cast<size_t>(offset) + 1, 0);
}

}  // namespace pdsim
