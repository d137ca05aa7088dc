// Scenarios for the coupling tests, written as the text a user writes.
#pragma once

#include <string>

#include "coupling/scenario_io.h"
#include "dem/core/format.h"

namespace pdsim::test {

// One steel ball (radius `r`) resting on the bottom cap of a snug vertical cylinder: below 1 g
// of acceleration it never leaves the cap, so the damper is an added mass m_p = rho 4/3 pi r^3.
// `structure` is the text inside structure { }.
inline std::string seated_ball_scenario(double r, const std::string& structure, const std::string& extra = "") {
  return strf(R"(name: "seated-ball"
scene {
  name: "seated-ball"
  material { name: "steel" density: 7850 youngs_modulus: 210e9 poisson_ratio: 0.3 }
  interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: 0.3 }
  contact { normal: LSD tangential: COULOMB lsd_stiffness: 1e7 }
  gravity { z: -9.81 }
  body { name: "mass" motion { at_rest: true }
         cavity { name: "cup" cylinder { axis { z: 1 } radius: %.17g length: %.17g } } }
  particles { name: "ball" cavity: "cup" material: "steel" radius: %.17g
              explicit { position { z: %.17g } }
              packing { settle: true settle_time: 0.02 } }
  duration: 0.1
}
structure { %s }
%s
)",
              1.05 * r, 4 * r, r, -2 * r + r, structure.c_str(), extra.c_str());
}

inline Scenario scenario_from_text(const std::string& text) {
  return prepared_scenario(parse_scenario_text(text, "test scenario"), "test scenario");
}

}  // namespace pdsim::test
