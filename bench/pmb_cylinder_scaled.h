// The PMB cylinder scene scaled to N particles: the same grains, bed height and shaking, with
// the cylinder's radius and length scaled by (N/1000)^(1/3). Shared by the benchmarks.
#pragma once

#include <cmath>
#include <string>

#include "dem/core/format.h"
#include "dem/scene/scene_io.h"

namespace pdsim::bench {

struct CylinderCase {
  int particles = 1000;
  std::string normal = "HERTZ";
  std::string tangential = "MINDLIN";
  double young_scale = 0.001;
};

inline double cylinder_scale(int particles) { return std::cbrt(particles / 1000.0); }

inline Scene pmb_cylinder_scene(const CylinderCase& c) {
  const double s = cylinder_scale(c.particles);
  const std::string text = strf(R"(
name: "pmb-cylinder-%d"
material { name: "steel" density: 7850 youngs_modulus: 210e9 poisson_ratio: 0.3 }
interaction { material_a: "steel" material_b: "steel" restitution: 0.6 friction: 0.3 }
interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: 0.3 }
contact { normal: %s tangential: %s young_scale: %g lsd_stiffness: 2e4 }
gravity { z: -9.81 }
body {
  name: "container"
  motion { translation { axis { z: 1 } amplitude: 0.002 frequency: 25 } }
  cavity { name: "cylinder"
           cylinder { center { z: %.9g } axis { z: 1 } radius: %.9g length: %.9g } }
}
particles { name: "balls" cavity: "cylinder" material: "steel" radius: 0.0015 count: %d
            packing { seed: 1 } }
time_step { characteristic_speed: 1.9 }
duration: 1
)",
                                c.particles, c.normal.c_str(), c.tangential.c_str(), c.young_scale,
                                0.03 * s, 0.015 * s, 0.06 * s, c.particles);
  return parse_scene_text(text, "pmb-cylinder-scaled");
}

}  // namespace pdsim::bench
