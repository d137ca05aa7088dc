// The damped linear oscillator m q'' + c q' + k q = p + s sin(Omega t + phi) in closed form:
// the free response over a span (the exact transition of (q, v)) and the response to a
// constant plus a sine load, exact at and near resonance too (an undamped oscillator forced at
// omega_n grows like t cos(omega_n t)). SdofStructure's EXACT integrator and the tests use it.
#pragma once

namespace pdsim {

struct OscillatorState {
  double q = 0;  // m
  double v = 0;  // m/s
};

// A constant load p plus s sin(Omega t + phi).
struct HarmonicLoad {
  double p = 0;      // N
  double s = 0;      // N
  double omega = 0;  // rad/s
  double phi = 0;    // rad
  double at(double t) const;
};

class DampedOscillator {
 public:
  // Underdamped or undamped only (zeta < 1): the validator refuses zeta >= 1.
  DampedOscillator(double mass, double stiffness, double damping);

  // (q, v) after `span` of free vibration from `start`.
  OscillatorState free(const OscillatorState& start, double span) const;
  // (q, v) at start_time + span from rest at start_time under the sine part of `load`.
  OscillatorState forced(const HarmonicLoad& load, double start_time, double span) const;
  // Exact response at start_time + span from `start` at start_time under `load`.
  OscillatorState propagate(const OscillatorState& start, const HarmonicLoad& load,
                            double start_time, double span) const;
  double acceleration(const OscillatorState& s, const HarmonicLoad& load, double t) const;

  double mass() const { return m_; }
  double stiffness() const { return k_; }
  double damping() const { return c_; }

 private:
  double m_, k_, c_;
  double sigma_;    // zeta omega_n, 1/s
  double omega_d_;  // damped natural frequency, rad/s
  double omega_n_;
};

}  // namespace pdsim
