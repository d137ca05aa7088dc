// A spur-gear pair for the gear model's tests: the dynamics' parameters written out, and the
// scenario text a user writes (the shipped pair: module 3 mm, 40/40 teeth, 20 mm face).
#pragma once

#include <cmath>
#include <string>

#include "adapters/gear/gear_dynamics.h"
#include "dem/core/format.h"

namespace pdsim::test {

// Steel disks of pitch radius 60 mm and face 20 mm (no holes): m = rho pi r^2 b, I = m r^2 / 2.
inline GearPairParameters steel_pair(double mesh_zeta = 0.05, double bearing_zeta = 0.02) {
  const double pi = 3.14159265358979323846, rho = 7850, r = 0.06, b = 0.02;
  const double m = rho * pi * r * r * b, inertia = 0.5 * m * r * r,
               rb = r * std::cos(20 * pi / 180);
  GearPairParameters p;
  p.inertia1 = p.inertia2 = inertia;
  p.mass1 = p.mass2 = m;
  p.base_radius1 = p.base_radius2 = rb;
  p.bearing_k1 = p.bearing_k2 = 5e8;
  p.bearing_c1 = p.bearing_c2 = 2 * bearing_zeta * std::sqrt(5e8 * m);
  const double me = 1 / (2 * rb * rb / inertia);
  p.mesh_damping = 2 * mesh_zeta * std::sqrt(3e8 * me);
  p.omega1 = p.omega2 = 1000 * 2 * pi / 60;
  p.stiffness = MeshStiffnessWave(3e8, 1.6, 1.5, 1.0 / 666.6666666666666, true);
  return p;
}

// The text inside structure { gear { ... } }, with `holes` for each gear and more fields
// (`more` may give its own mesh { }, pinion { } or gear { } fields: they merge).
inline std::string gear_text(const std::string& pinion_holes, const std::string& gear_holes,
                             const std::string& more = "") {
  const std::string mesh =
      more.find("mesh {") == std::string::npos ? "mesh { stiffness: 3e8 contact_ratio: 1.6 }" : "";
  return strf(R"(gear {
  module: 0.003 face_width: 0.02 speed: 1000 input_torque: 100
  pinion { teeth: 40 bearing_stiffness: 5e8 bearing_damping_ratio: 0.02 %s }
  gear   { teeth: 40 bearing_stiffness: 5e8 bearing_damping_ratio: 0.02 %s }
  %s
  %s
})",
              pinion_holes.c_str(), gear_holes.c_str(), mesh.c_str(), more.c_str());
}

// A whole scenario: steel grains, Hertz-Mindlin with a softened modulus, gravity in the gears'
// plane; `structure` is the text inside structure { }; `scene_extra` may give its own time_step.
inline std::string gear_scenario(const std::string& structure, const std::string& extra = "",
                                 const std::string& scene_extra = "") {
  const std::string step = scene_extra.find("time_step") == std::string::npos
                               ? "time_step { fraction_of_contact: 0.03125 }"
                               : "";
  return strf(R"(name: "gear-test"
scene {
  name: "gear-test"
  material { name: "steel" density: 7850 youngs_modulus: 210e9 poisson_ratio: 0.3 }
  interaction { material_a: "steel" material_b: "steel" restitution: 0.6 friction: 0.3 }
  interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: 0.3 }
  contact { normal: HERTZ tangential: MINDLIN young_scale: 0.01 }
  gravity { y: -9.81 }
  %s
  duration: 0.01
  %s
}
structure { %s }
%s
)",
              step.c_str(), scene_extra.c_str(), structure.c_str(), extra.c_str());
}

}  // namespace pdsim::test
