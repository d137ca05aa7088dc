// The physics view of a scene's cavities: each becomes the wall surfaces the contact loop sees.
#pragma once

#include <string>
#include <vector>

#include "dem/physics/walls.h"
#include "scene.pb.h"

namespace pdsim {

struct CavityModel {
  std::string name;
  Cavity shape;                    // as the scene gives it (volume, bounds: scene/cavity_geometry.h)
  int body = 0;
  int wall_material = -1;          // index into the contact table's materials (rigid wall: last)
  int first_surface = 0;           // into the scene's surface list
  int surface_count = 0;
  V3d lo, hi;                      // bounding box in the body frame (infinite for a plane)
  bool bounded = true;             // false for a plane (half-space)
};

struct CavitySet {
  std::vector<CavityModel> cavities;
  std::vector<WallSurface<double>> surfaces;
  int index(const std::string& name) const;  // -1 if unknown
  // Smallest signed distance from p to the cavity's surfaces (negative: p is outside).
  double clearance(int cavity, const V3d& p) const;
};

V3d to_v3(const Vec3& v);
V3d unit(const V3d& v);

// wall_material_index(name) maps a cavity's wall_material to a table index (empty: rigid wall).
template <class MaterialIndex>
CavitySet build_cavities(const Scene& scene, const MaterialIndex& wall_material_index);

}  // namespace pdsim

#include "dem/core/cavity_model_impl.h"
