// Statistics of a sampled response over one window: mean, RMS about the mean, and the first
// harmonic at the excitation frequency by least squares (y ~ c + A sin(w t + phase)), which
// stays exact when the window is not a whole number of periods (windows are rounded to whole
// exchanges).
#pragma once

#include <vector>

namespace pdsim {

struct HarmonicFit {
  double mean = 0;
  double rms = 0;        // about the mean
  double amplitude = 0;  // of the first harmonic
  double phase = 0;      // rad
};

HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& y, double frequency);

// The first `count` harmonics of `frequency` fitted all at once (y ~ c + sum A_k sin(k w t + p_k)):
// a signal with several harmonics (a gear mesh's) is not resolved by one-at-a-time fits when
// the window is not a whole number of periods. rms is about the fitted constant.
struct HarmonicsFit {
  double mean = 0;
  double rms = 0;
  std::vector<double> amplitude;  // k = 1..count
};
HarmonicsFit fit_harmonics(const std::vector<double>& t, const std::vector<double>& y, double frequency,
                           unsigned count);

}  // namespace pdsim
