// One contact, evaluated from particle i's side: normal, tangential and rolling laws combined,
// with the energy this step dissipated by each mechanism. Particle-particle and particle-wall
// contacts both come here (a wall is a partner with no velocity, spin or lever arm).
#pragma once

#include "dem/physics/normal_contact.h"
#include "dem/physics/rolling_resistance.h"
#include "dem/physics/tangential_contact.h"

namespace pdsim {

template <class T>
struct ContactGeometry {
  V3<T> n;       // unit normal, from the partner towards i
  T delta = 0;   // m, overlap (> 0)
  T arm_i = 0;   // m, centre of i to the contact point
  T arm_j = 0;   // m, centre of j to the contact point (0 for a wall)
  T r_eff = 0;   // m, R*
  T m_eff = 0;   // kg, m*
};

template <class T>
struct ContactMotion {
  V3<T> v_rel;   // m/s, velocity of i's centre minus j's (body frame), predicted end of step
  V3<T> w_i;     // rad/s, spins relative to the body frame, predicted end of step
  V3<T> w_j;
  V3<T> v_drift; // the same over the step just taken (x_new - x_old = v_drift dt): MINDLIN's
  V3<T> w_i_drift, w_j_drift;  // spring follows these
};

template <class T>
struct ContactResult {
  V3<T> force;    // N, on i
  V3<T> torque;   // N m, on i about its centre
  V3<T> torque_j; // N m, on the partner about its centre (its force is -force)
  T fn = 0;       // N, normal force magnitude
  T elastic = 0;  // J, stored (normal + tangential)
  T spring = 0;   // J, stored in the tangential spring
  T loss_normal = 0, loss_tangential = 0, loss_sliding = 0, loss_rolling = 0;  // J this step
  T loss_stiffness = 0;  // J, signed: Hertz-Mindlin spring energy change from k_t(delta)
  // N, on i: the normal force beyond the elastic one (the damping, and the no-tension clamp's
  // cut); normal_damping_settlement completes its loss once the step's accelerations are known.
  V3<T> damping_force;
};

// What the solver asks of a tangential law, one specialisation per entry of
// PDSIM_TANGENTIAL_LAWS (physics/law_list.h), CPU and CUDA. force: the tangential force of the
// contact at tangential velocity v_t under the normal force fn (history: its spring, null where
// kHistory is false; *loss_stiffness: the stored energy's change with no work done, J);
// kHistory: the law keeps a spring per contact (core/scene_setup.cc sizes the buffers).
template <>
struct TangentialLawOps<TangentialLaw::kCoulomb> {
  static constexpr bool kHistory = false;
  template <class T>
  static PDSIM_HD TangentialResult<T> force(NormalLaw, const PairLaw<T>& law,
                                            const ContactGeometry<T>& g, const ContactMotion<T>&,
                                            const V3<T>& v_t, T fn, T, V3<T>*, T dt, T*) {
    const T gamma_t = law.coulomb_viscosity > T(0) ? law.coulomb_viscosity
                                                   : law.relax_rate * T(2.0 / 7.0) * g.m_eff;
    return coulomb_tangential(v_t, fn, law.mu, gamma_t, dt);
  }
};

template <>
struct TangentialLawOps<TangentialLaw::kMindlin> {
  static constexpr bool kHistory = true;
  template <class T>
  static PDSIM_HD TangentialResult<T> force(NormalLaw normal, const PairLaw<T>& law,
                                            const ContactGeometry<T>& g, const ContactMotion<T>& m,
                                            const V3<T>& v_t, T fn, T delta_dot, V3<T>* history,
                                            T dt, T* loss_stiffness) {
    T kt = 0, ct = 0;
    tangential_coefficients(normal, law, g.delta, g.m_eff, g.r_eff, &kt, &ct);
    const T xi2_before = history ? norm2(*history) : T(0);
    const V3<T> drift = m.v_drift - cross(m.w_i_drift * g.arm_i + m.w_j_drift * g.arm_j, g.n);
    // A contact younger than one step has slipped only for its age (delta / delta'), not dt.
    const bool young = dt > T(0) && delta_dot > T(0) && g.delta < delta_dot * dt;
    const T slip_time = young ? g.delta / delta_dot : dt;
    const V3<T> slip = (drift - g.n * dot(drift, g.n)) * slip_time;
    const TangentialResult<T> tr =
        mindlin_tangential(history, g.n, v_t, slip, fn, law.mu, kt, ct, dt);
    // k_t ~ sqrt(delta): the stored 1/2 k_t xi^2 changes at 1/4 k_t xi^2 delta'/delta with no
    // work done; book it (signed, xi^2 at mid-step) or the ledger cannot balance.
    if (spring_follows_overlap(normal) && history)
      *loss_stiffness =
          -T(0.125) * kt * (xi2_before + norm2(*history)) * delta_dot / g.delta * dt;
    return tr;
  }
};

// What the solver asks of a rolling law, one specialisation per entry of PDSIM_ROLLING_LAWS:
// kResists, whether it puts a torque on a contact at all; torque, that torque (on i) and its
// loss, for a pair with rolling friction (fn: the normal force).
template <>
struct RollingLawOps<RollingLaw::kNone> {
  static constexpr bool kResists = false;
  template <class T>
  static PDSIM_HD RollingResult<T> torque(const PairLaw<T>&, const ContactGeometry<T>&,
                                          const ContactMotion<T>&, T, T) {
    return {};
  }
};

template <>
struct RollingLawOps<RollingLaw::kConstantTorque> {
  static constexpr bool kResists = true;
  template <class T>
  static PDSIM_HD RollingResult<T> torque(const PairLaw<T>& law, const ContactGeometry<T>& g,
                                          const ContactMotion<T>& m, T fn, T dt) {
    const T gamma_r = law.relax_rate * T(0.4) * g.m_eff * g.r_eff * g.r_eff;
    return rolling_torque(m.w_i - m.w_j, g.n, fn, law.mu_roll, g.r_eff, gamma_r, dt);
  }
};

// Whether the rolling law puts a torque on a contact. Comparisons, not on_rolling_law's lambda
// (see normal_force).
PDSIM_HD bool resists_rolling(RollingLaw law_kind) {
#define PDSIM_RESISTS(e, value, NAME) \
  (law_kind == RollingLaw::e && RollingLawOps<RollingLaw::e>::kResists) ||
  return PDSIM_ROLLING_LAWS(PDSIM_RESISTS) false;
#undef PDSIM_RESISTS
}

template <class T>
PDSIM_HD ContactResult<T> evaluate_contact(const ContactConfig& cfg, const PairLaw<T>& law,
                                           const ContactGeometry<T>& g, const ContactMotion<T>& m,
                                           V3<T>* history, T dt) {
  ContactResult<T> out;
  const V3<T> v_contact = m.v_rel - cross(m.w_i * g.arm_i + m.w_j * g.arm_j, g.n);
  const T v_n = dot(v_contact, g.n);
  const T delta_dot = -v_n;
  const NormalResult<T> nr =
      normal_force(cfg.normal, law, g.delta, delta_dot, g.m_eff, g.r_eff, dt);
  out.fn = nr.force;
  out.force = g.n * nr.force;
  out.elastic = nr.energy;
  // Damping power is (F - F_elastic) * delta_dot; a clamped force loses the elastic part too.
  out.loss_normal = (nr.elastic - nr.force) * v_n * dt;
  out.damping_force = g.n * (nr.force - nr.elastic);

  if (law.mu <= T(0)) return out;
  const V3<T> v_t = v_contact - g.n * v_n;
  TangentialResult<T> tr;
  switch (cfg.tangential) {  // a case per registered law, as normal_force's
#define PDSIM_CASE(e, value, NAME)                                                            \
  case TangentialLaw::e:                                                                      \
    tr = TangentialLawOps<TangentialLaw::e>::force(cfg.normal, law, g, m, v_t, nr.force,      \
                                                   delta_dot, history, dt, &out.loss_stiffness); \
    break;
    PDSIM_TANGENTIAL_LAWS(PDSIM_CASE)
#undef PDSIM_CASE
    default: PDSIM_NO_OTHER_LAW();
  }
  out.force += tr.force;
  const V3<T> n_cross_ft = cross(g.n, tr.force);
  out.torque = n_cross_ft * (-g.arm_i);
  out.torque_j = n_cross_ft * (-g.arm_j);
  out.elastic += tr.spring_energy;
  out.spring = tr.spring_energy;
  out.loss_tangential = tr.damping_loss;
  out.loss_sliding = tr.sliding_loss;

  if (!resists_rolling(cfg.rolling) || law.mu_roll <= T(0)) return out;
  RollingResult<T> rr;
  switch (cfg.rolling) {
#define PDSIM_CASE(e, value, NAME)                                               \
  case RollingLaw::e:                                                            \
    rr = RollingLawOps<RollingLaw::e>::torque(law, g, m, nr.force, dt); \
    break;
    PDSIM_ROLLING_LAWS(PDSIM_CASE)
#undef PDSIM_CASE
    default: PDSIM_NO_OTHER_LAW();
  }
  out.torque += rr.torque;
  out.torque_j -= rr.torque;
  out.loss_rolling = rr.loss;
  return out;
}

// Whether the tangential law keeps a spring per contact (comparisons, as resists_rolling).
PDSIM_HD bool keeps_history(TangentialLaw law_kind) {
#define PDSIM_KEEPS(e, value, NAME) \
  (law_kind == TangentialLaw::e && TangentialLawOps<TangentialLaw::e>::kHistory) ||
  return PDSIM_TANGENTIAL_LAWS(PDSIM_KEEPS) false;
#undef PDSIM_KEEPS
}

// The rest of a step's normal damping loss, per grain. Velocity Verlet hands a grain the step's
// force f as kinetic energy f . v_end dt exactly (the half-kicks on either side of the force
// evaluation average to v_end, the velocity after the closing one), but a contact evaluates its
// damping, and books its loss, at the predicted velocity v_pred = v_half + a_old dt/2, before
// the step's acceleration a is known; v_end = v_half + a dt/2. Booked at v_pred alone, a
// strongly damped contact (low restitution: its force changes most from step to step)
// over-counted its loss by 1-4% at 64 steps per contact. `damping` is the sum of the grain's
// contacts' damping_force (a pair's counted on both grains, with opposite signs), so the
// settlements of a scene complete every contact's loss to the work its damping force did in the
// update: the normal damping then balances the kinetic energy to round-off at any step.
template <class T>
PDSIM_HD T normal_damping_settlement(const V3<T>& damping, const V3<T>& a, const V3<T>& v_half,
                                     const V3<T>& v_pred, T dt) {
  const V3<T> v_end_minus_pred = a * (T(0.5) * dt) - (v_pred - v_half);
  return -dot(damping, v_end_minus_pred) * dt;
}

}  // namespace pdsim
