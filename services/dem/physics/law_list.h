// The contact laws, one entry each: X(enumerator, value, NAME). NAME and value are the law's
// enumerator in messages/scene.proto (the scene's `contact.normal`, `contact.tangential`,
// `contact.rolling`); the rest of a law is found from its enumerator, and a piece left out stops
// the build:
//   NormalLawOps<e> / TangentialLawOps<e> / RollingLawOps<e>   force, CPU and CUDA (physics/)
//   NormalSetupOf<e> / TangentialSetupOf<e> / RollingSetupOf<e> calibration, time step (core/)
//   NormalRulesOf<e> / TangentialRulesOf<e> / RollingRulesOf<e> scene validation (scene/)
// Every switch over a law kind, the CUDA kernels' law sets (cuda/contact_laws.cuh) and the
// scene's list of accepted names are expanded from these lists; docs/physics.md, "Adding a
// contact law", walks through one entry.
#pragma once

#define PDSIM_NORMAL_LAWS(X) \
  X(kLsd, 1, LSD)            \
  X(kHertz, 2, HERTZ)

#define PDSIM_TANGENTIAL_LAWS(X) \
  X(kCoulomb, 1, COULOMB)        \
  X(kMindlin, 2, MINDLIN)

#define PDSIM_ROLLING_LAWS(X) \
  X(kNone, 0, ROLLING_NONE)   \
  X(kConstantTorque, 1, CONSTANT_TORQUE)

// Helpers for the expansions.
#define PDSIM_LAW_ENUMERATOR(e, value, NAME) e = value,
#define PDSIM_LAW_COUNT(e, value, NAME) +1
