#include "coupling/window_stats.h"

#include <algorithm>
#include <cmath>

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

// Solves the 3x3 system a x = b by Cramer's rule (well conditioned for a window of a period).
bool solve3(const double a[3][3], const double b[3], double x[3]) {
  auto det = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det(a);
  if (!(std::fabs(d) > 0)) return false;
  for (int c = 0; c < 3; ++c) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = j == c ? b[i] : a[i][j];
    x[c] = det(m) / d;
  }
  return true;
}

// Gaussian elimination with partial pivoting of the n x n system a x = b (a, b overwritten).
bool solve(std::vector<std::vector<double>>& a, std::vector<double>& b, std::vector<double>* x) {
  const size_t n = b.size();
  for (size_t c = 0; c < n; ++c) {
    size_t pivot = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[pivot][c])) pivot = r;
    if (!(std::fabs(a[pivot][c]) > 1e-300)) return false;
    std::swap(a[c], a[pivot]);
    std::swap(b[c], b[pivot]);
    for (size_t r = c + 1; r < n; ++r) {
      const double f = a[r][c] / a[c][c];
      for (size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  x->assign(n, 0);
  for (size_t c = n; c-- > 0;) {
    double v = b[c];
    for (size_t k = c + 1; k < n; ++k) v -= a[c][k] * (*x)[k];
    (*x)[c] = v / a[c][c];
  }
  return true;
}

}  // namespace

HarmonicsFit fit_harmonics(const std::vector<double>& t, const std::vector<double>& y, double frequency,
                           unsigned count) {
  HarmonicsFit fit;
  fit.amplitude.assign(count, 0);
  if (y.empty()) return fit;
  const size_t n = 1 + 2 * static_cast<size_t>(count);
  std::vector<std::vector<double>> a(n, std::vector<double>(n, 0));
  std::vector<double> b(n, 0), basis(n), x;
  for (size_t i = 0; i < y.size(); ++i) {
    basis[0] = 1;
    for (unsigned k = 1; k <= count; ++k) {
      basis[2 * k - 1] = std::sin(kTwoPi * k * frequency * t[i]);
      basis[2 * k] = std::cos(kTwoPi * k * frequency * t[i]);
    }
    for (size_t r = 0; r < n; ++r) {
      b[r] += basis[r] * y[i];
      for (size_t c = 0; c < n; ++c) a[r][c] += basis[r] * basis[c];
    }
  }
  double mean = 0;
  for (double v : y) mean += v;
  fit.mean = mean / static_cast<double>(y.size());
  if (frequency > 0 && y.size() >= n && solve(a, b, &x)) {
    fit.mean = x[0];
    for (unsigned k = 1; k <= count; ++k) fit.amplitude[k - 1] = std::hypot(x[2 * k - 1], x[2 * k]);
  }
  for (double v : y) fit.rms += (v - fit.mean) * (v - fit.mean);
  fit.rms = std::sqrt(fit.rms / static_cast<double>(y.size()));
  return fit;
}

HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& y, double frequency) {
  HarmonicFit fit;
  if (y.empty()) return fit;
  for (double v : y) fit.mean += v;
  fit.mean /= static_cast<double>(y.size());
  for (double v : y) fit.rms += (v - fit.mean) * (v - fit.mean);
  fit.rms = std::sqrt(fit.rms / static_cast<double>(y.size()));
  if (frequency <= 0) return fit;
  double a[3][3] = {}, b[3] = {};
  for (size_t i = 0; i < y.size(); ++i) {
    const double basis[3] = {1, std::sin(kTwoPi * frequency * t[i]), std::cos(kTwoPi * frequency * t[i])};
    for (int r = 0; r < 3; ++r) {
      b[r] += basis[r] * y[i];
      for (int c = 0; c < 3; ++c) a[r][c] += basis[r] * basis[c];
    }
  }
  double x[3];
  if (!solve3(a, b, x)) return fit;
  // The fitted constant, not the plain mean, on a window that is not whole periods.
  fit.mean = x[0];
  fit.rms = 0;
  for (double v : y) fit.rms += (v - fit.mean) * (v - fit.mean);
  fit.rms = std::sqrt(fit.rms / static_cast<double>(y.size()));
  // A sin(w t + phase) = A cos(phase) sin(w t) + A sin(phase) cos(w t).
  fit.amplitude = std::hypot(x[1], x[2]);
  fit.phase = std::atan2(x[2], x[1]);
  return fit;
}

}  // namespace pdsim
