// Five-point Gauss-Legendre on [0, h]: the energies of one exchange interval on the exact path
// (error ~ (omega h)^10). sdof_structure.cc has the same rule in its own anonymous namespace;
// the two could share this header.
#pragma once

namespace pdsim {

struct GaussLegendre5 {
  static constexpr double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                     0.5384693101056831, 0.9061798459386640};
  static constexpr double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                       0.4786286704993665, 0.2369268850561891};
  // The i-th point of [0, h] and the integral from the integrand's values at those points.
  static double point(int i, double h) { return 0.5 * h * (node[i] + 1); }
  static double integral(const double (&f)[5], double h) {
    double sum = 0;
    for (int i = 0; i < 5; ++i) sum += weight[i] * f[i];
    return 0.5 * h * sum;
  }
};

}  // namespace pdsim
