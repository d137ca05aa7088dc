// The sine a model is driven with, amplitude sin(2 pi frequency t + phase), as the orchestrator
// controls it (amplitude control, frequency sweeps: StructuralModel::set_excitation). A model
// holds one and reads it where it builds its load; the unit is the model's (N, m, m/s^2).
#pragma once

#include <cmath>
#include <string>

#include "structure/structural_model.h"

namespace pdsim {

struct SineExcitation {
  double amplitude = 0;  // in the model's unit
  double frequency = 0;  // Hz
  double phase = 0;      // rad, in [-pi, pi] after a retune

  // From time t on, the new amplitude and frequency (a sweep step). The phase changes so that
  // the sine's argument is continuous at t: no jump of the drive starts a free vibration the
  // sweep would then have to wait out.
  void retune(double new_amplitude, double new_frequency, double t) {
    phase = std::remainder(phase + 2 * M_PI * (frequency - new_frequency) * t, 2 * M_PI);
    amplitude = new_amplitude;
    frequency = new_frequency;
  }

  // What StructuralModel::excitation() reports of it.
  Excitation described(const std::string& unit) const {
    return {amplitude, frequency, unit, phase};
  }
};

}  // namespace pdsim
