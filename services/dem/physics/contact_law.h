// Coefficients of one interaction pair (two materials, or a material and a wall), prepared once
// at set-up so that a contact only combines them with its own radii and masses.
#pragma once

#include <type_traits>

#include "dem/physics/hd.h"
#include "dem/physics/law_list.h"

namespace pdsim {

// The registered laws (physics/law_list.h), numbered as in the scene.
enum class NormalLaw : int { PDSIM_NORMAL_LAWS(PDSIM_LAW_ENUMERATOR) };
enum class TangentialLaw : int { PDSIM_TANGENTIAL_LAWS(PDSIM_LAW_ENUMERATOR) };
enum class RollingLaw : int { PDSIM_ROLLING_LAWS(PDSIM_LAW_ENUMERATOR) };

// Returns on(std::integral_constant<Kind, k>{}) for the registered law k, one case per entry of
// its list: the caller takes the law's piece, e.g. NormalLawOps<decltype(c)::value>, so a law
// registered without that piece fails to build.
#define PDSIM_LAW_CASE(e, value, NAME) \
  case Kind::e:                         \
    return on(std::integral_constant<Kind, Kind::e>{});
#define PDSIM_DEFINE_ON_LAW(on_law, KindType, LIST) \
  template <class On>                                \
  PDSIM_HD decltype(auto) on_law(KindType k, On&& on) { \
    using Kind = KindType;                           \
    switch (k) { LIST(PDSIM_LAW_CASE) }              \
    PDSIM_NO_OTHER_LAW();                            \
  }
PDSIM_DEFINE_ON_LAW(on_normal_law, NormalLaw, PDSIM_NORMAL_LAWS)
PDSIM_DEFINE_ON_LAW(on_tangential_law, TangentialLaw, PDSIM_TANGENTIAL_LAWS)
PDSIM_DEFINE_ON_LAW(on_rolling_law, RollingLaw, PDSIM_ROLLING_LAWS)
#undef PDSIM_DEFINE_ON_LAW
#undef PDSIM_LAW_CASE

// The force functions of each law, CPU and CUDA: physics/normal_contact.h, physics/contact.h.
template <NormalLaw>
struct NormalLawOps;
template <TangentialLaw>
struct TangentialLawOps;
template <RollingLaw>
struct RollingLawOps;

// OpsOf<decltype(k)>: the force functions of the law k that on_*_law hands over.
template <class Law>
struct OpsFor;
template <NormalLaw L>
struct OpsFor<std::integral_constant<NormalLaw, L>> {
  using type = NormalLawOps<L>;
};
template <TangentialLaw L>
struct OpsFor<std::integral_constant<TangentialLaw, L>> {
  using type = TangentialLawOps<L>;
};
template <RollingLaw L>
struct OpsFor<std::integral_constant<RollingLaw, L>> {
  using type = RollingLawOps<L>;
};
template <class Law>
using OpsOf = typename OpsFor<Law>::type;

// Which laws a scene uses; the same for every contact of the scene. The defaults are the
// scene's for an unset field (NORMAL_UNSET: HERTZ, TANGENTIAL_UNSET: COULOMB).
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
