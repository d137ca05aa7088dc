// Coefficients of one interaction pair (two materials, or a material and a wall), prepared once
// at set-up so that a contact only combines them with its own radii and masses.
#pragma once

#include "dem/physics/hd.h"

namespace pdsim {

enum class NormalLaw : int { kLsd = 1, kHertz = 2 };
enum class TangentialLaw : int { kNone = 0, kCoulomb = 1, kMindlin = 2 };
enum class RollingLaw : int { kNone = 0, kConstantTorque = 1 };

// Which laws a scene uses; the same for every contact of the scene.
struct ContactConfig {
  NormalLaw normal = NormalLaw::kHertz;
  TangentialLaw tangential = TangentialLaw::kCoulomb;
  RollingLaw rolling = RollingLaw::kNone;
};

template <class T>
struct PairLaw {
  PairLaw() = default;
  template <class U>  // the same coefficients in another precision
  explicit PairLaw(const PairLaw<U>& o)
      : e_star(T(o.e_star)), g_star(T(o.g_star)), kn(T(o.kn)), damping(T(o.damping)),
        kt_ratio(T(o.kt_ratio)), mu(T(o.mu)), mu_roll(T(o.mu_roll)), relax_rate(T(o.relax_rate)),
        coulomb_viscosity(T(o.coulomb_viscosity)) {}

  T e_star = 0;      // Pa, effective Young's modulus (Hertz)
  T g_star = 0;      // Pa, effective shear modulus (Mindlin with Hertz)
  T kn = 0;          // N/m, normal stiffness (LSD)
  T damping = 0;     // LSD: damping ratio zeta; Hertz: g of F_d = g sqrt(m* k) delta^1/4 v_n.
                     // Both calibrated so that the no-tension rule delivers the restitution asked.
  T kt_ratio = 0;    // k_t / k_n (LSD Mindlin)
  T mu = 0;          // sliding friction
  T mu_roll = 0;     // rolling friction
  T relax_rate = 0;  // 1/s: the history-free Coulomb and rolling laws are viscous below their cap,
                     // with a relaxation time of a tenth of the shortest contact duration
                     // (at most 4 steps/relaxation: stable in dense beds)
  T coulomb_viscosity = 0;  // N s/m: when > 0, the history-free Coulomb law's gamma_t for every
                            // contact (as LIGGGHTS' gammat), instead of the relaxation rule
};

}  // namespace pdsim
