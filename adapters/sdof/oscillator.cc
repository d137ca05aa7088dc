#include "adapters/sdof/oscillator.h"

#include <cmath>

namespace pdsim {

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

double DampedOscillator::receptance(double w) const {
  return 1.0 / std::hypot(k_ - m_ * w * w, c_ * w);
}

double DampedOscillator::phase_lag(double w) const { return std::atan2(c_ * w, k_ - m_ * w * w); }

OscillatorState DampedOscillator::steady(const HarmonicLoad& load, double t) const {
  const double h = receptance(load.omega), lag = phase_lag(load.omega);
  const double theta = load.omega * t + load.phi - lag;
  return {load.p / k_ + load.s * h * std::sin(theta), load.s * h * load.omega * std::cos(theta)};
}

OscillatorState DampedOscillator::propagate(const OscillatorState& start, const HarmonicLoad& load,
                                            double t0, double span) const {
  // Superposition: the part of the state the steady response does not explain vibrates freely.
  const OscillatorState p0 = steady(load, t0), p1 = steady(load, t0 + span);
  const OscillatorState e1 = free({start.q - p0.q, start.v - p0.v}, span);
  return {e1.q + p1.q, e1.v + p1.v};
}

double DampedOscillator::acceleration(const OscillatorState& s, const HarmonicLoad& load,
                                      double t) const {
  return (load.at(t) - c_ * s.v - k_ * s.q) / m_;
}

}  // namespace pdsim
