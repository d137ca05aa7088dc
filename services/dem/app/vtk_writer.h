// VTK legacy files for ParaView: particles as points with radius and velocity (show them with
// the Point Gaussian representation, scale by radius), cavities as surface meshes.
#pragma once

#include <string>

#include "dem/core/scene_setup.h"
#include "dem/core/solver.h"

namespace pdsim {

void write_particles_vtk(const std::string& path, const ParticleSnapshot& s, double t);
void write_cavities_vtk(const std::string& path, const SceneSetup& setup);

}  // namespace pdsim
