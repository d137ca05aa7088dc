// The gear pair's equations and integrator without particles, against closed forms: the linear
// model's natural frequencies (the cubic of its three vibrating modes), its forced response to
// a transmission-error harmonic (the complex FRF), the observed order of the integrator with a
// time-varying stiffness and with backlash, and the energy bookkeeping of a spring whose
// stiffness jumps.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>

#include "adapters/gear/gear_dynamics.h"
#include "gear_fixture.h"

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Complex = std::complex<double>;

// det(K - lambda M) of the relative coordinates (x = r1 phi1 - r2 phi2, y1, y2), expanded by hand:
// with u = k - lambda m_e, p = k + k_b1 - lambda m1, q = k + k_b2 - lambda m2 it is
// u p q - k^2 (u + p + q) + 2 k^3. Its roots by the trigonometric solution of the cubic.
std::array<double, 3> closed_form_eigenvalues(const GearPairParameters& p, double k) {
  const double me = 1 / (p.base_radius1 * p.base_radius1 / p.inertia1 +
                         p.base_radius2 * p.base_radius2 / p.inertia2);
  const double A = k, B = k + p.bearing_k1, C = k + p.bearing_k2, m1 = p.mass1, m2 = p.mass2;
  // c3 l^3 + c2 l^2 + c1 l + c0 = 0
  const double c3 = -me * m1 * m2;
  const double c2 = me * m1 * C + me * m2 * B + m1 * m2 * A;
  const double c1 = -(me * B * C + m1 * A * C + m2 * A * B) + k * k * (me + m1 + m2);
  const double c0 = A * B * C - k * k * (A + B + C) + 2 * k * k * k;
  const double a = c2 / c3, b = c1 / c3, c = c0 / c3;  // l^3 + a l^2 + b l + c
  const double Q = (a * a - 3 * b) / 9, R = (2 * a * a * a - 9 * a * b + 27 * c) / 54;
  const double theta = std::acos(R / std::sqrt(Q * Q * Q));
  std::array<double, 3> l;
  for (int i = 0; i < 3; ++i)
    l[i] = -2 * std::sqrt(Q) * std::cos((theta + 2 * kPi * i) / 3) - a / 3;
  std::sort(l.begin(), l.end());
  return l;
}

// A mode shape of the relative coordinates: the null vector of K - lambda M (cross product of
// two of its rows), mapped to (phi1, phi2, y1, y2) without any rigid rotation
// (I1 phi1 / r1 + I2 phi2 / r2 = 0).
std::array<double, 4> mode_shape(const GearPairParameters& p, double k, double lambda) {
  const double me = 1 / (p.base_radius1 * p.base_radius1 / p.inertia1 +
                         p.base_radius2 * p.base_radius2 / p.inertia2);
  const double row0[3] = {k - lambda * me, k, -k};
  const double row1[3] = {k, k + p.bearing_k1 - lambda * p.mass1, -k};
  const double v[3] = {row0[1] * row1[2] - row0[2] * row1[1], row0[2] * row1[0] - row0[0] * row1[2],
                       row0[0] * row1[1] - row0[1] * row1[0]};
  const double r1 = p.base_radius1, r2 = p.base_radius2;
  const double phi1 = v[0] / (r1 + r2 * r2 * p.inertia1 / (p.inertia2 * r1));
  const double phi2 = -p.inertia1 * r2 * phi1 / (p.inertia2 * r1);
  const double scale = 1e-6 / std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])});
  return {phi1 * scale, phi2 * scale, v[1] * scale, v[2] * scale};
}

GearPairParameters undamped_constant(double steps_per_period) {
  GearPairParameters p = test::steel_pair(0, 0);
  p.omega1 = p.omega2 = 0;
  p.max_step = GearPairDynamics(p).shortest_period() / steps_per_period;
  return p;
}

