// The damped linear oscillator m q'' + c q' + k q = p + s sin(Omega t + phi) in closed form:
// the free response over a span (the exact transition of (q, v)) and the steady state of a
// constant plus a sine load. SdofStructure's EXACT integrator and the tests both use it.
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
  // The steady-state (particular) response to `load` at time t.
  OscillatorState steady(const HarmonicLoad& load, double t) const;
  // Exact response at start_time + span from `start` at start_time under `load`.
  OscillatorState propagate(const OscillatorState& start, const HarmonicLoad& load,
                            double start_time, double span) const;
  double acceleration(const OscillatorState& s, const HarmonicLoad& load, double t) const;

  // Steady-state amplitude per unit sine load and its phase lag, at circular frequency w.
  double receptance(double w) const;
  double phase_lag(double w) const;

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
