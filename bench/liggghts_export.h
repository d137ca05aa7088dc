// Writes a pdsim state as a LIGGGHTS data file (atom_style granular: id type diameter density
// x y z, then velocities), so that LIGGGHTS starts from exactly the same grains.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "dem/core/solver.h"

namespace pdsim::bench {

inline void write_liggghts_data(const std::string& path, const ParticleSolver& solver,
                                double density) {
  const ParticleSnapshot s = solver.snapshot();
  const CavityModel& c = solver.setup().cavities.cavities[0];
  std::ofstream out(path);
  out.precision(12);
  const size_t n = s.position.size();
  out << "pdsim state at t = " << solver.time() << " s\n\n" << n << " atoms\n2 atom types\n\n";
  const double pad = 0.05 * std::fabs(c.hi.z - c.lo.z);
  out << c.lo.x - pad << ' ' << c.hi.x + pad << " xlo xhi\n" << c.lo.y - pad << ' ' << c.hi.y + pad
      << " ylo yhi\n" << c.lo.z - pad << ' ' << c.hi.z + pad << " zlo zhi\n\nAtoms\n\n";
  for (size_t i = 0; i < n; ++i)
    out << i + 1 << " 1 " << 2 * s.radius[i] << ' ' << density << ' ' << s.position[i].x << ' '
        << s.position[i].y << ' ' << s.position[i].z << '\n';
  out << "\nVelocities\n\n";
  for (size_t i = 0; i < n; ++i)
    out << i + 1 << ' ' << s.velocity[i].x << ' ' << s.velocity[i].y << ' ' << s.velocity[i].z << ' '
        << s.spin[i].x << ' ' << s.spin[i].y << ' ' << s.spin[i].z << '\n';
}

}  // namespace pdsim::bench
