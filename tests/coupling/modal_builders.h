// Modal-structure scenarios for the coupling tests, written as the text a user writes.
#pragma once

#include <string>

#include "scenario_builders.h"

namespace pdsim::test {

// A steel strip 0.6 m long (EI = 12 N m^2, 0.47 kg/m: f_1 = 8.1 Hz) along x, bending along y
// (horizontal: gravity is -z), `more` inside cantilever { } (modes, attachment, ...).
inline std::string beam_text(const std::string& more,
                             const std::string& force = "force { amplitude: 1 frequency: 8 }",
                             const std::string& model_more = "") {
  return strf(
      "modal { body: \"mass\" cantilever { length: 0.6 bending_stiffness: 12 mass_per_length: 0.47 "
      "damping_ratio: 0.02 axis { x: 1 } deflection { y: 1 } %s } %s %s }",
      more.c_str(), force.c_str(), model_more.c_str());
}

// The seated-ball scene (scenario_builders.h) on a modal structure written as `structure`.
inline Scenario modal_scenario(const std::string& structure) {
  return scenario_from_text(seated_ball_scenario(0.005, structure));
}

}  // namespace pdsim::test
