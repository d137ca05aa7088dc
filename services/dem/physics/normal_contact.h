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

// delta: overlap (m, > 0); delta_dot: approach rate (m/s, > 0 while approaching).
template <class T>
PDSIM_HD NormalResult<T> lsd_normal(const PairLaw<T>& law, T delta, T delta_dot, T m_eff) {
  NormalResult<T> r;
  r.stiffness = law.kn;
  r.elastic = law.kn * delta;
  const T c = T(2) * law.damping * std::sqrt(law.kn * m_eff);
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
  const T c = law.damping * std::sqrt(m_eff * k * sqrt_delta);  // g sqrt(m* k) delta^1/4
  r.force = r.elastic + c * delta_dot;
  if (r.force < T(0)) r.force = T(0);
  r.energy = T(0.4) * r.elastic * delta;
  return r;
}

template <class T>
PDSIM_HD NormalResult<T> normal_force(NormalLaw law_kind, const PairLaw<T>& law, T delta,
                                      T delta_dot, T m_eff, T r_eff) {
  return law_kind == NormalLaw::kLsd ? lsd_normal(law, delta, delta_dot, m_eff)
                                     : hertz_normal(law, delta, delta_dot, m_eff, r_eff);
}

// Tangential spring stiffness and damping coefficient matching the normal law:
// LSD k_t = ratio k_n, c_t = 2 zeta sqrt(k_t m*); Hertz-Mindlin k_t = 8 G* sqrt(R* delta),
// c_t = g sqrt(2/3) sqrt(k_t m*) (the EDEM form with the calibrated g).
template <class T>
PDSIM_HD void tangential_coefficients(NormalLaw law_kind, const PairLaw<T>& law, T delta,
                                      T m_eff, T r_eff, T* kt, T* ct) {
  if (law_kind == NormalLaw::kLsd) {
    *kt = law.kt_ratio * law.kn;
    *ct = T(2) * law.damping * std::sqrt(*kt * m_eff);
  } else {
    *kt = T(8) * law.g_star * std::sqrt(r_eff * delta);
    *ct = law.damping * T(0.816496580927726) * std::sqrt(*kt * m_eff);
  }
}

}  // namespace pdsim