// The three vibrating modes of the linear pair (constant mesh stiffness) against the closed
// form: the model's eigenvalues to 1e-10, and its integrated free vibration started in each
// mode shape, which must come back to its start after one period 2 pi / omega (to 1e-6 of the
// amplitude at 80 steps per shortest period: RK4's phase error there is ~(h omega)^4 / 120).
TEST(GearDynamics, NaturalFrequenciesAreTheClosedFormEigenvalues) {
  const GearPairParameters p = undamped_constant(80);
  const GearPairDynamics d(p);
  const std::array<double, 3> lambda = closed_form_eigenvalues(p, 3e8);
  const std::vector<double> w = d.natural_frequencies(3e8);
  ASSERT_EQ(w.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const double expect = std::sqrt(lambda[i]);
    std::printf("mode %d: closed form %.6f Hz, model %.6f Hz\n", i, expect / (2 * kPi),
                w[i] / (2 * kPi));
    EXPECT_NEAR(w[i], expect, 1e-10 * expect);
    GearState s;
    const std::array<double, 4> shape = mode_shape(p, 3e8, lambda[i]);
    for (int j = 0; j < 4; ++j) s.q[j] = shape[j];
    GearState end = s;
    d.advance(&end, 2 * kPi / expect, {});
    double worst = 0, size = 0;
    for (int j = 0; j < 4; ++j) {
      worst = std::max(worst, std::fabs(end.q[j] - s.q[j]));
      size = std::max(size, std::fabs(s.q[j]));
    }
    std::printf("   after one period: largest change %.3g of %.3g\n", worst, size);
    EXPECT_LT(worst, 1e-6 * size) << "mode " << i;
  }
}

