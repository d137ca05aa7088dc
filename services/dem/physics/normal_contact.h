// Normal force laws. Contact exists while the overlap is positive; the force never pulls
// (no-tension rule): when damping would make it attractive it is zero.
#pragma once

#include <cmath>

#include "dem/physics/contact_law.h"

namespace pdsim {

template <class T>
struct NormalResult {
  T force = 0;        // N, repulsive magnitude after the no-tension clamp
  T elastic = 0;      // N, elastic part
  T energy = 0;       // J, stored elastic energy
  T stiffness = 0;    // N/m, k_n (LSD) or k of F = k delta^3/2 (Hertz), for the tangential law
};

// Damping coefficients c of F_d = c delta' (N s/m): LSD 2 zeta sqrt(k_n m*), Hertz
// g sqrt(m* k) delta^1/4 (k of F = k delta^3/2).
template <class T>
PDSIM_HD T lsd_damping_coefficient(const PairLaw<T>& law, T m_eff) {
  return T(2) * law.damping * std::sqrt(law.kn * m_eff);
}
template <class T>
PDSIM_HD T hertz_damping_coefficient(const PairLaw<T>& law, T k, T sqrt_delta, T m_eff) {
  return law.damping * std::sqrt(m_eff * k * sqrt_delta);
}

// delta: overlap (m, > 0); delta_dot: approach rate (m/s, > 0 while approaching).
template <class T>
PDSIM_HD NormalResult<T> lsd_normal(const PairLaw<T>& law, T delta, T delta_dot, T m_eff) {
  NormalResult<T> r;
  r.stiffness = law.kn;
  r.elastic = law.kn * delta;
  const T c = lsd_damping_coefficient(law, m_eff);
  r.force = r.elastic + c * delta_dot;
  if (r.force < T(0)) r.force = T(0);
  r.energy = T(0.5) * law.kn * delta * delta;
  return r;
}

template <class T>
PDSIM_HD NormalResult<T> hertz_normal(const PairLaw<T>& law, T delta, T delta_dot, T m_eff,
                                      T r_eff) {
  NormalResult<T> r;
  const T k = T(4) / T(3) * law.e_star * std::sqrt(r_eff);
  const T sqrt_delta = std::sqrt(delta);
  r.stiffness = k;
  r.elastic = k * delta * sqrt_delta;
  const T c = hertz_damping_coefficient(law, k, sqrt_delta, m_eff);
  r.force = r.elastic + c * delta_dot;
  if (r.force < T(0)) r.force = T(0);
  r.energy = T(0.4) * r.elastic * delta;
  return r;
}

// What the solver asks of a normal law, one specialisation per entry of PDSIM_NORMAL_LAWS
// (physics/law_list.h); CPU and CUDA both call these. force: the law at overlap delta;
// damping_coefficient: its c of F_d = c delta'; onset_damping: its mean damping force over a
// contact's first `span` at approach speed v (normal_force); tangential_spring: k_t and c_t of
// MINDLIN's spring beside it; kSpringFollowsOverlap: k_t changes with delta, so the spring's
// stored energy changes with no work done and evaluate_contact books that exchange.

template <>
struct NormalLawOps<NormalLaw::kLsd> {
  static constexpr bool kSpringFollowsOverlap = false;
  template <class T>
  static PDSIM_HD NormalResult<T> force(const PairLaw<T>& law, T delta, T delta_dot, T m_eff, T) {
    return lsd_normal(law, delta, delta_dot, m_eff);
  }
  template <class T>
  static PDSIM_HD T damping_coefficient(const PairLaw<T>& law, T, T m_eff, T) {
    return lsd_damping_coefficient(law, m_eff);
  }
  template <class T>
  static PDSIM_HD T onset_damping(const PairLaw<T>& law, T span, T v, T m_eff, T, T dt) {
    return lsd_damping_coefficient(law, m_eff) * v * span / dt;
  }
  // k_t = ratio k_n, c_t = 2 zeta sqrt(k_t m*).
  template <class T>
  static PDSIM_HD void tangential_spring(const PairLaw<T>& law, T, T m_eff, T, T* kt, T* ct) {
    *kt = law.kt_ratio * law.kn;
    *ct = T(2) * law.damping * std::sqrt(*kt * m_eff);
  }
};

template <>
struct NormalLawOps<NormalLaw::kHertz> {
  static constexpr bool kSpringFollowsOverlap = true;
  template <class T>
  static PDSIM_HD NormalResult<T> force(const PairLaw<T>& law, T delta, T delta_dot, T m_eff,
                                        T r_eff) {
    return hertz_normal(law, delta, delta_dot, m_eff, r_eff);
  }
  template <class T>
  static PDSIM_HD T damping_coefficient(const PairLaw<T>& law, T delta, T m_eff, T r_eff) {
    return hertz_damping_coefficient(law, T(4) / T(3) * law.e_star * std::sqrt(r_eff),
                                     std::sqrt(delta), m_eff);
  }
  template <class T>
  static PDSIM_HD T onset_damping(const PairLaw<T>& law, T span, T v, T m_eff, T r_eff, T dt) {
    const T k = T(4) / T(3) * law.e_star * std::sqrt(r_eff);
    const T reach = v * span;  // overlap half a step ahead
    return law.damping * std::sqrt(m_eff * k) * std::sqrt(std::sqrt(reach)) * reach / T(1.25) / dt;
  }
  // Mindlin k_t = 8 G* sqrt(R* delta), c_t = g sqrt(2/3) sqrt(k_t m*) (the EDEM form with the
  // calibrated g).
  template <class T>
  static PDSIM_HD void tangential_spring(const PairLaw<T>& law, T delta, T m_eff, T r_eff, T* kt,
                                         T* ct) {
    *kt = T(8) * law.g_star * std::sqrt(r_eff * delta);
    *ct = law.damping * T(0.816496580927726) * std::sqrt(*kt * m_eff);
  }
};

// Mean damping force over the time since touch plus half a step, for the first step of a
// contact (approach speed taken as constant over it). Velocity Verlet applies each step's force
// for a whole step, so without this the impulse depends on where inside a step the grains
// touched: a first-order error in dt, because the damping force starts at once (LSD: c v) or
// steeply (Hertz: as delta^1/4); it cost up to 7% in restitution at 50 steps per contact. The
// elastic force starts from zero and its start and end errors cancel: it is left as it is.
// The dispatches below are switches with a case per registered law (physics/law_list.h), not
// on_normal_law's lambdas: a kernel's compiler inlines a lambda later than these forced-inline
// calls, and the float kernels then fused other products into FMAs than the two-way branches
// they replace did (different roundings).
template <class T>
PDSIM_HD T onset_mean_damping(NormalLaw law_kind, const PairLaw<T>& law, T age, T delta_dot,
                              T m_eff, T r_eff, T dt) {
  const T span = age + T(0.5) * dt, v = delta_dot;
  switch (law_kind) {
#define PDSIM_CASE(e, value, NAME) \
  case NormalLaw::e:               \
    return NormalLawOps<NormalLaw::e>::onset_damping(law, span, v, m_eff, r_eff, dt);
    PDSIM_NORMAL_LAWS(PDSIM_CASE)
#undef PDSIM_CASE
  }
  PDSIM_NO_OTHER_LAW();
}

template <class T>
PDSIM_HD NormalResult<T> law_normal_force(NormalLaw law_kind, const PairLaw<T>& law, T delta,
                                          T delta_dot, T m_eff, T r_eff) {
  switch (law_kind) {
#define PDSIM_CASE(e, value, NAME) \
  case NormalLaw::e:               \
    return NormalLawOps<NormalLaw::e>::force(law, delta, delta_dot, m_eff, r_eff);
    PDSIM_NORMAL_LAWS(PDSIM_CASE)
#undef PDSIM_CASE
  }
  PDSIM_NO_OTHER_LAW();
}

// dt > 0 enables the first-step treatment (a contact younger than one step: delta < delta' dt).
template <class T>
PDSIM_HD NormalResult<T> normal_force(NormalLaw law_kind, const PairLaw<T>& law, T delta,
                                      T delta_dot, T m_eff, T r_eff, T dt = T(0)) {
  NormalResult<T> r = law_normal_force(law_kind, law, delta, delta_dot, m_eff, r_eff);
  if (dt > T(0) && delta_dot > T(0) && delta < delta_dot * dt)
    r.force = r.elastic + onset_mean_damping(law_kind, law, delta / delta_dot, delta_dot, m_eff,
                                             r_eff, dt);
  return r;
}

// The normal damping coefficient at overlap delta (m, > 0).
template <class T>
PDSIM_HD T normal_damping_coefficient(NormalLaw law_kind, const PairLaw<T>& law, T delta, T m_eff,
                                      T r_eff) {
  switch (law_kind) {
#define PDSIM_CASE(e, value, NAME) \
  case NormalLaw::e:               \
    return NormalLawOps<NormalLaw::e>::damping_coefficient(law, delta, m_eff, r_eff);
    PDSIM_NORMAL_LAWS(PDSIM_CASE)
#undef PDSIM_CASE
  }
  PDSIM_NO_OTHER_LAW();
}

// Tangential spring stiffness and damping coefficient matching the normal law
// (NormalLawOps::tangential_spring).
template <class T>
PDSIM_HD void tangential_coefficients(NormalLaw law_kind, const PairLaw<T>& law, T delta,
                                      T m_eff, T r_eff, T* kt, T* ct) {
  switch (law_kind) {
#define PDSIM_CASE(e, value, NAME) \
  case NormalLaw::e:               \
    return NormalLawOps<NormalLaw::e>::tangential_spring(law, delta, m_eff, r_eff, kt, ct);
    PDSIM_NORMAL_LAWS(PDSIM_CASE)
#undef PDSIM_CASE
  }
  PDSIM_NO_OTHER_LAW();
}

// Whether the normal law's tangential spring stiffens with the overlap: comparisons, not
// on_normal_law, because the check shapes evaluate_contact's branches (see resists_rolling).
PDSIM_HD bool spring_follows_overlap(NormalLaw law_kind) {
#define PDSIM_FOLLOWS(e, value, NAME) \
  (law_kind == NormalLaw::e && NormalLawOps<NormalLaw::e>::kSpringFollowsOverlap) ||
  return PDSIM_NORMAL_LAWS(PDSIM_FOLLOWS) false;
#undef PDSIM_FOLLOWS
}

}  // namespace pdsim
