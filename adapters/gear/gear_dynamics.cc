#include "adapters/gear/gear_dynamics.h"

#include <algorithm>
#include <cmath>

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
// Bisection of a contact change stops when the bracket is this fraction of the sub-step: the
// state is then taken just past the change (its error is that fraction of one step's motion).
constexpr double kEventTolerance = 1e-13;
constexpr int kEventIterations = 60;

// Eigenvalues of a symmetric 3x3 matrix by cyclic Jacobi rotations (ascending).
std::array<double, 3> symmetric_eigenvalues(std::array<std::array<double, 3>, 3> a) {
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2])) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = 0.5 * std::atan2(2 * a[p][q], a[q][q] - a[p][p]);
        const double c = std::cos(theta), s = std::sin(theta);
        for (int k = 0; k < 3; ++k) {  // columns p, q
          const double kp = a[k][p], kq = a[k][q];
          a[k][p] = c * kp - s * kq;
          a[k][q] = s * kp + c * kq;
        }
        for (int k = 0; k < 3; ++k) {  // rows p, q
          const double pk = a[p][k], qk = a[q][k];
          a[p][k] = c * pk - s * qk;
          a[q][k] = s * pk + c * qk;
        }
      }
  }
  std::array<double, 3> e{a[0][0], a[1][1], a[2][2]};
  std::sort(e.begin(), e.end());
  return e;
}

}  // namespace

GearPairDynamics::GearPairDynamics(GearPairParameters p) : p_(std::move(p)) {}

double GearPairDynamics::equivalent_mass() const {
  return 1.0 / (p_.base_radius1 * p_.base_radius1 / p_.inertia1 +
                p_.base_radius2 * p_.base_radius2 / p_.inertia2);
}

GearPairDynamics::Vector GearPairDynamics::pack(const GearState& s) const {
  Vector y{};
  for (int i = 0; i < 4; ++i) y[i] = s.q[i], y[4 + i] = s.v[i];
  const GearEnergies& e = s.energy;
  y[8] = e.input, y[9] = e.output, y[10] = e.transmission_error;
  y[11] = e.mesh_damping, y[12] = e.bearing_damping, y[13] = e.particles;
  return y;
}

void GearPairDynamics::unpack(const Vector& y, GearState* s) const {
  for (int i = 0; i < 4; ++i) s->q[i] = y[i], s->v[i] = y[4 + i];
  GearEnergies& e = s->energy;
  e.input = y[8], e.output = y[9], e.transmission_error = y[10];
  e.mesh_damping = y[11], e.bearing_damping = y[12], e.particles = y[13];
}

MeshContact GearPairDynamics::classify(double delta) const {
  if (p_.backlash <= 0 || delta > 0) return MeshContact::kDrive;
  return delta < -p_.backlash ? MeshContact::kBack : MeshContact::kApart;
}

double GearPairDynamics::contact_stretch(double delta, MeshContact c) const {
  if (p_.backlash <= 0) return delta;
  switch (c) {
    case MeshContact::kDrive:
      return delta;
    case MeshContact::kBack:
      return delta + p_.backlash;
    case MeshContact::kApart:
      break;
  }
  return 0;
}

double GearPairDynamics::dte(double t, const Vector& y) const {
  return p_.base_radius1 * y[0] - p_.base_radius2 * y[1] + y[2] - y[3] -
         p_.transmission_error.value(t);
}

void GearPairDynamics::derivative(double t, const Vector& y, double k, MeshContact c,
                                  const GearLoads& l, Vector* dy) const {
  const double e_rate = p_.transmission_error.rate(t);
  const double delta = dte(t, y);
  const double rate = p_.base_radius1 * y[4] - p_.base_radius2 * y[5] + y[6] - y[7] - e_rate;
  const bool touching = c != MeshContact::kApart;
  const double force = touching ? k * contact_stretch(delta, c) + p_.mesh_damping * rate : 0.0;
  const double torque_in =
      p_.torque_in + p_.ripple.amplitude * std::sin(p_.ripple.omega * t + p_.ripple.phase);
  const double spin1 = p_.omega1 + y[4], spin2 = p_.omega2 + y[5];
  Vector& d = *dy;
  for (int i = 0; i < 4; ++i) d[i] = y[4 + i];
  d[4] = (torque_in - p_.base_radius1 * force + l.moment1) / p_.inertia1;
  d[5] = (-p_.torque_out + p_.base_radius2 * force + l.moment2) / p_.inertia2;
  d[6] = (-force - p_.bearing_k1 * y[2] - p_.bearing_c1 * y[6] + l.force1) / p_.mass1;
  d[7] = (force - p_.bearing_k2 * y[3] - p_.bearing_c2 * y[7] + l.force2) / p_.mass2;
  d[8] = torque_in * spin1;
  d[9] = p_.torque_out * spin2;
  d[10] = -force * e_rate;
  d[11] = touching ? p_.mesh_damping * rate * rate : 0.0;
  d[12] = p_.bearing_c1 * y[6] * y[6] + p_.bearing_c2 * y[7] * y[7];
  d[13] = l.moment1 * spin1 + l.moment2 * spin2 + l.force1 * y[6] + l.force2 * y[7];
}

