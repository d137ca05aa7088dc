// Tangential force laws: history-free regularised Coulomb (PMB) and Mindlin-type spring with
// history, damping and a Coulomb cap with spring truncation.
#pragma once

#include <cmath>

#include "dem/physics/vec3.h"

namespace pdsim {

template <class T>
struct TangentialResult {
  V3<T> force;          // N, on particle i
  T damping_loss = 0;   // J dissipated this step by viscous tangential damping
  T sliding_loss = 0;   // J dissipated this step by sliding at the Coulomb cap
  T spring_energy = 0;  // J stored in the tangential spring after the step
};

// F_t = -min(mu F_n, gamma_t |v_t|) v_t/|v_t|. Below the cap the law is a viscous regularisation
// of sticking, so its loss is booked as tangential damping.
template <class T>
PDSIM_HD TangentialResult<T> coulomb_tangential(const V3<T>& v_t, T fn, T mu, T gamma_t, T dt) {
  TangentialResult<T> r;
  const T speed = norm(v_t);
  if (speed <= T(0)) return r;
  const T viscous = gamma_t * speed;
  const T cap = mu * fn;
  const bool sliding = viscous > cap;
  const T magnitude = sliding ? cap : viscous;
  r.force = v_t * (-magnitude / speed);
  const T loss = magnitude * speed * dt;
  (sliding ? r.sliding_loss : r.damping_loss) = loss;
  return r;
}

// Rotate the stored spring into the current tangent plane, keeping its length (a contact that
// rolls around a particle carries its spring with it).
template <class T>
PDSIM_HD V3<T> rotate_into_tangent_plane(const V3<T>& xi, const V3<T>& n) {
  const T len2 = norm2(xi);
  if (len2 <= T(0)) return xi;
  V3<T> projected = xi - n * dot(xi, n);
  const T plen2 = norm2(projected);
  if (plen2 <= T(0)) return V3<T>{};
  return projected * std::sqrt(len2 / plen2);
}

// xi: spring elongation (m), updated in place by `slip`, the tangential displacement of the
// contact points over the step (the drift velocity times dt: the spring then follows the
// positions, and its work matches its energy to second order); v_t, the end-of-step tangential
// velocity, drives the damping. kt, ct from tangential_coefficients.
template <class T>
PDSIM_HD TangentialResult<T> mindlin_tangential(V3<T>* xi, const V3<T>& n, const V3<T>& v_t,
                                                const V3<T>& slip, T fn, T mu, T kt, T ct, T dt) {
  TangentialResult<T> r;
  V3<T> spring = rotate_into_tangent_plane(*xi, n);
  const T energy_before = T(0.5) * kt * norm2(spring);
  spring += slip;
  const V3<T> damping_force = v_t * (-ct);
  V3<T> f = spring * (-kt) + damping_force;
  const T cap = mu * fn;
  const T f_mag = norm(f);
  if (f_mag > cap) {
    // Truncate: the spring keeps what the capped force allows beside the damping force.
    f = f_mag > T(0) ? f * (cap / f_mag) : f;
    spring = kt > T(0) ? (f - damping_force) * (T(-1) / kt) : V3<T>{};
    // When the damping force alone exceeds the cap, that rule leaves a spring pushing along the
    // slip (~c_t v/k_t, unbounded as the overlap -> 0); a later step would turn it into a
    // friction force along the slip. A spring never pushes against the capped force: drop it.
    if (dot(spring, f) > T(0)) spring = V3<T>{};
    // Nor does the spring hold more than the cap (with f = 0, e.g. under the no-tension clamp,
    // the rule above leaves c_t v/k_t; its energy was booked as a negative sliding loss and then
    // vanished unbooked when the contact ended).
    if (kt * norm(spring) > cap) spring = spring * (cap / (kt * norm(spring)));
    r.spring_energy = T(0.5) * kt * norm2(spring);
    r.sliding_loss = -dot(f, v_t) * dt - (r.spring_energy - energy_before);
  } else {
    r.spring_energy = T(0.5) * kt * norm2(spring);
    r.damping_loss = ct * norm2(v_t) * dt;
  }
  *xi = spring;
  r.force = f;
  return r;
}

}  // namespace pdsim
