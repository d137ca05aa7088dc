// What drives the gear pair besides the particles: the mesh's time-varying stiffness, the static
// transmission error and the input torque with its ripple, as functions of time.
#pragma once

#include <cstdint>
#include <vector>

namespace pdsim {

// A rectangular wave over the mesh period T: k_double while two tooth pairs share the load (the
// first (contact_ratio - 1) T of each period), k_single for the rest; or a constant. Its jumps
// are at known instants, the start of segment j (2n: period n's double zone, 2n + 1: its single
// zone), so the integrator can step onto them and book the work each jump does on the spring.
class MeshStiffnessWave {
 public:
  MeshStiffnessWave() = default;
  // mean = k_double (contact_ratio - 1) + k_single (2 - contact_ratio), k_double = ratio k_single.
  MeshStiffnessWave(double mean, double contact_ratio, double double_to_single, double mesh_period,
                    bool constant);

  int64_t segment_at(double t) const;     // the segment holding t (the later one at a jump)
  double segment_start(int64_t j) const;  // s; +infinity when the stiffness never jumps
  double stiffness(int64_t j) const;      // N/m in segment j
  double mean() const { return mean_; }
  double largest() const { return jumps() ? k_double_ : mean_; }
  double single_pair() const { return jumps() ? k_single_ : mean_; }
  double double_pair() const { return jumps() ? k_double_ : mean_; }
  bool jumps() const { return double_time_ > 0 && k_double_ != k_single_; }

 private:
  double mean_ = 0, k_single_ = 0, k_double_ = 0;
  double period_ = 1, double_time_ = 0;  // s: the mesh period and its double-contact zone
};

// One harmonic of a sum of sines.
struct SineTerm {
  double amplitude = 0;  // in the sum's unit
  double omega = 0;      // rad/s
  double phase = 0;      // rad
};

// e(t) = scale sum a_k sin(omega_k t + phi_k), and its rate.
struct SineSum {
  std::vector<SineTerm> terms;
  double scale = 1;
  double value(double t) const;
  double rate(double t) const;
};

}  // namespace pdsim
