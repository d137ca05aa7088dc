#include "control/settling.h"

#include <algorithm>
#include <cmath>

namespace pdsim {
namespace {

constexpr size_t kFewestProducts = 2;  // of differences, for z: four windows of a first stage
constexpr size_t kFewestWindows = 3;   // of the current stage, for its level
// Beyond this |z| the level would extrapolate a window's scatter by 1 / (1 - |z|) > 20: the
// transient decays too slowly (or not at all) to tell where it is going.
constexpr double kSlowestRatio = 0.95;
constexpr double kDistinctTurns = 0.05;  // |Im z| above which z and its conjugate are told apart
// The two-turn fit's normal equations must be this far from singular (1 - correlation^2 of
// d_(k-1) and d_(k-2)); a transient that does not turn makes them singular.
constexpr double kDistinctPairs = 1e-3;

// Solves the n x n complex system a x = b (Gaussian elimination, partial pivoting).
bool solve(std::vector<std::vector<std::complex<double>>> a, std::vector<std::complex<double>> b,
           std::vector<std::complex<double>>* x) {
  const size_t n = b.size();
  for (size_t c = 0; c < n; ++c) {
    size_t p = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    if (!(std::abs(a[p][c]) > 0)) return false;
    std::swap(a[p], a[c]);
    std::swap(b[p], b[c]);
    for (size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      const std::complex<double> f = a[r][c] / a[c][c];
      for (size_t j = c; j < n; ++j) a[r][j] -= f * a[c][j];
      b[r] -= f * b[c];
    }
  }
  x->resize(n);
  for (size_t i = 0; i < n; ++i) (*x)[i] = b[i] / a[i][i];
  return true;
}

// The level of y_k = level + c z^k + e conj(z)^k over the last n windows, by least squares. A
// real mode's free vibration has both turns, z and its conjugate; the second one's share is
// |f - f_n| / 2 f of the first (6% at 18 Hz against 20 Hz), too much to leave out. Where z is
// nearly real (at resonance) the two columns coincide and one is kept.
std::complex<double> fitted_level(const std::vector<std::complex<double>>& y, size_t n,
                                  std::complex<double> z) {
  const bool both = std::abs(z.imag()) > kDistinctTurns && n >= 4;
  std::vector<std::complex<double>> modes{1.0, z};
  if (both) modes.push_back(std::conj(z));
  const size_t m = modes.size();
  std::vector<std::vector<std::complex<double>>> normal(m,
                                                        std::vector<std::complex<double>>(m, 0.0));
  std::vector<std::complex<double>> rhs(m, 0.0), column(m, 1.0), x;
  for (size_t k = y.size() - n; k < y.size(); ++k) {
    for (size_t i = 0; i < m; ++i) {
      rhs[i] += std::conj(column[i]) * y[k];
      for (size_t j = 0; j < m; ++j) normal[i][j] += std::conj(column[i]) * column[j];
    }
    for (size_t i = 0; i < m; ++i) column[i] *= modes[i];
  }
  if (!solve(normal, rhs, &x) || !std::isfinite(std::abs(x[0]))) return y.back();
  return x[0];
}

}  // namespace

// z by least squares on the differences d_k = y_k - y_(k-1), d_k = z d_(k-1) for one mode. Once
// a transient is gone the differences are scatter and add little; alone they would give z of
// about -1/2, harmless to the level.
void SettlingFit::add(std::complex<double> harmonic) {
  stage_.push_back(harmonic);
  const size_t n = stage_.size();
  if (n < 3) return;
  const std::complex<double> d = stage_[n - 1] - stage_[n - 2],
                             before = stage_[n - 2] - stage_[n - 3];
  cross_ += d * std::conj(before);
  norm_ += std::norm(before);
  ++products_;
  if (n < 4) return;
  const std::complex<double> earlier = stage_[n - 3] - stage_[n - 4];
  pp_ += std::norm(before);
  qq_ += std::norm(earlier);
  pq_ += std::real(before * std::conj(earlier));
  dp_ += std::real(d * std::conj(before));
  dq_ += std::real(d * std::conj(earlier));
  ++pairs_;
}

void SettlingFit::next_stage() { stage_.clear(); }

// z. A real mode's transient turns both ways, z and conj(z), so its differences follow
// d_k = a d_(k-1) + b d_(k-2) with a = 2 Re z and b = -|z|^2, real: fitted so, z is a root of
// x^2 - a x - b, the one that turns the way the one-turn fit d_k = z d_(k-1) does. Where the
// turn is too small to tell a and b apart (at resonance) or the roots come out real, the
// one-turn fit stands.
std::complex<double> SettlingFit::ratio() const {
  if (!(products_ >= kFewestProducts && norm_ > 0)) return 0.0;
  const std::complex<double> one = cross_ / norm_;
  const double det = pp_ * qq_ - pq_ * pq_;
  if (pairs_ < kFewestProducts || !(det > kDistinctPairs * pp_ * qq_)) return one;
  const double a = (dp_ * qq_ - dq_ * pq_) / det, b = (pp_ * dq_ - pq_ * dp_) / det;
  const double discriminant = 0.25 * a * a + b;
  if (!(discriminant < 0)) return one;
  return {0.5 * a, std::copysign(std::sqrt(-discriminant), one.imag())};
}

Settling SettlingFit::estimate(size_t latest) const {
  Settling s;
  if (products_ < kFewestProducts || stage_.size() < kFewestWindows) return s;
  s.ratio = ratio();
  if (!(std::abs(s.ratio) < kSlowestRatio)) return s;
  s.known = true;
  s.level =
      fitted_level(stage_, std::clamp<size_t>(latest, kFewestWindows, stage_.size()), s.ratio);
  return s;
}

}  // namespace pdsim
