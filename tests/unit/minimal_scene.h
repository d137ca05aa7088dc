// The smallest scene that validates: one steel grain set in a cylinder that shakes along its
// axis. Tests change one field of it and expect exactly one problem.
#pragma once

namespace pdsim {

inline constexpr const char* kMinimalScene = R"scene(
name: "minimal"
material { name: "steel" density: 7800 youngs_modulus: 2.1e11 poisson_ratio: 0.3 }
interaction { material_a: "steel" material_b: "steel" restitution: 0.8 friction: 0.3 }
interaction { material_a: "steel" material_b: "wall" restitution: 0.8 friction: 0.3 }
body {
  name: "damper"
  motion { translation { axis { z: 1 } amplitude: 0.001 frequency: 30 } }
  cavity { name: "hole" cylinder { axis { z: 1 } radius: 0.01 length: 0.02 } }
}
particles { name: "grains" cavity: "hole" material: "steel" radius: 0.0015 count: 50 }
gravity { z: -9.81 }
duration: 0.5
)scene";

}  // namespace pdsim
