// The four-degree-of-freedom spur-gear pair as equations of motion and their integrator:
//   I1 phi1'' = T_in(t) - r_b1 F + M1          m1 y1'' = -F - k_b1 y1 - c_b1 y1' + F1
//   I2 phi2'' = -T_out  + r_b2 F + M2          m2 y2'' =  F - k_b2 y2 - c_b2 y2' + F2
// with theta_i = Omega_i t + phi_i (phi: the deviation from the steady rotation, small numbers),
// delta = r_b1 phi1 - r_b2 phi2 + y1 - y2 - e(t) (r_b1 Omega_1 = r_b2 Omega_2) and the mesh force
// F = k(t) delta + c_m delta' (the teeth in contact; 0 while apart when there is backlash).
// M_i, F_i: the particles' moment about gear i's axis in its sense of rotation and their force
// along the line of action, constant over an exchange.
//
// Integrator: classical Runge-Kutta (4th order) in sub-steps of at most max_step, ending exactly
// on every jump of the stiffness wave (a jump inside a step would make it first order) and on
// every change of contact, which is located by bisection on the step length. The energies are
// integrated with the state (same order); each stiffness jump books the work 1/2 delta^2 dk it
// does on the mesh spring. docs/gear.md says why this scheme.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "adapters/gear/mesh_excitation.h"

namespace pdsim {

struct GearPairParameters {
  double inertia1 = 0, inertia2 = 0;          // kg m^2
  double mass1 = 0, mass2 = 0;                // kg
  double base_radius1 = 0, base_radius2 = 0;  // m
  double bearing_k1 = 0, bearing_k2 = 0;      // N/m
  double bearing_c1 = 0, bearing_c2 = 0;      // N s/m
  double mesh_damping = 0;                    // N s/m
  double backlash = 0;                        // m; 0: the linear mesh (never apart)
  double omega1 = 0, omega2 = 0;              // rad/s, the steady speeds
  double torque_in = 0, torque_out = 0;       // N m
  SineTerm ripple;                            // on the input torque
  MeshStiffnessWave stiffness;
  SineSum transmission_error;  // e(t), m
  double max_step = 0;         // s, integrator sub-step limit
};

// The particles' loads over one exchange (see above).
struct GearLoads {
  double moment1 = 0, moment2 = 0;  // N m
  double force1 = 0, force2 = 0;    // N
};

enum class MeshContact : int { kDrive = 0, kApart = 1, kBack = 2 };

// Cumulative energies since the start, J. The balance the integrator keeps:
// stored - stored(0) = input - output + transmission_error + stiffness_change
//                      - mesh_damping - bearing_damping + particles.
struct GearEnergies {
  double input = 0;               // work of the input torque on the pinion
  double output = 0;              // work the resisting torque takes from the gear
  double transmission_error = 0;  // work of the prescribed e(t): -integral F e' dt
  double stiffness_change = 0;    // 1/2 delta^2 dk at the stiffness jumps
  double mesh_damping = 0;
  double bearing_damping = 0;
  double particles = 0;  // work of the particles' wrench
};

struct GearState {
  double t = 0;
  std::array<double, 4> q{};  // phi1, phi2 (rad), y1, y2 (m)
  std::array<double, 4> v{};  // their rates
  int64_t segment = 0;        // of the stiffness wave
  MeshContact contact = MeshContact::kDrive;
  GearEnergies energy;
  uint64_t contact_changes = 0;  // located events so far
};

// Quantities of a state that the outputs and the kinematics use.
struct GearResponse {
  double dte = 0, dte_rate = 0;  // delta, delta'
  double mesh_force = 0;         // N
  std::array<double, 4> acceleration{};
};

class GearPairDynamics {
 public:
  explicit GearPairDynamics(GearPairParameters p);

  void advance(GearState* s, double dt, const GearLoads& loads) const;
  GearResponse response(const GearState& s, const GearLoads& loads) const;
  // Kinetic + bearing strain + mesh strain energy now (the kinetic energy of the whole rotation).
  double stored_energy(const GearState& s) const;
  double strain_energy(const GearState& s) const;  // mesh and bearings only
  // Static equilibrium under the steady torques with the mean mesh stiffness, at t = 0.
  GearState steady_start() const;
  // Undamped natural frequencies (rad/s, ascending) of the three vibrating modes with mesh
  // stiffness k (the fourth, the rigid rotation, is 0).
  std::vector<double> natural_frequencies(double k) const;
  double shortest_period() const;  // s, at the largest stiffness
  const GearPairParameters& parameters() const { return p_; }
  double equivalent_mass() const;  // m_e = 1/(r_b1^2/I1 + r_b2^2/I2), kg

 private:
  using Vector = std::array<double, 14>;  // q, v, then the six integrated energies
  Vector pack(const GearState& s) const;
  void unpack(const Vector& y, GearState* s) const;
  MeshContact classify(double delta) const;
  double contact_stretch(double delta, MeshContact c) const;  // the spring's compression
  void derivative(double t, const Vector& y, double k, MeshContact c, const GearLoads& l,
                  Vector* dy) const;
  Vector rk4(double t, const Vector& y, double h, double k, MeshContact c,
             const GearLoads& l) const;
  double dte(double t, const Vector& y) const;
  // One sub-step of at most h from s, cut short at a change of contact; returns the time taken.
  double substep(GearState* s, double h, const GearLoads& l) const;

  GearPairParameters p_;
};

}  // namespace pdsim