GearPairDynamics::Vector GearPairDynamics::rk4(double t, const Vector& y, double h, double k,
                                               MeshContact c, const GearLoads& l) const {
  Vector k1, k2, k3, k4, tmp;
  derivative(t, y, k, c, l, &k1);
  for (size_t i = 0; i < y.size(); ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
  derivative(t + 0.5 * h, tmp, k, c, l, &k2);
  for (size_t i = 0; i < y.size(); ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
  derivative(t + 0.5 * h, tmp, k, c, l, &k3);
  for (size_t i = 0; i < y.size(); ++i) tmp[i] = y[i] + h * k3[i];
  derivative(t + h, tmp, k, c, l, &k4);
  Vector out;
  for (size_t i = 0; i < y.size(); ++i)
    out[i] = y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  return out;
}

double GearPairDynamics::substep(GearState* s, double h, const GearLoads& l) const {
  const Vector y0 = pack(*s);
  const double k = p_.stiffness.stiffness(s->segment);
  Vector y1 = rk4(s->t, y0, h, k, s->contact, l);
  double taken = h;
  MeshContact after = classify(dte(s->t + h, y1));
  if (after != s->contact) {
    // The force law changes where delta crosses 0 (or -backlash): end the step there, so that
    // every step integrates one smooth law and keeps the scheme's order.
    double lo = 0, hi = h;
    for (int i = 0; i < kEventIterations && hi - lo > kEventTolerance * h; ++i) {
      const double mid = 0.5 * (lo + hi);
      const Vector ym = rk4(s->t, y0, mid, k, s->contact, l);
      (classify(dte(s->t + mid, ym)) == s->contact ? lo : hi) = mid;
    }
    taken = hi;
    y1 = rk4(s->t, y0, hi, k, s->contact, l);
    after = classify(dte(s->t + hi, y1));
    ++s->contact_changes;
  }
  unpack(y1, s);
  s->t += taken;
  s->contact = after;
  return taken;
}

void GearPairDynamics::advance(GearState* s, double dt, const GearLoads& l) const {
  const double t_end = s->t + dt;
  for (;;) {
    const double jump = p_.stiffness.segment_start(s->segment + 1);
    const bool jumps = jump <= t_end;
    const double stop = jumps ? jump : t_end;
    while (s->t < stop) {
      // Equal sub-steps to the next stop; a contact change shortens one and the rest follow.
      const double span = stop - s->t;
      const double n = std::max(1.0, std::ceil(span / p_.max_step - 1e-9));
      const double h = span / n;
      const double taken = substep(s, h, l);
      if (taken == h && n == 1) s->t = stop;  // land on the stop exactly
    }
    s->t = stop;
    if (!jumps) break;
    // The stiffness changes under a stretched spring: that work enters the spring's energy.
    const double stretch = contact_stretch(dte(s->t, pack(*s)), s->contact);
    const double k_old = p_.stiffness.stiffness(s->segment),
                 k_new = p_.stiffness.stiffness(s->segment + 1);
    s->energy.stiffness_change += 0.5 * (k_new - k_old) * stretch * stretch;
    ++s->segment;
    if (stop >= t_end) break;
  }
}

GearResponse GearPairDynamics::response(const GearState& s, const GearLoads& l) const {
  const Vector y = pack(s);
  Vector dy;
  derivative(s.t, y, p_.stiffness.stiffness(s.segment), s.contact, l, &dy);
  GearResponse r;
  r.dte = dte(s.t, y);
  r.dte_rate = p_.base_radius1 * y[4] - p_.base_radius2 * y[5] + y[6] - y[7] -
               p_.transmission_error.rate(s.t);
  const double k = p_.stiffness.stiffness(s.segment);
  r.mesh_force = s.contact == MeshContact::kApart
                     ? 0.0
                     : k * contact_stretch(r.dte, s.contact) + p_.mesh_damping * r.dte_rate;
  for (int i = 0; i < 4; ++i) r.acceleration[i] = dy[4 + i];
  return r;
}

double GearPairDynamics::strain_energy(const GearState& s) const {
  const double stretch = contact_stretch(dte(s.t, pack(s)), s.contact);
  return 0.5 * (p_.bearing_k1 * s.q[2] * s.q[2] + p_.bearing_k2 * s.q[3] * s.q[3] +
                p_.stiffness.stiffness(s.segment) * stretch * stretch);
}

double GearPairDynamics::stored_energy(const GearState& s) const {
  const double w1 = p_.omega1 + s.v[0], w2 = p_.omega2 + s.v[1];
  return 0.5 * (p_.inertia1 * w1 * w1 + p_.inertia2 * w2 * w2 + p_.mass1 * s.v[2] * s.v[2] +
                p_.mass2 * s.v[3] * s.v[3]) +
         strain_energy(s);
}

GearState GearPairDynamics::steady_start() const {
  GearState s;
  const double force = p_.torque_in / p_.base_radius1;
  s.q[2] = -force / p_.bearing_k1;
  s.q[3] = force / p_.bearing_k2;
  const double delta = force / p_.stiffness.mean();
  s.q[0] = (delta + p_.transmission_error.value(0) - s.q[2] + s.q[3]) / p_.base_radius1;
  s.segment = p_.stiffness.segment_at(0);
  s.contact = classify(delta);
  return s;
}

std::vector<double> GearPairDynamics::natural_frequencies(double k) const {
  // Coordinates x = r_b1 phi1 - r_b2 phi2 (mass m_e), y1, y2: delta = x + y1 - y2.
  const double m[3] = {equivalent_mass(), p_.mass1, p_.mass2};
  const double s[3] = {1, 1, -1};
  std::array<std::array<double, 3>, 3> a{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = k * s[i] * s[j] / std::sqrt(m[i] * m[j]);
  a[1][1] += p_.bearing_k1 / m[1];
  a[2][2] += p_.bearing_k2 / m[2];
  std::vector<double> w;
  for (double lambda : symmetric_eigenvalues(a)) w.push_back(std::sqrt(std::max(0.0, lambda)));
  return w;
}

double GearPairDynamics::shortest_period() const {
  return kTwoPi / natural_frequencies(p_.stiffness.largest()).back();
}

}  // namespace pdsim
