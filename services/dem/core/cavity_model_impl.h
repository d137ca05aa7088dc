// Template part of cavity_model.h (the material lookup comes from the contact table).
#pragma once

#include <limits>

namespace pdsim {

namespace cavity_detail {
void add_shape(const Cavity& cavity, CavityModel* model, std::vector<WallSurface<double>>* out);
}

template <class MaterialIndex>
CavitySet build_cavities(const Scene& scene, const MaterialIndex& wall_material_index) {
  CavitySet set;
  for (int b = 0; b < scene.body_size(); ++b) {
    for (const Cavity& c : scene.body(b).cavity()) {
      CavityModel m;
      m.name = c.name();
      m.shape = c;
      m.body = b;
      m.wall_material = wall_material_index(c.wall_material());
      m.first_surface = static_cast<int>(set.surfaces.size());
      cavity_detail::add_shape(c, &m, &set.surfaces);
      m.surface_count = static_cast<int>(set.surfaces.size()) - m.first_surface;
      set.cavities.push_back(m);
    }
  }
  return set;
}

}  // namespace pdsim
