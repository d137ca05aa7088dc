// Where a structure's response is heading after a change of the excitation, from the windows
// since. A lightly damped mode driven near resonance reaches its new steady state slowly (15%
// of the way per window at zeta = 2.5%), and off resonance it beats at |f - f_n| on the way, so
// the window RMS rises and falls for tens of windows. The window's first harmonic (relative to
// the excitation) does not: for a linear mode it moves as y_k = level + c z^k + e conj(z)^k, a
// geometric spiral whose factor z (decay and turn per window) is the structure's at this
// frequency, the same from the first window on and after every change of amplitude. z from the
// windows' differences, then the level by least squares over the latest windows, give the
// steady response early and through the beat.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace pdsim {

struct Settling {
  bool known = false;          // enough windows, and a transient that decays fast enough to tell
  std::complex<double> level;  // the first harmonic the windows approach
  std::complex<double> ratio;  // z: the transient's factor from one window to the next
};

// The windows of one operating point (one frequency), stage by stage: a stage is the windows at
// one amplitude. z comes from the differences within every stage so far (the large ones of the
// first stage set it, and a later stage needs no windows of its own for it), the level from
// the current stage's latest windows.
class SettlingFit {
 public:
  void add(std::complex<double> harmonic);          // the next window's first harmonic
  void next_stage();                                // the amplitude changed
  size_t windows() const { return stage_.size(); }  // in this stage
  Settling estimate(size_t latest) const;           // fitted to the stage's last `latest` windows
  std::complex<double> ratio() const;            // z from every stage so far (0: too few windows)
  size_t products() const { return products_; }  // of differences behind it

 private:
  std::vector<std::complex<double>> stage_;
  std::complex<double> cross_ = 0;  // sum of d_k conj(d_(k-1)) over all stages
  double norm_ = 0;                 // sum of |d_(k-1)|^2
  size_t products_ = 0;
  // The normal equations of d_k = a d_(k-1) + b d_(k-2), a and b real (both turns of a mode).
  double pp_ = 0, pq_ = 0, qq_ = 0, dp_ = 0, dq_ = 0;
  size_t pairs_ = 0;
};

}  // namespace pdsim
