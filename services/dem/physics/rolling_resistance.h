// Rolling resistance, constant directional torque (Ai et al. 2011, model A), regularised below
// its cap like the history-free Coulomb law so that it cannot reverse a slow spin in one step.
#pragma once

#include <cmath>

#include "dem/physics/vec3.h"

namespace pdsim {

template <class T>
struct RollingResult {
  V3<T> torque;  // N m, on particle i
  T loss = 0;    // J dissipated this step
};

// w_rel: spin of i relative to j (rad/s); only its rolling part (normal to n) is resisted.
template <class T>
PDSIM_HD RollingResult<T> rolling_torque(const V3<T>& w_rel, const V3<T>& n, T fn, T mu_roll,
                                         T r_eff, T gamma_r, T dt) {
  RollingResult<T> r;
  const V3<T> w_roll = w_rel - n * dot(w_rel, n);
  const T rate = norm(w_roll);
  if (rate <= T(0)) return r;
  const T cap = mu_roll * r_eff * fn;
  const T viscous = gamma_r * rate;
  const T magnitude = viscous < cap ? viscous : cap;
  r.torque = w_roll * (-magnitude / rate);
  r.loss = magnitude * rate * dt;
  return r;
}

}  // namespace pdsim
