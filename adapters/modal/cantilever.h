// The bending modes of a uniform Euler-Bernoulli cantilever (clamped at x = 0, free at x = L):
// w_n(x) = C [cosh bx - cos bx - s_n (sinh bx - sin bx)], s_n = (cosh bL + cos bL) / (sinh bL + sin
// bL), with b = beta_n the n-th root of cos(bL) cosh(bL) = -1 and C = 1 / sqrt(m L), which makes
// the integral of m w_n^2 over the beam 1 (mass-normalised). omega_n = beta_n^2 sqrt(EI / m).
#pragma once

namespace pdsim {

// beta_n L, n = 1, 2, ...: 1.8751, 4.6941, 7.8548, ... to double precision (bisection).
double cantilever_root(int n);

class CantileverMode {
 public:
  // n >= 1; length, bending stiffness EI and mass per length all > 0.
  CantileverMode(int n, double length, double bending_stiffness, double mass_per_length);

  double omega() const { return omega_; }  // rad/s
  double shape(double x) const;            // w_n(x), m per unit modal coordinate (kg^-1/2)
  double slope(double x) const;            // w_n'(x), rad per unit modal coordinate

 private:
  double beta_;             // 1/m
  double sigma_;            // s_n
  double one_minus_sigma_;  // 1 - s_n, written so that it keeps its digits for high modes
  double scale_;            // C
  double omega_;
};

}  // namespace pdsim
