#include "adapters/modal/cantilever.h"

#include <cmath>

namespace pdsim {

double cantilever_root(int n) {
  // cos x + 1/cosh x changes sign once on [(n-1) pi, n pi]; this form never overflows.
  auto g = [](double x) { return std::cos(x) + 1 / std::cosh(x); };
  double lo = (n - 1) * M_PI, hi = n * M_PI;
  const bool rising = g(lo) < 0;
  for (int i = 0; i < 200 && hi - lo > 0; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    ((g(mid) < 0) == rising ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

CantileverMode::CantileverMode(int n, double length, double ei, double m) {
  const double bl = cantilever_root(n);
  beta_ = bl / length;
  const double sh = std::sinh(bl), ch = std::cosh(bl);
  sigma_ = (ch + std::cos(bl)) / (sh + std::sin(bl));
  // sinh - cosh = -exp(-bL): 1 - s_n without the cancellation of 1 - (nearly 1).
  one_minus_sigma_ = (std::sin(bl) - std::cos(bl) - std::exp(-bl)) / (sh + std::sin(bl));
  scale_ = 1 / std::sqrt(m * length);
  omega_ = beta_ * beta_ * std::sqrt(ei / m);
}

// cosh z - s sinh z = (1 - s) e^z / 2 + (1 + s) e^-z / 2, which stays accurate where both
// cosh z and s sinh z are huge and nearly equal (high modes near the tip).
double CantileverMode::shape(double x) const {
  const double z = beta_ * x;
  const double hyperbolic = 0.5 * (one_minus_sigma_ * std::exp(z) + (1 + sigma_) * std::exp(-z));
  return scale_ * (hyperbolic - std::cos(z) + sigma_ * std::sin(z));
}

double CantileverMode::slope(double x) const {
  const double z = beta_ * x;
  const double hyperbolic = 0.5 * (one_minus_sigma_ * std::exp(z) - (1 + sigma_) * std::exp(-z));
  return scale_ * beta_ * (hyperbolic + std::sin(z) + sigma_ * std::cos(z));
}

}  // namespace pdsim