// The complex FRF of the DTE under e(t) = E sin(w t): (-w^2 M + i w C_b + (k + i w c) s s^T + K_b)
// Q = (k + i w c) E s, delta = s.Q - E, s = (1, 1, -1), solved by Cramer's rule.
double dte_frf(const GearPairParameters& p, double k, double w) {
  const double me = 1 / (p.base_radius1 * p.base_radius1 / p.inertia1 +
                         p.base_radius2 * p.base_radius2 / p.inertia2);
  const Complex z(k, w * p.mesh_damping);
  const double m[3] = {me, p.mass1, p.mass2}, s[3] = {1, 1, -1};
  const Complex kb[3] = {0, Complex(p.bearing_k1, w * p.bearing_c1),
                         Complex(p.bearing_k2, w * p.bearing_c2)};
  Complex a[3][3], rhs[3];
  for (int i = 0; i < 3; ++i) {
    rhs[i] = z * s[i];
    for (int j = 0; j < 3; ++j)
      a[i][j] = z * s[i] * s[j] + (i == j ? kb[i] - w * w * m[i] : Complex(0));
  }
  const auto det = [](Complex x[3][3]) {
    return x[0][0] * (x[1][1] * x[2][2] - x[1][2] * x[2][1]) -
           x[0][1] * (x[1][0] * x[2][2] - x[1][2] * x[2][0]) +
           x[0][2] * (x[1][0] * x[2][1] - x[1][1] * x[2][0]);
  };
  const Complex d = det(a);
  Complex q[3];
  for (int c = 0; c < 3; ++c) {
    Complex t[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t[i][j] = j == c ? rhs[i] : a[i][j];
    q[c] = det(t) / d;
  }
  return std::abs(q[0] + q[1] - q[2] - Complex(1));
}

// The steady DTE amplitude under one STE harmonic, integrated from rest for 40 decay times of
// the slowest mode and fitted over the last 20 periods, against dte_frf at frequencies below,
// near and above the mesh mode. Tolerance 1e-4 relative: RK4 at 80 steps per shortest period
// errs by ~1e-7, the leftover transient by e^-40.
TEST(GearDynamics, ForcedResponseToATransmissionErrorHarmonicIsTheFrf) {
  GearPairParameters p = test::steel_pair(0.1, 0.1);
  p.omega1 = p.omega2 = 0;
  p.max_step = GearPairDynamics(p).shortest_period() / 80;
  const std::vector<double> modes = GearPairDynamics(p).natural_frequencies(3e8);
  const double E = 1e-6;
  for (double f : {900.0, modes[1] / (2 * kPi), 6000.0}) {
    GearPairParameters q = p;
    q.transmission_error.terms = {{E, 2 * kPi * f, 0}};
    const GearPairDynamics d(q);
    GearState s;
    const double settle = 40 / (0.1 * modes[0]);
    const double period = 1 / f, h = period / 64;
    d.advance(&s, std::ceil(settle / period) * period, {});
    double sin_sum = 0, cos_sum = 0;
    const int n = 20 * 64;
    for (int i = 0; i < n; ++i) {
      d.advance(&s, h, {});
      const double delta = d.response(s, {}).dte;
      sin_sum += delta * std::sin(2 * kPi * f * s.t);
      cos_sum += delta * std::cos(2 * kPi * f * s.t);
    }
    const double got = 2 * std::hypot(sin_sum, cos_sum) / n / E,
                 expect = dte_frf(q, 3e8, 2 * kPi * f);
    std::printf("f %.1f Hz: |DTE/E| integrated %.7f, FRF %.7f\n", f, got, expect);
    EXPECT_NEAR(got, expect, 1e-4 * expect);
  }
}

// Error of the state after `span` at `steps` per shortest period against a reference at 640.
double state_error(const GearPairParameters& base, int steps, double span, const GearState& start) {
  const auto run = [&](int n) {
    GearPairParameters p = base;
    p.max_step = GearPairDynamics(p).shortest_period() / n;
    GearState s = start;
    GearPairDynamics(p).advance(&s, span, {});
    return s;
  };
  const GearState a = run(steps), ref = run(640);
  double e = 0;
  for (int j = 0; j < 4; ++j) e = std::max(e, std::fabs(a.q[j] - ref.q[j]));
  return e;
}

void expect_fourth_order(const GearPairParameters& p, double span, const GearState& start,
                         const char* what) {
  double previous = 0;
  for (int steps : {5, 10, 20, 40}) {
    const double e = state_error(p, steps, span, start);
    if (previous > 0) {
      const double order = std::log2(previous / e);
      std::printf("%s: %d steps per period: error %.3g, observed order %.2f\n", what, steps, e,
                  order);
      EXPECT_GT(order, 3.6) << steps << " steps";
    }
    previous = e;
  }
}

// The rectangular stiffness wave (contact ratio 1.6, k_double / k_single 1.5), a two-harmonic
// STE and the load torque, over 10 mesh periods: RK4 stays fourth order because every jump of
// the stiffness is a step boundary (a jump inside a step would make it first order).
TEST(GearDynamics, TimeVaryingStiffnessConvergesAtFourthOrder) {
  GearPairParameters p = test::steel_pair();
  p.stiffness = MeshStiffnessWave(3e8, 1.6, 1.5, 1.5e-3, false);
  p.transmission_error.terms = {{5e-6, 2 * kPi / 1.5e-3, 0}, {1e-6, 4 * kPi / 1.5e-3, 0.5}};
  p.torque_in = p.torque_out = 100;
  const GearState start = GearPairDynamics(p).steady_start();
  expect_fourth_order(p, 10 * 1.5e-3, start, "time-varying stiffness");
}

// A free, undamped pair whose mesh stiffness jumps: the stored energy changes only by the work
// the jumps do on the stretched spring, 1/2 delta^2 (k_new - k_old), which the model books.
// Over 50 mesh periods the jumps move about 4 times the stored energy in and out; the balance
// must close to 1e-5 of the stored energy, the bound of RK4's own energy error here (about
// (h w)^6 / 144 per step, 160 steps per shortest period, 48000 steps). The mesh period avoids
// the parametric resonances (2 f_n / n) that would make an undamped pair grow.
TEST(GearDynamics, StiffnessJumpsDoWorkThatTheBalanceBooks) {
  GearPairParameters p = undamped_constant(160);
  p.stiffness = MeshStiffnessWave(3e8, 1.6, 1.5, 1.37e-3, false);
  const GearPairDynamics d(p);
  GearState s;
  s.q[0] = 1e-4;  // phi1: delta = r_b1 1e-4 = 5.6 um
  const double e0 = d.stored_energy(s);
  double moved = 0, worst = 0;
  for (int i = 0; i < 50; ++i) {
    const double before = s.energy.stiffness_change;
    d.advance(&s, 1.37e-3, {});
    moved += std::fabs(s.energy.stiffness_change - before);
    worst = std::max(worst, std::fabs(d.stored_energy(s) - e0 - s.energy.stiffness_change));
  }
  std::printf(
      "stored %.6g J at the start, %.6g J at the end; the jumps moved %.6g J (net %.3g J); largest "
      "residual %.3g J\n",
      e0, d.stored_energy(s), moved, s.energy.stiffness_change, worst);
  EXPECT_GT(moved, 2 * e0);
  EXPECT_LT(worst, 1e-5 * e0);
}

// Backlash: a free, undamped pair swings through contact loss and back-side contact; each
// change of contact is located (the step ends there), so the integrator stays fourth order and
// the energy constant: within 1e-6 over 50 periods at 160 steps per shortest period (RK4's own
// error, as above; an unlocated change costs ~h/T of the energy each time).
TEST(GearDynamics, ContactLossIsLocatedAndKeepsOrderAndEnergy) {
  GearPairParameters p = undamped_constant(160);
  p.backlash = 1e-6;
  GearState start;
  start.q[0] = 1.5e-6 / p.base_radius1;
  start.contact = MeshContact::kDrive;
  const GearPairDynamics d(p);
  GearState s = start;
  const double e0 = d.stored_energy(s);
  d.advance(&s, 50 * d.shortest_period(), {});
  std::printf("%llu contact changes, energy drift %.3g of %.3g J\n",
              static_cast<unsigned long long>(s.contact_changes), d.stored_energy(s) - e0, e0);
  EXPECT_GT(s.contact_changes, 20u);
  EXPECT_LT(std::fabs(d.stored_energy(s) - e0), 1e-6 * e0);
  expect_fourth_order(p, 5 * d.shortest_period(), start, "backlash");
}

// The whole balance with every term: torques with a ripple, STE, mesh and bearing damping,
// jumps, a constant particle wrench. Over 20 mesh periods at 40 steps per shortest period the
// residual must be below 1e-9 of the input work and 1e-5 of the mesh damping (RK4's own energy
// error on the vibration, as above).
TEST(GearDynamics, EnergyBalanceClosesWithEveryTerm) {
  GearPairParameters p = test::steel_pair();
  p.stiffness = MeshStiffnessWave(3e8, 1.6, 1.5, 1.5e-3, false);
  p.transmission_error.terms = {{5e-6, 2 * kPi / 1.5e-3, 0}};
  p.torque_in = p.torque_out = 100;
  p.ripple = {5, 2 * p.omega1, 0.3};
  p.max_step = GearPairDynamics(p).shortest_period() / 40;
  const GearPairDynamics d(p);
  GearState s = d.steady_start();
  const double e0 = d.stored_energy(s);
  const GearLoads particles{0.01, -0.02, 3, -2};
  d.advance(&s, 0.03, particles);
  const GearEnergies& e = s.energy;
  const double balance = e.input - e.output + e.transmission_error + e.stiffness_change -
                         e.mesh_damping - e.bearing_damping + e.particles -
                         (d.stored_energy(s) - e0);
  std::printf(
      "input %.6g J, output %.6g, STE %.3g, jumps %.3g, mesh damping %.3g, bearings %.3g, "
      "particles %.3g: residual %.3g\n",
      e.input, e.output, e.transmission_error, e.stiffness_change, e.mesh_damping,
      e.bearing_damping, e.particles, balance);
  EXPECT_LT(std::fabs(balance), 1e-9 * e.input);
  EXPECT_LT(std::fabs(balance), 1e-5 * e.mesh_damping);
}

}  // namespace
}  // namespace pdsim
