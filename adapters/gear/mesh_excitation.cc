#include "adapters/gear/mesh_excitation.h"

#include <cmath>
#include <limits>

namespace pdsim {

MeshStiffnessWave::MeshStiffnessWave(double mean, double contact_ratio, double ratio, double period,
                                     bool constant)
    : mean_(mean), period_(period) {
  if (constant || contact_ratio <= 1) {
    k_single_ = k_double_ = mean;
    return;
  }
  k_single_ = mean / (ratio * (contact_ratio - 1) + (2 - contact_ratio));
  k_double_ = ratio * k_single_;
  double_time_ = (contact_ratio - 1) * period;
}

int64_t MeshStiffnessWave::segment_at(double t) const {
  if (!jumps()) return 0;
  const double n = std::floor(t / period_);
  const double local = t - n * period_;
  return 2 * static_cast<int64_t>(n) + (local >= double_time_ ? 1 : 0);
}

double MeshStiffnessWave::segment_start(int64_t j) const {
  if (!jumps()) return std::numeric_limits<double>::infinity();
  const int64_t n = j >= 0 ? j / 2 : (j - 1) / 2;
  return static_cast<double>(n) * period_ + ((j - 2 * n) == 1 ? double_time_ : 0.0);
}

double MeshStiffnessWave::stiffness(int64_t j) const {
  if (!jumps()) return mean_;
  return (j % 2 == 0) ? k_double_ : k_single_;
}

double SineSum::value(double t) const {
  double v = 0;
  for (const SineTerm& s : terms) v += s.amplitude * std::sin(s.omega * t + s.phase);
  return scale * v;
}

double SineSum::rate(double t) const {
  double v = 0;
  for (const SineTerm& s : terms) v += s.amplitude * s.omega * std::cos(s.omega * t + s.phase);
  return scale * v;
}

}  // namespace pdsim
