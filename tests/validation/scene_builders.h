// Small helpers for the energy and hard-case validation tests: scenes written as protobuf text
// (readable, and the same format a user writes), stepping by whole steps, ledger sums.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "dem/core/format.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"

namespace pdsim::test {

inline Scene scene_from_text(const std::string& text) { return parse_scene_text(text, "test scene"); }

// Steel (density 7800 kg/m^3, E = 210 GPa, nu = 0.3); young_scale in the contact block softens it.
inline std::string steel_material() {
  return "material { name: \"steel\" density: 7800 youngs_modulus: 2.1e11 poisson_ratio: 0.3 }\n";
}

// Steel-steel and steel-wall interaction entries with the same coefficients.
inline std::string steel_pairs(double restitution, double friction, double rolling = 0) {
  return strf("interaction { material_a: \"steel\" material_b: \"steel\" restitution: %.17g "
              "friction: %.17g rolling_friction: %.17g }\n"
              "interaction { material_a: \"steel\" material_b: \"wall\" restitution: %.17g "
              "friction: %.17g rolling_friction: %.17g }\n",
              restitution, friction, rolling, restitution, friction, rolling);
}

// A body holding one box cavity "box" centred at the origin; `motion` is the text of a Motion.
inline std::string box_body(double hx, double hy, double hz, const std::string& motion) {
  return strf("body { name: \"damper\" motion { %s } cavity { name: \"box\" box { half_extents "
              "{ x: %.17g y: %.17g z: %.17g } } } }\n",
              motion.c_str(), hx, hy, hz);
}

// x = A sin(2 pi f t + phase) along z; phase pi/2 starts the body at rest at its top.
inline std::string sine_z(double amplitude, double frequency, double phase = 0) {
  return strf("translation { axis { z: 1 } amplitude: %.17g frequency: %.17g phase: %.17g }",
              amplitude, frequency, phase);
}

inline std::string explicit_particle(const V3d& x, const V3d& v) {
  return strf("explicit { position { x: %.17g y: %.17g z: %.17g } velocity { x: %.17g y: %.17g z: "
              "%.17g } }",
              x.x, x.y, x.z, v.x, v.y, v.z);
}

// Advance by a whole number of steps.
inline IntervalResult advance_steps(ParticleSolver& solver, uint64_t steps, const KinematicsSource& k) {
  return solver.advance(static_cast<double>(steps) * solver.dt(), k);
}

// Kinetic + potential + elastic: the mechanical energy the ledger balances.
inline double mechanical(const EnergyLedger& l) {
  return l.kinetic_translation() + l.kinetic_rotation() + l.potential_gravity() + l.elastic();
}

inline double dissipated(const EnergyLedger& l) {
  return l.normal_damping() + l.tangential_damping() + l.sliding_friction() + l.rolling() +
         l.tangential_stiffness();
}

inline double kinetic(const EnergyLedger& l) { return l.kinetic_translation() + l.kinetic_rotation(); }

inline double particle_mass(double density, double radius) {
  return density * 4.0 / 3.0 * M_PI * radius * radius * radius;
}

}  // namespace pdsim::test
