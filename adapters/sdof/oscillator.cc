#include "adapters/sdof/oscillator.h"

#include <cmath>
#include <complex>

namespace pdsim {
namespace {

using Complex = std::complex<double>;

// e^z - 1 without the cancellation of exp(z) - 1 for small |z|: absolute error ~ eps |z|.
Complex expm1(Complex z) {
  const double half = std::sin(0.5 * z.imag());
  return {std::expm1(z.real()) * std::cos(z.imag()) - 2 * half * half,
          std::exp(z.real()) * std::sin(z.imag())};
}

// (e^z - 1) / z, 1 at z = 0: the integral of e^(z s) over s in [0, 1].
Complex phi1(Complex z) {
  if (std::abs(z) < 1e-8) return 1.0 + 0.5 * z;  // the next term, z^2/6, is below round-off
  return expm1(z) / z;
}

}  // namespace

double HarmonicLoad::at(double t) const { return p + s * std::sin(omega * t + phi); }

DampedOscillator::DampedOscillator(double mass, double stiffness, double damping)
    : m_(mass), k_(stiffness), c_(damping) {
  omega_n_ = std::sqrt(k_ / m_);
  sigma_ = c_ / (2 * m_);
  omega_d_ = std::sqrt(omega_n_ * omega_n_ - sigma_ * sigma_);
}

OscillatorState DampedOscillator::free(const OscillatorState& e, double h) const {
  const double decay = std::exp(-sigma_ * h);
  const double cw = std::cos(omega_d_ * h), sw = std::sin(omega_d_ * h);
  const double r = sigma_ / omega_d_;
  return {decay * (e.q * (cw + r * sw) + e.v * sw / omega_d_),
          decay * (e.v * (cw - r * sw) - e.q * omega_n_ * omega_n_ * sw / omega_d_)};
}

// Duhamel's integral of s sin(Omega t + phi) against the impulse response
// e^(-sigma u) sin(omega_d u) / (m omega_d) = Im(e^(lambda u)) / (m omega_d), lambda = -sigma + i
// omega_d. With sin = Im(e^(i theta)) the integrand is a sum of exponentials, whose integrals over
// [0, h] are h phi1(w h). The resonant one has w = i Omega - lambda, zero for an undamped
// oscillator forced at omega_n: there phi1 = 1 gives the secular t cos(omega t) growth, and near it
// no large steady-state amplitude has to cancel a free vibration of the same size.
OscillatorState DampedOscillator::forced(const HarmonicLoad& load, double t0, double h) const {
  const Complex lambda(-sigma_, omega_d_), i_omega(0, load.omega);
  const Complex turn = std::polar(1.0, load.omega * t0 + load.phi);
  const Complex decay = std::exp(lambda * h) * h;
  const Complex both =
      decay * (phi1(-(lambda + i_omega) * h) / turn - phi1((i_omega - lambda) * h) * turn);
  const double scale = load.s / (2 * m_ * omega_d_);
  return {scale * both.real(), scale * (lambda * both).real()};
}

OscillatorState DampedOscillator::propagate(const OscillatorState& start, const HarmonicLoad& load,
                                            double t0, double span) const {
  // Superposition: the free vibration about the constant load's static deflection, plus the
  // response to the sine from rest.
  const double rest = load.p / k_;
  const OscillatorState e = free({start.q - rest, start.v}, span);
  const OscillatorState s = forced(load, t0, span);
  return {e.q + rest + s.q, e.v + s.v};
}

double DampedOscillator::acceleration(const OscillatorState& s, const HarmonicLoad& load,
                                      double t) const {
  return (load.at(t) - c_ * s.v - k_ * s.q) / m_;
}

}  // namespace pdsim
